// Bullet world built from STEVE's URDF: standing still, the weight test, and FK vs Bullet.
#include "core/physics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/error.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/stand.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

namespace {
std::shared_ptr<const Robot> robot(double others = NAN) {
  RobotOptions o;
  o.others_mass = others;
  return Robot::load(o);
}
}  // namespace

TEST(Physics, ModelHasStevesLinksJointsAndMass) {
  auto r = robot();
  EXPECT_EQ(r->body().joints.size(), 24u);
  EXPECT_NEAR(r->body().total_mass(), r->kinematics().total_mass(), 1e-12);
  EXPECT_NEAR(r->body().total_mass(), 3.0, 0.05);
}

TEST(Physics, OthersMassOverrideChangesOnlyThatLink) {
  auto a = robot(), b = robot(2.0);
  const int i = a->body().link_index("others_link");
  EXPECT_DOUBLE_EQ(b->body().links[i].mass, 2.0);
  EXPECT_NEAR(b->body().total_mass() - a->body().total_mass(), 2.0 - a->body().links[i].mass,
              1e-12);
}

TEST(Physics, StandsStillForTenSeconds) {
  const auto s = run_stand(*robot(), 10.0);
  EXPECT_FALSE(s.blown_up);
  EXPECT_LT(s.drift_m, 1e-3);
  EXPECT_LT(std::abs(s.yaw_drift_deg), 0.1);
  // Standing on its feet: the body sags a little under the servos' stiffness, no more.
  EXPECT_GT(s.final_body_height_m, 0.9 * s.nominal_body_height_m);
  EXPECT_LE(s.max_joint_torque_nm, 1.0 + 1e-12);
}

TEST(Physics, ServosCannotHoldAHundredKilograms) {
  // The thesis's weight test: with a 99 kg others section the torque-limited servos give way.
  const auto s = run_stand(*robot(99.0), 10.0);
  EXPECT_FALSE(s.blown_up);
  EXPECT_TRUE(std::isfinite(s.final_body_height_m));
  EXPECT_LT(s.final_body_height_m, 0.5 * s.nominal_body_height_m);
  EXPECT_GT(s.final_body_height_m, 0.0);          // resting on the ground, not through it
  EXPECT_NEAR(s.max_joint_torque_nm, 1.0, 1e-9);  // saturated at the effort limit
}

TEST(Physics, StandingIsDeterministic) {
  const auto a = run_stand(*robot(), 2.0), b = run_stand(*robot(), 2.0);
  EXPECT_EQ(a.drift_m, b.drift_m);
  EXPECT_EQ(a.final_body_height_m, b.final_body_height_m);
  EXPECT_EQ(a.max_joint_torque_nm, b.max_joint_torque_nm);
}

TEST(Physics, BulletFootPositionsEqualBothForwardKinematics) {
  // Static pose, no stepping: Bullet's link frames against DH FK and the URDF tree FK.
  auto r = robot();
  World world(r->body(), PhysicsOptions{}, r->feet());
  std::mt19937_64 gen(7);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q(24);
    JointAngles named;
    for (int l = 0; l < kLegCount; ++l) {
      const auto& leg = r->kinematics().leg(l);
      for (int j = 0; j < 3; ++j) {
        std::uniform_real_distribution<double> u(leg.joints[j].lower, leg.joints[j].upper);
        q[r->joint(l, j)] = u(gen);
        named[leg.joints[j].name] = q[r->joint(l, j)];
      }
    }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() << 0.3, -0.2, 0.5;
    base.linear() =
        Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
    world.reset(base, q);
    const auto tree = r->kinematics().urdf().link_poses(named);
    for (int l = 0; l < kLegCount; ++l) {
      const auto& leg = r->kinematics().leg(l);
      Eigen::Vector3d ql(q[r->joint(l, 0)], q[r->joint(l, 1)], q[r->joint(l, 2)]);
      const Eigen::Vector3d dh = base * foot_body(leg, ql);
      const Eigen::Vector3d bullet =
          world.link_pose(r->body().link_index(r->feet()[l])).translation();
      const Eigen::Vector3d urdf = base * tree.at(r->feet()[l]).translation();
      EXPECT_LT((bullet - dh).norm(), 1e-6) << leg.name;
      EXPECT_LT((bullet - urdf).norm(), 1e-6) << leg.name;
    }
  }
}

TEST(Physics, RejectsBadOptions) {
  auto r = robot();
  PhysicsOptions o;
  o.substeps = 0;
  std::string why;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_NE(why.find("substeps"), std::string::npos);
  EXPECT_THROW({ World w(r->body(), o); }, InputError);
}

TEST(Physics, SelfCollisionOptionStillStandsStill) {
  // With self-collision on, the legs (each in its own sector) do not touch one another, so the
  // standing pose is as still as with it off.
  PhysicsOptions o;
  o.self_collision = true;
  const auto s = run_stand(*robot(), 5.0, o);
  EXPECT_FALSE(s.blown_up);
  EXPECT_LT(s.drift_m, 1e-3);
  EXPECT_LT(std::abs(s.yaw_drift_deg), 0.1);
}

TEST(Physics, TouchingFindsCrossedLegsAndNothingWhenStanding) {
  // Links of legs L1 and L2 (groups 0 and 1). Standing, each leg in its own sector: none touch.
  // Hip yaws of 0.65 rad (37 deg) towards each other cross the legs: L1's femur meets L2's
  // tibia. (At the 45 deg limits the femur has passed over the tibia: the shapes are 3-D.)
  auto r = robot();
  World world(r->body(), PhysicsOptions{}, r->feet());
  std::vector<int> links, group;
  for (int l : {0, 1})
    for (auto* part : {"_coxa", "_femur", "_tibia", "_foot"}) {
      links.push_back(r->body().link_index(kLegNames[l] + part));
      group.push_back(l);
    }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.5;  // in the air: only leg-leg pairs can matter
  std::vector<double> q = r->standing_pose();
  world.reset(base, q);
  EXPECT_TRUE(world.touching(links, group).empty());
  q[r->joint(0, kHipYaw)] = 0.65;
  q[r->joint(1, kHipYaw)] = -0.65;
  world.reset(base, q);
  const auto pairs = world.touching(links, group);
  ASSERT_FALSE(pairs.empty());
  for (auto [a, b] : pairs) EXPECT_NE(group[a], group[b]);
  // One group only: no pair may be reported, however the links overlap.
  EXPECT_TRUE(world.touching(links, std::vector<int>(links.size(), 0)).empty());
  EXPECT_THROW(world.touching(links, {0}), InputError);
}

namespace {
PhysicsOptions unmerged() {
  PhysicsOptions o;
  o.merge_fixed_links = false;
  return o;
}

PhysicsOptions merged_options() {
  PhysicsOptions o;
  o.merge_fixed_links = true;
  return o;
}
}  // namespace

TEST(Physics, MergedFixedLinksKeepEveryLinkPoseAndTheCentreOfMass) {
  // Feet, others_link and imu_link merged into their parents' Bullet links: every URDF link's
  // pose and the centre of mass are those of the world with one Bullet link per URDF link.
  auto r = robot();
  World merged(r->body(), merged_options(), r->feet());
  World plain(r->body(), unmerged(), r->feet());
  std::mt19937_64 gen(11);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(24);
    for (int l = 0; l < kLegCount; ++l)
      for (int j = 0; j < 3; ++j) {
        const auto& spec = r->kinematics().leg(l).joints[j];
        q[r->joint(l, j)] = std::uniform_real_distribution<double>(spec.lower, spec.upper)(gen);
      }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() << -0.1, 0.4, 0.3;
    base.linear() =
        Eigen::AngleAxisd(1.1, Eigen::Vector3d(-0.5, 0.2, 1).normalized()).toRotationMatrix();
    merged.reset(base, q);
    plain.reset(base, q);
    for (std::size_t i = 0; i < r->body().links.size(); ++i) {
      const int li = static_cast<int>(i);
      EXPECT_LT((merged.link_pose(li).translation() - plain.link_pose(li).translation()).norm(),
                1e-12)
          << r->body().links[i].name;
      EXPECT_LT((merged.link_pose(li).linear() - plain.link_pose(li).linear()).norm(), 1e-12)
          << r->body().links[i].name;
    }
    EXPECT_LT((merged.centre_of_mass() - plain.centre_of_mass()).norm(), 1e-12);
  }
}

TEST(Physics, MergedWorldReportsContactsPerUrdfLink) {
  // A foot shares its Bullet link (and compound) with its tibia; others_link and imu_link share
  // base_link's. Contacts are still reported per URDF link: standing, the eight feet touch and
  // no tibia or body link does; lying on its belly, the body touches.
  auto r = robot();
  World world(r->body(), merged_options(), r->feet());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = r->standing_height() + 1e-3;
  const auto q = r->standing_pose();
  world.reset(base, q);
  world.set_targets(q);
  for (int k = 0; k < 100; ++k) world.step();
  const auto s = world.sensors();
  for (int l = 0; l < kLegCount; ++l) {
    EXPECT_TRUE(s.contact[l]) << kLegNames[l];
    EXPECT_TRUE(world.touches_ground(r->body().link_index(r->feet()[l])));
    EXPECT_FALSE(world.touches_ground(r->body().link_index(kLegNames[l] + "_tibia")));
  }
  EXPECT_FALSE(world.body_touches_ground());
  base.translation().z() = 0.03 + 1e-4;  // the base box's half height: resting on its belly
  world.reset(base, std::vector<double>(24, 0.0));
  world.set_targets(std::vector<double>(24, 0.0));
  world.step();
  EXPECT_TRUE(world.body_touches_ground());
  EXPECT_TRUE(world.touches_ground(0));
}

TEST(Physics, MergedWorldFindsTheSameTouchingLegsAndStandsAsStill) {
  auto r = robot();
  World merged(r->body(), merged_options(), r->feet());
  World plain(r->body(), unmerged(), r->feet());
  std::vector<int> links, group;
  for (int l = 0; l < kLegCount; ++l)
    for (auto* part : {"_coxa", "_femur", "_tibia", "_foot"}) {
      links.push_back(r->body().link_index(kLegNames[l] + part));
      group.push_back(l);
    }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.5;
  std::vector<double> q = r->standing_pose();
  q[r->joint(0, kHipYaw)] = 0.65;  // L1 and L2 crossed (as in TouchingFindsCrossedLegs...)
  q[r->joint(1, kHipYaw)] = -0.65;
  merged.reset(base, q);
  plain.reset(base, q);
  const auto pairs = merged.touching(links, group);
  ASSERT_FALSE(pairs.empty());
  EXPECT_EQ(pairs, plain.touching(links, group));
  // Standing 5 s: the merged robot stands as still and as high as the unmerged one.
  const auto a = run_stand(*r, 5.0, merged_options()), b = run_stand(*r, 5.0, unmerged());
  EXPECT_FALSE(a.blown_up);
  EXPECT_LT(a.drift_m, 1e-3);
  EXPECT_NEAR(a.final_body_height_m, b.final_body_height_m, 1e-5);
  EXPECT_NEAR(a.max_joint_torque_nm, b.max_joint_torque_nm, 1e-3);
}
