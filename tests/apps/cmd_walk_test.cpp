// gaitlab walk as the user runs it: the turning report (yaw commanded and achieved, path-radius
// error) in --json and text, --rotation-path and its bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/paths.hpp"
#include "tests/cli_fixture.hpp"

namespace gaitlab {
namespace {

using testing::Outcome;
class CmdWalk : public testing::CliTest {};

TEST_F(CmdWalk, TurningWalkReportsYawCommandedAndPathRadiusError) {
  const auto j = run_json("walk --gait tripod --speed 0.05 --turn 20");
  ASSERT_TRUE(j.contains("yaw_commanded_deg")) << j.dump();
  EXPECT_DOUBLE_EQ(j["yaw_commanded_deg"].get<double>(), 100.0);  // 20 deg/s x 5 s
  EXPECT_GT(j["yaw_change_deg"].get<double>(), 50.0);
  ASSERT_TRUE(j["path_radius_error_m"].is_number());
  // The commanded circle: radius 0.05 / (20 deg/s in rad/s) about (0, radius).
  const double radius = 0.05 / (20 * M_PI / 180);
  EXPECT_NEAR(
      j["path_radius_error_m"].get<double>(),
      std::hypot(j["forward_m"].get<double>(), j["lateral_m"].get<double>() - radius) - radius,
      1e-9);
  const Outcome text = run("walk --gait tripod --turn 20");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, ::testing::HasSubstr("deg commanded  path radius error"));
}

TEST_F(CmdWalk, StraightWalkHasNoPathRadius) {
  const auto j = run_json("walk --gait basic --seconds 0.5");
  EXPECT_EQ(j["yaw_commanded_deg"].get<double>(), 0.0);
  EXPECT_TRUE(j["path_radius_error_m"].is_null()) << j.dump();
  const Outcome text = run("walk --gait basic --seconds 0.5");
  EXPECT_THAT(text.out, ::testing::Not(::testing::HasSubstr("path radius")));
}

TEST_F(CmdWalk, RotationPathTwistIsTheEarlierPlannerAndStraightWalksIgnoreIt) {
  const auto circle = run_json("walk --gait tripod --speed 0 --turn 20 --seconds 1");
  const auto twist =
      run_json("walk --gait tripod --speed 0 --turn 20 --seconds 1 --rotation-path twist");
  EXPECT_NE(circle["yaw_change_deg"], twist["yaw_change_deg"]);
  EXPECT_EQ(run_json("walk --gait basic --seconds 1").dump(),
            run_json("walk --gait basic --seconds 1 --rotation-path twist").dump());
  expect_input_error("walk --rotation-path spiral", "--rotation-path");
}

TEST_F(CmdWalk, HelpSaysForwardMeansLittleForATurn) {
  const Outcome r = run("walk --help");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("mean little"));
  EXPECT_THAT(r.out, ::testing::HasSubstr("--rotation-path"));
}

// Every field `walk --json` prints has a row in docs/commands.md's field table, and every row
// is a field it prints: the table cannot fall behind the record (robots/steve/walk_record.cpp).
TEST_F(CmdWalk, EveryJsonFieldIsDocumentedAndEveryDocumentedFieldPrinted) {
  const auto j = run_json("walk --seconds 0.2 --json");
  std::ifstream in(source_path("docs/commands.md"));
  ASSERT_TRUE(in) << "docs/commands.md";
  std::set<std::string> documented;
  bool in_table = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_table = line == "## gaitlab walk --json fields";
    if (in_table && line.rfind("| `", 0) == 0) {
      const auto end = line.find('`', 3);
      ASSERT_NE(end, std::string::npos) << line;
      EXPECT_TRUE(documented.insert(line.substr(3, end - 3)).second) << "twice: " << line;
    }
  }
  ASSERT_FALSE(documented.empty()) << "no '## gaitlab walk --json fields' table";
  for (auto it = j.begin(); it != j.end(); ++it)
    EXPECT_TRUE(documented.count(it.key())) << it.key() << " is printed but not documented";
  for (const std::string& name : documented)
    EXPECT_TRUE(j.contains(name)) << name << " is documented but not printed";
}

}  // namespace
}  // namespace gaitlab
