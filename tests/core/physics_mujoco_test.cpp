// The MuJoCo engine behind World: the same model as Bullet's (link poses, mass), the same
// measures (contacts, touching legs), the presets walking, determinism, and failures as failures.
#include "core/physics_mujoco.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "objectives/gait_problem.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/stand.hpp"
#include "robots/steve/walk.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

namespace {
std::shared_ptr<const Robot> robot() {
  static auto r = Robot::load();
  return r;
}
PhysicsOptions mujoco(bool merge = true) {
  PhysicsOptions o;
  o.engine = PhysicsOptions::Engine::mujoco;
  o.merge_fixed_links = merge;
  return o;
}
#define NEED_MUJOCO() \
  if (!mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo (libmujoco-dev)"
}  // namespace

TEST(Mujoco, EngineNamesAndAbsenceAreInputErrors) {
  EXPECT_EQ(engine_from_name("bullet", "--engine"), PhysicsOptions::Engine::bullet);
  try {
    (void)engine_from_name("ode", "--engine");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bullet or mujoco"), std::string::npos) << e.what();
  }
  if (mujoco_available()) {
    EXPECT_EQ(engine_from_name("mujoco", "--engine"), PhysicsOptions::Engine::mujoco);
    EXPECT_EQ(mujoco(true).engine_description(), "mujoco " + mujoco_version());
  } else {
    EXPECT_THROW(World(robot()->body(), mujoco(), robot()->feet()), InputError);
  }
  NEED_MUJOCO();
  // Bullet's own servos are refused by name.
  auto o = mujoco();
  o.servo = PhysicsOptions::Servo::motor;
  EXPECT_THROW(World(robot()->body(), o, robot()->feet()), InputError);
}

// Both engines place every URDF link where the other does, in any pose, merged or not: the
// MJCF is the same model as the Bullet multibody.
TEST(Mujoco, EveryLinkPoseEqualsBullets) {
  NEED_MUJOCO();
  const auto& body = robot()->body();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  for (bool merge : {true, false}) {
    PhysicsOptions b;
    b.merge_fixed_links = merge;
    World bullet(body, b, robot()->feet()), mj(body, mujoco(merge), robot()->feet());
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
      base.translation() = Eigen::Vector3d(angle(rng), angle(rng), 0.3 + angle(rng));
      base.linear() = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(0.3, -0.5, 1).normalized())
                          .toRotationMatrix();
      std::vector<double> q(body.joints.size());
      for (auto& v : q) v = angle(rng);
      bullet.reset(base, q);
      mj.reset(base, q);
      for (std::size_t l = 0; l < body.links.size(); ++l) {
        const auto a = bullet.link_pose(static_cast<int>(l)), c = mj.link_pose(static_cast<int>(l));
        EXPECT_LT((a.translation() - c.translation()).norm(), 1e-9) << body.links[l].name;
        EXPECT_LT((a.linear() - c.linear()).norm(), 1e-9) << body.links[l].name;
      }
      EXPECT_LT((bullet.centre_of_mass() - mj.centre_of_mass()).norm(), 1e-9) << merge;
      const auto sb = bullet.sensors(), sm = mj.sensors();
      for (std::size_t k = 0; k < q.size(); ++k) EXPECT_NEAR(sm.q[k], q[k], 1e-12);
      EXPECT_LT((sb.base_position - sm.base_position).norm(), 1e-9);
    }
  }
}

TEST(Mujoco, StandsStillAndStandsDeterministically) {
  NEED_MUJOCO();
  const auto s = run_stand(*robot(), 10.0, mujoco());
  EXPECT_FALSE(s.blown_up);
  EXPECT_LT(s.drift_m, 1e-3);
  EXPECT_LT(std::abs(s.yaw_drift_deg), 0.1);
  EXPECT_GT(s.final_body_height_m, 0.9 * s.nominal_body_height_m);
  // The clamp holds to within kd |qd' - qd| (physics_mujoco.cpp); standing, qd is ~0.
  EXPECT_LE(s.max_joint_torque_nm, 1.0 + 1e-6);
  const auto t = run_stand(*robot(), 10.0, mujoco());
  EXPECT_EQ(s.drift_m, t.drift_m);
  EXPECT_EQ(s.final_body_height_m, t.final_body_height_m);
}

// The foot buttons: standing, all eight close and nothing else touches; in the air none do.
TEST(Mujoco, FootButtonsAndBodyContact) {
  NEED_MUJOCO();
  World w(robot()->body(), mujoco(), robot()->feet());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = robot()->standing_height() + 1e-3;
  const auto q = robot()->standing_pose();
  w.reset(base, q);
  w.set_targets(q);
  for (int k = 0; k < 100; ++k) w.step();
  for (bool c : w.sensors().contact) EXPECT_TRUE(c);
  EXPECT_FALSE(w.body_touches_ground());
  base.translation().z() = 0.5;
  w.reset(base, q);
  w.step();
  for (bool c : w.sensors().contact) EXPECT_FALSE(c);
  // Dropped upside down onto its back, the body touches the ground.
  base.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  base.translation().z() = 0.2;
  w.reset(base, q);
  bool body = false;
  for (int k = 0; k < 200 && !body; ++k) {
    w.step();
    body = w.body_touches_ground();
  }
  EXPECT_TRUE(body);
}

// touching() agrees with Bullet's narrowphase on the same poses (crossed legs and none).
TEST(Mujoco, TouchingAgreesWithBullet) {
  NEED_MUJOCO();
  const auto r = robot();
  World bullet(r->body(), PhysicsOptions{}, r->feet()), mj(r->body(), mujoco(), r->feet());
  std::vector<int> links, group;
  for (int l : {0, 1})
    for (auto* part : {"_coxa", "_femur", "_tibia", "_foot"}) {
      links.push_back(r->body().link_index(kLegNames[l] + part));
      group.push_back(l);
    }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.5;
  int crossed = 0;
  for (double yaw = 0.0; yaw <= 0.8; yaw += 0.05) {
    std::vector<double> q = r->standing_pose();
    q[r->joint(0, kHipYaw)] = yaw;
    q[r->joint(1, kHipYaw)] = -yaw;
    bullet.reset(base, q);
    mj.reset(base, q);
    const auto a = bullet.touching(links, group), b = mj.touching(links, group);
    EXPECT_EQ(a, b) << "hip yaw " << yaw;
    crossed += !b.empty();
  }
  EXPECT_GT(crossed, 0);  // the sweep does cross the legs
  EXPECT_TRUE(mj.touching(links, std::vector<int>(links.size(), 0)).empty());
}

// Each preset walks forward on MuJoCo: most of its commanded speed, straight, on its feet,
// with little slip (MuJoCo's soft contacts let a loaded foot creep more than Bullet's).
TEST(Mujoco, PresetsWalkForward) {
  NEED_MUJOCO();
  RolloutOptions o;
  o.physics = mujoco();
  for (auto gait : {"basic", "tripod"}) {
    const auto p = gait_preset(gait, robot()->kinematics());
    const auto r = run_walk(*robot(), p, o);
    EXPECT_TRUE(r.feasible) << gait << ": " << r.reason;
    EXPECT_GT(r.speed_mps, 0.8 * p.speed) << gait;
    EXPECT_LT(r.speed_mps, 1.2 * p.speed) << gait;
    EXPECT_LT(std::abs(r.lateral_m), 0.05 * r.forward_m) << gait;
    EXPECT_LT(std::abs(r.heading_deg), 3.0) << gait;
    EXPECT_GT(r.support_ratio, 0.9) << gait;
    EXPECT_LT(r.slip_ratio, 0.2) << gait;
    EXPECT_EQ(r.leg_contact_steps, 0) << gait;
    EXPECT_FALSE(r.left_sector) << gait;
    EXPECT_EQ(r.torque_reversals, 0) << gait;
  }
}

// Same points, 1 or 2 threads: bit-identical evaluations on MuJoCo too.
TEST(Mujoco, GaitEvaluationsAreBitIdenticalAcrossThreads) {
  NEED_MUJOCO();
  RolloutOptions o;
  o.physics = mujoco();
  GaitProblem problem(robot(), "basic", "", {"speed", "lateral", "rotation", "gyro"}, o);
  std::mt19937_64 rng(3);
  std::vector<Vector> batch;
  const Vector lo = problem.lower(), hi = problem.upper();
  for (int k = 0; k < 6; ++k) {
    Vector x = problem.default_point();
    for (std::size_t i = 0; i < x.size(); ++i)
      if (k > 0) x[i] = lo[i] + (hi[i] - lo[i]) * std::uniform_real_distribution<double>()(rng);
    batch.push_back(x);
  }
  const auto a = Evaluator(1).evaluate(problem, batch);
  const auto b = Evaluator(2).evaluate(problem, batch);
  for (std::size_t k = 0; k < batch.size(); ++k) {
    EXPECT_EQ(a[k].feasible, b[k].feasible);
    for (std::size_t i = 0; i < a[k].objectives.size(); ++i)
      EXPECT_EQ(a[k].objectives[i], b[k].objectives[i]) << k;
    for (std::size_t i = 0; i < a[k].metrics.size(); ++i)
      EXPECT_EQ(a[k].metrics[i], b[k].metrics[i]) << k;
  }
  // The engine is in the run's stored configuration.
  bool found = false;
  for (auto& [key, value] : problem.settings())
    if (key == "physics_engine") found = value == "mujoco " + mujoco_version();
  EXPECT_TRUE(found);
}

// A runaway is a failed rollout with its reason, not a crash: here "runaway" is any link
// faster than 1 mm/s (max_speed), which every step of a walk exceeds; and a state MuJoCo itself
// rejects (a NaN target reaching the motor) is one too.
TEST(Mujoco, ABlownUpRolloutIsAFailedEvaluation) {
  NEED_MUJOCO();
  RolloutOptions o;
  o.physics = mujoco();
  o.physics.max_speed = 1e-3;
  const auto r = run_walk(*robot(), gait_preset("basic", robot()->kinematics()), o);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("blew up"), std::string::npos) << r.reason;
  World w(robot()->body(), mujoco(), robot()->feet());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.3;
  auto q = robot()->standing_pose();
  w.reset(base, q);
  EXPECT_FALSE(w.blown_up());
  q[0] = NAN;
  w.set_targets(q);
  w.step();
  EXPECT_TRUE(w.blown_up());
}
