#include "core/urdf_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/rng.hpp"

namespace gaitlab {
namespace {

using ::testing::HasSubstr;

const std::string kSteve = source_path("robots/steve/steve.urdf");
const char* kLegs[] = {"L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"};

std::string temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gaitlab_urdf_model_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// A generic two-joint planar arm (nothing STEVE-specific): base -> j1 (z) -> 0.3 m -> j2 (z)
// -> 0.2 m -> tip, with a continuous second joint.
const char* kArm = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="lower"/>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="3" velocity="4"/></joint>
  <joint name="j2" type="continuous"><parent link="upper"/><child link="lower"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 0 2"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="lower"/><child link="tip"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/></joint>
</robot>)";

TEST(UrdfModel, LoadsSteveWithEightLegs) {
  const UrdfModel m = UrdfModel::load(kSteve);
  EXPECT_EQ(m.name(), "steve");
  EXPECT_EQ(m.root_link(), "base_link");
  EXPECT_EQ(m.link_names().size(), 3u + 8u * 4u);
  EXPECT_EQ(m.joint_names().size(), 2u + 8u * 4u);
  for (const std::string leg : kLegs) {
    for (const char* link : {"_coxa", "_femur", "_tibia", "_foot"})
      EXPECT_TRUE(m.has_link(leg + link)) << leg + link;
    for (const char* joint : {"_hip_yaw", "_hip_pitch", "_knee", "_foot_joint"})
      EXPECT_TRUE(m.has_joint(leg + joint)) << leg + joint;
  }
}

TEST(UrdfModel, EveryInertiaIsPhysicallyValid) {
  const UrdfModel m = UrdfModel::load(kSteve);
  int checked = 0;
  for (const auto& link : m.link_names()) {
    const auto in = m.inertial(link);
    ASSERT_TRUE(in.has_value()) << link << " has no inertial";
    EXPECT_GT(in->mass, 0.0) << link;
    const Eigen::Matrix3d& I = in->inertia;
    EXPECT_TRUE(I.isApprox(I.transpose(), 0.0)) << link;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
    const Eigen::Vector3d p = eig.eigenvalues();  // ascending
    EXPECT_GT(p[0], 0.0) << link << " not positive definite";
    // Principal moments of a real body: each at most the sum of the other two.
    EXPECT_LE(p[2], p[0] + p[1]) << link << " violates the triangle inequality";
    ++checked;
  }
  EXPECT_EQ(checked, 35);
}

TEST(UrdfModel, InertiasFollowThePrimitiveShapes) {
  const UrdfModel m = UrdfModel::load(kSteve);
  const auto base = *m.inertial("base_link");
  EXPECT_NEAR(base.inertia(0, 0), 0.78 / 12 * (0.2 * 0.2 + 0.06 * 0.06), 1e-15);
  EXPECT_NEAR(base.inertia(1, 1), 0.78 / 12 * (0.3 * 0.3 + 0.06 * 0.06), 1e-15);
  EXPECT_NEAR(base.inertia(2, 2), 0.78 / 12 * (0.3 * 0.3 + 0.2 * 0.2), 1e-15);
  const auto tibia = *m.inertial("R3_tibia");
  EXPECT_NEAR(tibia.inertia(0, 0), 0.03 * 0.01 * 0.01 / 2, 1e-18);
  EXPECT_NEAR(tibia.inertia(1, 1), 0.03 * (3 * 0.01 * 0.01 + 0.15 * 0.15) / 12, 1e-18);
  EXPECT_TRUE(tibia.origin.translation().isApprox(Eigen::Vector3d(0.075, 0, 0)));
  const auto foot = *m.inertial("L2_foot");
  EXPECT_NEAR(foot.inertia(2, 2), 0.4 * 0.01 * 0.015 * 0.015, 1e-18);
}

TEST(UrdfModel, MassesAddToTheStatedTotal) {
  const UrdfModel m = UrdfModel::load(kSteve);
  double sum = 0;
  for (const auto& link : m.link_names()) sum += m.inertial(link)->mass;
  EXPECT_NEAR(sum, 3.001, 1e-12);
  EXPECT_NEAR(m.total_mass(), 0.78 + 0.70 + 0.001 + 8 * (0.07 + 0.08 + 0.03 + 0.01), 1e-12);
  EXPECT_DOUBLE_EQ(m.inertial("others_link")->mass, 0.70);
}

TEST(UrdfModel, MissingFileIsInputErrorNamingIt) {
  try {
    UrdfModel::load("/nonexistent/robot.urdf");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/robot.urdf"));
  }
}

TEST(UrdfModel, MalformedXmlIsInputErrorNamingTheFile) {
  const auto path = temp_file("malformed.urdf", "<robot name=\"x\"><link name=\"a\">");
  try {
    UrdfModel::load(path);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "not one line";
  }
}

TEST(UrdfModel, InvalidUrdfIsInputError) {
  // Well-formed XML, but the joint's child link does not exist.
  const auto path = temp_file("dangling.urdf",
                              "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" "
                              "type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
                              "</robot>");
  EXPECT_THROW(UrdfModel::load(path), InputError);
  EXPECT_THROW(UrdfModel::parse("<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" "
                                "type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/>"
                                "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
                                "</joint><link name=\"b\"/></robot>",
                                "prismatic"),
               InputError);
}

TEST(UrdfModel, ChainListsJointsRootToTip) {
  const UrdfModel m = UrdfModel::load(kSteve);
  const SerialChain c = m.chain("base_link", "R2_foot");
  ASSERT_EQ(c.joints.size(), 4u);
  EXPECT_EQ(c.joints[0].name, "R2_hip_yaw");
  EXPECT_EQ(c.joints[1].name, "R2_hip_pitch");
  EXPECT_EQ(c.joints[2].name, "R2_knee");
  EXPECT_EQ(c.joints[3].name, "R2_foot_joint");
  EXPECT_EQ(c.dof(), 3u);
  EXPECT_EQ(c.joints[3].type, JointType::fixed);
  EXPECT_TRUE(c.joints[1].axis.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_DOUBLE_EQ(c.lower()[2], -2.6);
  EXPECT_DOUBLE_EQ(c.upper()[2], 0.5);
  EXPECT_DOUBLE_EQ(c.joints[0].effort, 1.0);
  EXPECT_DOUBLE_EQ(c.joints[0].velocity, 6.0);
  EXPECT_THROW(m.chain("R2_foot", "base_link"), InputError);  // not below it
  EXPECT_THROW(m.chain("L1_coxa", "R2_foot"), InputError);    // another branch
  EXPECT_THROW(m.chain("base_link", "no_such_link"), InputError);
}

TEST(UrdfModel, GenericArmTreeAndChainForwardKinematics) {
  const UrdfModel m = UrdfModel::parse(kArm, "arm");
  EXPECT_EQ(m.root_link(), "base");
  EXPECT_DOUBLE_EQ(m.total_mass(), 1.0);
  const auto& j2 = m.joint("j2");
  EXPECT_EQ(j2.type, JointType::revolute);
  EXPECT_TRUE(std::isinf(j2.lower) && std::isinf(j2.upper));
  EXPECT_NEAR(j2.axis.norm(), 1.0, 1e-15);  // normalised from (0 0 2)
  const double a = 0.7, b = -1.1;
  const Eigen::Vector3d expected(0.3 * std::cos(a) + 0.2 * std::cos(a + b),
                                 0.3 * std::sin(a) + 0.2 * std::sin(a + b), 0.1);
  const Eigen::Vector3d tree = m.link_pose("tip", {{"j1", a}, {"j2", b}}).translation();
  EXPECT_LT((tree - expected).norm(), 1e-15);
  const SerialChain c = m.chain("base", "tip");
  const double q[2] = {a, b};
  EXPECT_LT((c.tip_position(q) - expected).norm(), 1e-15);
  EXPECT_LT((c.tip_pose(Eigen::Vector2d(a, b)).translation() - expected).norm(), 1e-15);
  EXPECT_THROW(m.link_poses({{"j3", 0.0}}), InputError);
  EXPECT_THROW(m.joint("j3"), InputError);
  EXPECT_THROW(c.tip_pose(Eigen::Vector3d::Zero()), InputError);
}

TEST(UrdfModel, TreeFkEqualsChainFkOnSteve) {
  const UrdfModel m = UrdfModel::load(kSteve);
  Rng rng(7);
  for (const std::string leg : kLegs) {
    const SerialChain c = m.chain("base_link", leg + "_foot");
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector3d q{rng.uniform(-1, 1), rng.uniform(-1.5, 1.5), rng.uniform(-2.6, 0.5)};
      const JointAngles angles{
          {leg + "_hip_yaw", q[0]}, {leg + "_hip_pitch", q[1]}, {leg + "_knee", q[2]}};
      const Eigen::Isometry3d tree = m.link_pose(leg + "_foot", angles);
      EXPECT_TRUE(tree.isApprox(c.tip_pose(q), 1e-12));
      EXPECT_LT((tree.translation() - c.tip_position(q.data())).norm(), 1e-12);
    }
  }
}

TEST(UrdfModel, ZeroAnglesPutTheStraightLegAlongItsSectorCentre) {
  const UrdfModel m = UrdfModel::load(kSteve);
  const auto poses = m.link_poses({});
  const double psi = 67.5 * M_PI / 180;
  EXPECT_LT((poses.at("L2_coxa").translation() - Eigen::Vector3d(0.0375, 0.10, 0)).norm(), 1e-15);
  const Eigen::Vector3d foot =
      Eigen::Vector3d(0.0375, 0.10, 0) + 0.30 * Eigen::Vector3d(std::cos(psi), std::sin(psi), 0);
  EXPECT_LT((poses.at("L2_foot").translation() - foot).norm(), 1e-15);
  EXPECT_LT((poses.at("others_link").translation() - Eigen::Vector3d(0, 0, 0.05)).norm(), 1e-15);
}

}  // namespace
}  // namespace gaitlab
