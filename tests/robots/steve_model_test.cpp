#include "robots/steve/steve_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace gaitlab::steve {
namespace {

using ::testing::HasSubstr;

std::string steve_text() {
  std::ifstream in(default_urdf_path());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes a variant of steve.urdf with each `from` replaced by its `to` (each must occur).
std::string variant(const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = steve_text();
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("variant: '" + from + "' not in the URDF");
    text.replace(at, from.size(), to);
  }
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gaitlab_steve_model_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string variant(const std::string& name, const std::string& from, const std::string& to) {
  return variant(name, {{from, to}});
}

std::string load_error(const std::string& path) {
  try {
    SteveModel::load(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

TEST(SteveModel, LegsHaveTheStatedGeometry) {
  const SteveModel m = SteveModel::load();
  const double xs[] = {0.1125, 0.0375, -0.0375, -0.1125};
  const double psis[] = {22.5, 67.5, 112.5, 157.5};
  for (int i = 0; i < kLegCount; ++i) {
    const LegGeometry& leg = m.leg(i);
    const double side = i < 4 ? 1.0 : -1.0;
    EXPECT_EQ(leg.name, std::string(i < 4 ? "L" : "R") + std::to_string(i % 4 + 1));
    EXPECT_EQ(leg.index, i);
    EXPECT_LT((leg.mount - Eigen::Vector3d(xs[i % 4], side * 0.10, 0)).norm(), 1e-15) << leg.name;
    EXPECT_NEAR(leg.psi, side * psis[i % 4] * M_PI / 180, 1e-15) << leg.name;
    EXPECT_DOUBLE_EQ(leg.coxa, 0.05);
    EXPECT_DOUBLE_EQ(leg.femur, 0.10);
    EXPECT_DOUBLE_EQ(leg.tibia, 0.15);
    EXPECT_EQ(leg.joints[kHipYaw].name, leg.name + "_hip_yaw");
    EXPECT_EQ(leg.joints[kKnee].name, leg.name + "_knee");
    EXPECT_DOUBLE_EQ(leg.joints[kHipYaw].lower, -M_PI / 4);
    EXPECT_DOUBLE_EQ(leg.joints[kHipYaw].upper, M_PI / 4);
    EXPECT_DOUBLE_EQ(leg.joints[kHipPitch].lower, -M_PI / 2);
    EXPECT_DOUBLE_EQ(leg.joints[kHipPitch].upper, M_PI / 2);
    EXPECT_DOUBLE_EQ(leg.joints[kKnee].lower, -2.6);
    EXPECT_DOUBLE_EQ(leg.joints[kKnee].upper, 0.5);
    for (const auto& j : leg.joints) {
      EXPECT_DOUBLE_EQ(j.effort, 1.0);
      EXPECT_DOUBLE_EQ(j.velocity, 6.0);
    }
    EXPECT_EQ(leg.chain.root_link, "base_link");
    EXPECT_EQ(leg.chain.tip_link, leg.name + "_foot");
    EXPECT_EQ(&m.leg(leg.name), &leg);
  }
}

TEST(SteveModel, LegIndexAndNames) {
  EXPECT_EQ(SteveModel::leg_index("L1"), 0);
  EXPECT_EQ(SteveModel::leg_index("L4"), 3);
  EXPECT_EQ(SteveModel::leg_index("R2"), 5);
  EXPECT_EQ(SteveModel::leg_index("R4"), 7);
  for (const char* bad : {"R5", "l1", "", "L0"}) {
    try {
      SteveModel::leg_index(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("'" + std::string(bad) + "'"));
      EXPECT_THAT(e.what(), HasSubstr("L1, L2, L3, L4, R1, R2, R3, R4"));
    }
  }
  const SteveModel m = SteveModel::load();
  EXPECT_THROW(m.leg(8), InputError);
  EXPECT_THROW(m.leg(-1), InputError);
}

TEST(SteveModel, Masses) {
  const SteveModel m = SteveModel::load();
  EXPECT_NEAR(m.total_mass(), 3.001, 1e-12);
  EXPECT_DOUBLE_EQ(m.link_mass("base_link"), 0.78);
  EXPECT_DOUBLE_EQ(m.link_mass("others_link"), 0.70);
  EXPECT_DOUBLE_EQ(m.link_mass("imu_link"), 0.001);
  EXPECT_DOUBLE_EQ(m.link_mass("R4_coxa"), 0.07);
  EXPECT_DOUBLE_EQ(m.link_mass("R4_femur"), 0.08);
  EXPECT_DOUBLE_EQ(m.link_mass("R4_tibia"), 0.03);
  EXPECT_DOUBLE_EQ(m.link_mass("R4_foot"), 0.01);
  double sum = 0;
  for (const auto& [_, mass] : m.link_masses()) sum += mass;
  EXPECT_NEAR(sum, m.total_mass(), 1e-15);
  EXPECT_EQ(m.link_masses().size(), 35u);
  EXPECT_THROW(m.link_mass("nope"), InputError);
}

TEST(SteveModel, LegMissingAJointIsNamed) {
  // Renaming keeps the tree intact (urdfdom still parses it) but the leg lacks 'L3_knee'.
  const auto path = variant("no_knee.urdf", "name=\"L3_knee\"", "name=\"L3_kneeX\"");
  const std::string e = load_error(path);
  EXPECT_THAT(e, HasSubstr("URDF leg L3: no joint 'L3_knee'"));
  EXPECT_THAT(e, HasSubstr(path));
}

TEST(SteveModel, LegMissingItsFootIsNamed) {
  // The foot link renamed (and its joint re-pointed, so the file stays a valid URDF).
  const auto path =
      variant("no_foot.urdf", {{"<link name=\"R2_foot\">", "<link name=\"R2_toe\">"},
                               {"<child link=\"R2_foot\"/>", "<child link=\"R2_toe\"/>"}});
  EXPECT_THAT(load_error(path), HasSubstr("URDF leg R2: no link 'R2_foot'"));
}

TEST(SteveModel, UnexpectedAxisOrOriginIsAnInputError) {
  const std::string knee_axis =
      "<parent link=\"L2_femur\"/>\n    <child link=\"L2_tibia\"/>\n"
      "    <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 -1 0\"/>";
  const auto flipped =
      variant("flipped_knee.urdf", knee_axis,
              "<parent link=\"L2_femur\"/>\n    <child link=\"L2_tibia\"/>\n"
              "    <origin xyz=\"0.1 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>");
  EXPECT_THAT(load_error(flipped), HasSubstr("URDF leg L2: joint 'L2_knee' axis must be (0 -1 0)"));
  const auto offset =
      variant("offset_knee.urdf", knee_axis,
              "<parent link=\"L2_femur\"/>\n    <child link=\"L2_tibia\"/>\n"
              "    <origin xyz=\"0.1 0.01 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 -1 0\"/>");
  EXPECT_THAT(load_error(offset), HasSubstr("URDF leg L2: joint 'L2_knee' origin"));
  const auto tilted = variant("tilted_yaw.urdf", "rpy=\"0 0 0.39269908169872414\"",
                              "rpy=\"0.1 0 0.39269908169872414\"");
  EXPECT_THAT(load_error(tilted), HasSubstr("URDF leg L1: joint 'L1_hip_yaw' origin rotation"));
  const auto fixed = variant("fixed_yaw.urdf", "<joint name=\"R4_hip_yaw\" type=\"revolute\">",
                             "<joint name=\"R4_hip_yaw\" type=\"fixed\">");
  EXPECT_THAT(load_error(fixed), HasSubstr("URDF leg R4: joint 'R4_hip_yaw' must be revolute"));
}

TEST(SteveModel, MissingOrMalformedFileIsNamed) {
  EXPECT_THAT(load_error("/nonexistent/steve.urdf"), HasSubstr("/nonexistent/steve.urdf"));
  const auto truncated = variant("truncated.urdf", "</robot>", "");
  EXPECT_THAT(load_error(truncated), HasSubstr(truncated));
}

}  // namespace
}  // namespace gaitlab::steve
