// The fk / ik / info subcommands, run as a user would (the built gaitlab binary).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/rng.hpp"
#include "robots/steve/steve_model.hpp"
#include "tests/gaitlab_binary.hpp"

namespace gaitlab::steve {
namespace {

using ::testing::HasSubstr;

std::filesystem::path temp_dir() {
  static const auto dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("gaitlab_cli_kinematics_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int code;
  std::string out;
  std::string err;
};

// Arguments are passed through the shell; tests only use safe characters (quoted anyway).
CliRun run(const std::string& args) {
  const std::string out = (temp_dir() / "stdout").string(), err = (temp_dir() / "stderr").string();
  const std::string cmd =
      std::string("'") + GAITLAB_BINARY + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::string csv(const Eigen::Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v[0], v[1], v[2]);
  return buf;
}

Eigen::Vector3d vec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

std::string write_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = slurp(default_urdf_path());
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("'" + from + "' not in the URDF");
  text.replace(at, from.size(), to);
  const auto path = (temp_dir() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(CliKinematics, FkIkRoundTrip) {
  const SteveModel model = SteveModel::load();
  Rng rng(42);
  double worst = 0;
  for (const auto& leg : model.legs()) {
    for (const char* solver : {"closed", "ceres"}) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d q{rng.uniform(-0.35, 0.35), rng.uniform(-1.2, 1.2),
                                rng.uniform(-2.4, -0.2)};
        const CliRun fk = run("fk --leg " + leg.name + " --angles=" + csv(q) + " --json");
        ASSERT_EQ(fk.code, 0) << fk.err;
        const auto f = nlohmann::json::parse(fk.out);
        EXPECT_EQ(f["leg"], leg.name);
        EXPECT_LT((vec(f["angles_rad"]) - q).norm(), 1e-15);
        const Eigen::Vector3d body = vec(f["foot_body_m"]);
        EXPECT_LT((body_to_leg(leg, body) - vec(f["foot_leg_m"])).norm(), 1e-12);
        for (const char* frame : {"body", "leg"}) {
          const Eigen::Vector3d point = std::string(frame) == "body" ? body : vec(f["foot_leg_m"]);
          const CliRun ik = run("ik --leg " + leg.name + " --point=" + csv(point) + " --frame " +
                                frame + " --solver " + solver + " --json");
          ASSERT_EQ(ik.code, 0) << ik.err;
          const auto i = nlohmann::json::parse(ik.out);
          ASSERT_TRUE(i["reachable"].get<bool>()) << ik.out;
          const CliRun back =
              run("fk --leg " + leg.name + " --angles=" + csv(vec(i["angles_rad"])) + " --json");
          ASSERT_EQ(back.code, 0) << back.err;
          const double err = (vec(nlohmann::json::parse(back.out)["foot_body_m"]) - body).norm();
          EXPECT_LT(err, 1e-6) << leg.name << " " << solver << " " << frame;
          worst = std::max(worst, err);
        }
      }
    }
  }
  std::printf("CLI fk -> ik -> fk: worst foot difference %.3g m\n", worst);
}

TEST(CliKinematics, UnreachableIsReportedWithExitZero) {
  for (const char* solver : {"closed", "ceres"}) {
    const CliRun r = run(std::string("ik --leg R3 --point=1,0,0 --json --solver ") + solver);
    EXPECT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j["reachable"].get<bool>());
    EXPECT_TRUE(j["angles_rad"].is_null());
  }
}

TEST(CliKinematics, InfoListsLegsJointsAndMasses) {
  const CliRun r = run("info --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["legs"].size(), 8u);
  EXPECT_EQ(j["legs"][5]["name"], "R2");
  EXPECT_NEAR(j["legs"][5]["psi_deg"].get<double>(), -67.5, 1e-12);
  EXPECT_NEAR(j["legs"][0]["mount_m"][0].get<double>(), 0.1125, 1e-15);
  EXPECT_EQ(j["legs"][0]["joints"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["legs"][0]["joints"][2]["lower_rad"].get<double>(), -2.6);
  EXPECT_DOUBLE_EQ(j["legs"][0]["joints"][2]["effort_nm"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["legs"][0]["tibia_m"].get<double>(), 0.15);
  EXPECT_NEAR(j["total_mass_kg"].get<double>(), 3.001, 1e-12);
  EXPECT_DOUBLE_EQ(j["masses_kg"]["others_link"].get<double>(), 0.70);
  const CliRun text = run("info");
  EXPECT_EQ(text.code, 0);
  EXPECT_THAT(text.out, HasSubstr("R4_knee"));
  EXPECT_THAT(text.out, HasSubstr("3.0010"));
}

TEST(CliKinematics, HelpStatesFramesAndUnits) {
  for (const char* cmd : {"fk", "ik", "info"}) {
    const CliRun r = run(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0);
    EXPECT_THAT(r.out, HasSubstr("rad")) << cmd;
    EXPECT_THAT(r.out, HasSubstr("x forward, y left, z up")) << cmd;
  }
  EXPECT_THAT(run("fk --help").out, HasSubstr("leg frame"));
  EXPECT_THAT(run("ik --help").out, HasSubstr("in m"));
}

// Every bad input: exit 2 and one line on stderr naming the problem.
TEST(CliKinematics, BadInputIsOneLineExitTwo) {
  const std::string malformed = (temp_dir() / "malformed.urdf").string();
  std::ofstream(malformed) << "<robot name=\"steve\"><link name=\"base_link\">";
  const std::string no_knee =
      write_variant("no_knee.urdf", "name=\"L3_knee\"", "name=\"L3_kneeX\"");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"fk --leg L1 --angles=0,0,0 --urdf /nonexistent/steve.urdf", "/nonexistent/steve.urdf"},
      {"ik --leg L1 --point=0.2,0,0 --urdf /nonexistent/steve.urdf", "/nonexistent/steve.urdf"},
      {"info --urdf /nonexistent/steve.urdf", "/nonexistent/steve.urdf"},
      {"fk --leg L1 --angles=0,0,0 --urdf " + malformed, malformed},
      {"info --urdf " + malformed, malformed},
      {"fk --leg L1 --angles=0,0,0 --urdf " + no_knee, "URDF leg L3: no joint 'L3_knee'"},
      {"ik --leg L1 --point=0.2,0,0 --urdf " + no_knee, "URDF leg L3: no joint 'L3_knee'"},
      {"info --urdf " + no_knee, "URDF leg L3: no joint 'L3_knee'"},
      {"fk --leg L5 --angles=0,0,0", "unknown leg 'L5'"},
      {"ik --leg X1 --point=0.2,0,0", "unknown leg 'X1'"},
      {"fk --leg L1 --angles=0,nan,0", "'nan' is not finite"},
      {"fk --leg L1 --angles=0,abc,0", "'abc' is not a number"},
      {"fk --leg L1 --angles=0,0", "expected 3 comma-separated values, got 2"},
      {"fk --leg L1 --angles=0,0,0,0", "expected 3 comma-separated values, got 4"},
      {"ik --leg L1 --point=0.2,0", "expected 3 comma-separated values, got 2"},
      {"ik --leg L1 --point=0.2,inf,0", "'inf' is not finite"},
      {"ik --leg L1 --point=0.2,0,0 --frame world", "unknown frame 'world'"},
      {"ik --leg L1 --point=0.2,0,0 --solver newton", "unknown solver 'newton'"},
      {"ik --leg L1 --point=0.2,0,0 --solver ceres --seed=1,2", "--seed"},
  };
  for (const auto& [args, expected] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_THAT(r.err, HasSubstr(expected)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

}  // namespace
}  // namespace gaitlab::steve
