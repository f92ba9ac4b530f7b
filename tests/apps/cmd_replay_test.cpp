// gaitlab replay as the user runs it: the page replays the same walk `gaitlab walk` runs, several
// walks in one page, a run folder's front member by row, and its bad input (exit 2, nothing
// written) and a missing three.js (exit 1, naming the file).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/paths.hpp"
#include "robots/steve/replay.hpp"
#include "tests/cli_fixture.hpp"

namespace gaitlab {
namespace {

using ::testing::HasSubstr;
using testing::Outcome;
class CmdReplay : public testing::CliTest {};

const std::string kTrained = source_path("tests/data/params/trained_tripod.toml");

TEST_F(CmdReplay, TrainedTripodPageIsTheWalkAndSmall) {
  const auto j = run_json("replay --params " + kTrained + " --out " + path("page.html"));
  ASSERT_EQ(j["walks"].size(), 1u) << j.dump();
  const auto walk = run_json("walk --params " + kTrained);
  const auto& w = j["walks"][0];
  EXPECT_EQ(w["label"], "trained_tripod");
  EXPECT_EQ(w["gait"], "tripod");  // the file's own gait; no --gait needed
  for (auto* f : {"speed_mps", "slip_ratio", "support_ratio", "rotation_deg", "gyro_deg"})
    EXPECT_EQ(w[f], walk[f]) << f;  // the replayed walk is the walk, bit for bit
  const std::string html = read("page.html");
  EXPECT_EQ(html.size(), j["bytes"].get<std::size_t>());
  EXPECT_LT(html.size(), 3'000'000u);  // a 5 s walk, three.js included
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_THAT(html, HasSubstr("REVISION=\"111\""));            // three.js inlined
  EXPECT_THAT(html, ::testing::Not(HasSubstr("src=\"http")));  // nothing fetched at view time
  const auto data = nlohmann::json::parse(steve::replay_data_json(html));
  EXPECT_EQ(data["walks"][0]["steps"], 720);  // 5 s of 5/720 s control steps
}

TEST_F(CmdReplay, SeveralWalksInOnePagePresetFirst) {
  const std::string tripod = source_path("tests/data/params/tripod.toml");
  const auto j = run_json("replay --seconds 0.5 --preset --params " + kTrained + " --params " +
                          tripod + " --out " + path("page.html"));
  ASSERT_EQ(j["walks"].size(), 3u) << j.dump();
  EXPECT_EQ(j["walks"][0]["label"], "tripod preset");
  EXPECT_EQ(j["walks"][1]["label"], "trained_tripod");
  EXPECT_EQ(j["walks"][2]["label"], "tripod");
  // The thesis's untrained tripod is the preset: the same walk twice.
  EXPECT_EQ(j["walks"][0]["speed_mps"], j["walks"][2]["speed_mps"]);
  EXPECT_NE(j["walks"][0]["speed_mps"], j["walks"][1]["speed_mps"]);
  const auto data = nlohmann::json::parse(steve::replay_data_json(read("page.html")));
  ASSERT_EQ(data["walks"].size(), 3u);
  EXPECT_EQ(data["walks"][1]["fields"][0]["name"], "speed_mps");
  EXPECT_EQ(data["walks"][1]["fields"][0]["value"], j["walks"][1]["speed_mps"]);
}

TEST_F(CmdReplay, RunFolderMemberReplaysItsFrontRow) {
  const std::string run_dir = path("run");
  const Outcome opt =
      run("optimise --optimiser nsga2 --gait tripod --population 4 --generations "
          "2 --seed 3 --out " +
          run_dir);
  ASSERT_EQ(opt.code, 0) << opt.err;
  const auto j =
      run_json("replay --run " + run_dir + " --member 0 --member 1 --out " + path("page.html"));
  ASSERT_EQ(j["walks"].size(), 2u) << j.dump();
  for (int k = 0; k < 2; ++k) {
    const auto& w = j["walks"][k];
    EXPECT_EQ(w["label"], "run row " + std::to_string(k));
    // The replayed walk achieves what front.csv recorded for that row.
    EXPECT_EQ(w["speed_mps"], w["front_csv"]["speed"]) << w.dump();
    EXPECT_EQ(w["gyro_deg"], w["front_csv"]["gyro"]) << w.dump();
    EXPECT_EQ(w["slip_ratio"], w["front_csv"]["m.slip_ratio"]) << w.dump();
  }
  expect_input_error("replay --run " + run_dir + " --member 99 --out " + path("x.html"),
                     "--member 99: '" + run_dir + "/front.csv' has no row 99");
  expect_input_error("replay --member 0 --out " + path("x.html"), "--member needs --run");
  expect_input_error("replay --run " + run_dir + " --out " + path("x.html"), "needs --member");
  // A single-objective run has no per-row point files.
  const std::string ga = path("ga");
  ASSERT_EQ(
      run("optimise --optimiser ga --gait basic --population 6 --generations 1 --out " + ga).code,
      0);
  expect_input_error("replay --run " + ga + " --member 0 --out " + path("x.html"),
                     "front/000.toml' is missing");
  EXPECT_FALSE(std::filesystem::exists(path("x.html")));
}

TEST_F(CmdReplay, BadInputWritesNothing) {
  write("page.html", "mine");
  expect_input_error("replay --out " + path("page.html"), "--out");
  EXPECT_EQ(read("page.html"), "mine");
  expect_input_error("replay --params " + path("absent.toml") + " --out " + path("new.html"),
                     "--params");
  write("bad.toml", "speeed = 1\n");
  expect_input_error("replay --params " + path("bad.toml") + " --out " + path("new.html"),
                     "speeed");
  expect_input_error("replay --gait basic --params " + kTrained + " --out " + path("new.html"),
                     "is a tripod walk but --gait is basic");
  expect_input_error("replay --spacing -1 --out " + path("new.html"), "--spacing");
  expect_input_error("replay --rotation-path spiral --out " + path("new.html"), "--rotation-path");
  EXPECT_FALSE(std::filesystem::exists(path("new.html")));
  const Outcome forced = run("replay --seconds 0.1 --force --out " + path("page.html"));
  EXPECT_EQ(forced.code, 0) << forced.err;
  EXPECT_NE(read("page.html"), "mine");
}

TEST_F(CmdReplay, MissingThreeJsIsAnInstallationFaultNamingTheFile) {
  ::setenv("GAITLAB_THREE_DIR", path("no-three").c_str(), 1);
  const Outcome r = run("replay --seconds 0.1 --out " + path("page.html"));
  ::unsetenv("GAITLAB_THREE_DIR");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr(path("no-three") + "/three.min.js"));
  EXPECT_THAT(r.err, HasSubstr("libjs-three"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("page.html")));
}

}  // namespace
}  // namespace gaitlab
