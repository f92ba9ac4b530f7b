// Every bad input, run as the user runs it: exit 2, exactly one line on stderr naming the flag or
// file, and the output folder byte-identical before and after. Each row must be refused before
// any physics runs, so the whole table takes seconds.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_fixture.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::Outcome;

struct Row {
  std::string args;  // {out}: a folder holding a sentinel file; {dir}: the test's folder
  std::string what;  // the message names this (the flag or file)
};

// Where the command has an output, it is {out} (or a file inside it), so the row checks that
// nothing there is written, replaced or removed.
const std::vector<Row> kRows = {
    // Unknown flags and missing values: one line, the unknown flag named first.
    {"optimise --bogus", "'--bogus'"},
    {"optimise --bogus --out {out}", "--bogus"},
    {"optimise", "--out is required"},
    {"fk --leg L1", "--angles is required"},
    {"--bogus", "--bogus"},
    {"optimise --population --out {out}", "--population"},
    {"optimise --problem zdt1 --out ''", "--out"},
    {"truefront --problem zdt1 --points 10 --out ''", "--out"},
    // Unsigned options: negatives, exponents and values past the stated limits.
    {"optimise --population -6 --out {out}", "--population"},
    {"optimise --population 100001 --out {out}", "--population"},
    {"optimise --generations 1e23 --out {out}", "--generations"},
    {"optimise --generations 0 --out {out}", "--generations"},
    {"optimise --evaluations -1 --out {out}", "--evaluations"},
    {"optimise --seed -1 --out {out}", "--seed"},
    {"optimise --seed 4294967296 --out {out}", "--seed"},
    {"optimise --seed 0x10 --out {out}", "--seed"},
    {"optimise --threads -1 --out {out}", "--threads"},
    {"optimise --problem dtlz2:1 --out {out}", "dtlz2:1"},
    {"optimise --problem dtlz2:-3 --out {out}", "dtlz2:-3"},
    // Optimiser settings: unknown keys, wrong kinds, out of range, on an optimiser without.
    {"optimise --problem zdt1 --optimiser nsga2 --set foo=1 --out {out}", "--set"},
    {"optimise --problem zdt1 --optimiser nsga2 --set eta_c --out {out}", "--set"},
    {"optimise --problem zdt1 --optimiser nsga2 --set eta_c=x --out {out}", "--set"},
    {"optimise --problem zdt1 --optimiser nsga2 --set eta_c=-1 --out {out}", "--set"},
    {"optimise --problem zdt1 --optimiser nsga2 --set eta_c=1 --set eta_c=2 --out {out}", "--set"},
    {"optimise --problem zdt1 --optimiser moead --set decomposition=pbx --out {out}", "--set"},
    {"optimise --problem zdt1 --optimiser random --set eta_c=1 --out {out}", "--set"},
    {"experiment --seeds 1 --problems zdt1 --optimisers v --variant v=nsga2:foo=1 --generations 1 "
     "--out {out}",
     "--variant"},
    {"experiment --seeds 1 --problems zdt1 --optimisers v --variant v --generations 1 --out {out}",
     "--variant"},
    {"optimise --checkpoint-every 0 --out {out}", "--checkpoint-every"},
    {"optimise --checkpoint-every -3 --out {out}", "--checkpoint-every"},
    {"optimise --checkpoint-seconds nan --out {out}", "--checkpoint-seconds"},
    {"optimise --checkpoint-seconds -1 --out {out}", "--checkpoint-seconds"},
    {"experiment --seeds -1 --problems zdt1 --optimisers nsga2 --generations 1 --out {out}",
     "--seeds"},
    {"experiment --seeds 1 --problems zdt1 --optimisers nsga2 --generations -1 --out {out}",
     "--generations"},
    {"experiment --seeds 1 --problems zdt1,zdt1 --optimisers nsga2 --generations 1 --out {out}",
     "zdt1"},
    {"table --seeds -1 --out {out}", "--seeds"},
    {"table --first-seed 0 --out {out}", "--first-seed"},
    {"table --generations 1e3 --out {out}", "--generations"},
    {"truefront --problem zdt1 --points -1 --out {out}/t.csv", "--points"},
    {"truefront --problem zdt1 --points 1e9 --out {out}/t.csv", "--points"},
    {"truefront --problem zdt1 --points 1000001 --out {out}/t.csv", "--points"},
    {"truefront --problem dtlz2:x --points 10 --out {out}/t.csv", "dtlz2:x"},
    {"bench --rollouts -1", "--rollouts"},
    {"bench --seconds-per-case nan", "--seconds-per-case"},
    {"bench --evaluations 20 --optimiser nope", "nope"},
    // Reals: NaN, inf and values outside the stated physical ranges.
    {"walk --speed nan --trace {out}/trace.csv", "--speed"},
    {"walk --speed 1e308 --trace {out}/trace.csv", "--speed"},
    {"walk --speed -0.1", "--speed"},
    // Physics options (walk, converge, servo and table share them).
    {"walk --substeps 0 --trace {out}/trace.csv", "--substeps"},
    {"walk --substeps -1", "--substeps"},
    {"walk --substeps 1e9", "--substeps"},
    {"walk --substeps nan", "--substeps"},
    {"walk --substeps 65", "--substeps"},
    {"walk --servo pid", "--servo"},
    {"walk --engine foo --trace {out}/trace.csv", "bullet or mujoco"},
    {"walk --engine mujoco --servo motor --trace {out}/trace.csv", "MuJoCo"},
    {"table --engine ode --out {out}", "--engine"},
    {"bench --engine bullet,ode", "--engine"},
    {"walk --kp 0", "--kp"},
    {"walk --kp nan", "--kp"},
    {"walk --kd -1", "--kd"},
    {"converge --substeps 0", "--substeps"},
    {"converge --random 0", "--random"},
    {"converge --random 2 --params {out}/sentinel.txt", "--random"},
    {"table --substeps nan --out {out}", "--substeps"},
    {"table --kp -3 --out {out}", "--kp"},
    {"walk --direction nan", "--direction"},
    {"walk --turn nan", "--turn"},
    {"walk --turn inf", "--turn"},
    {"walk --seconds 1e308", "--seconds"},
    {"walk --seconds 1e-9", "--seconds"},
    {"walk --seconds 0.003", "--seconds"},
    {"walk --seconds 0x10", "--seconds"},
    {"walk --params {dir}/fast.toml --trace {out}/trace.csv", "no finite initial foot point"},
    {"stand --others-mass nan", "--others-mass"},
    {"stand --others-mass 1e308", "--others-mass"},
    {"stand --others-mass 0", "--others-mass"},
    {"stand --seconds 0.003", "--seconds"},
    // Comma lists: one strict parser.
    {"fk --leg L1 --angles 0,0,0,", "--angles"},
    {"fk --leg L1 --angles 0x10,0,0", "--angles"},
    {"fk --leg L1 --angles 0,,0", "--angles"},
    {"fk --leg L1 --angles 0,0,nan", "--angles"},
    {"fk --leg L1 --angles 0,0", "--angles"},
    {"ik --leg L1 --solver ceres --point 1e308,1e308,1e308", "--point"},
    {"ik --leg L1 --point 0.1,0.1,inf", "--point"},
    {"ik --leg L1 --solver ceres --point 0.2,0.1,-0.1 --seed 0,0,1e9", "--seed"},
    {"optimise --optimiser nlopt:LN_BOBYQA --weights 1,0x10 --out {out}", "--weights"},
    // Files that are not regular files: refused before they are read.
    {"walk --params {dir}", "--params"},
    {"walk --params /dev/zero", "--params"},
    {"walk --params {dir}/missing.toml", "--params"},
    {"optimise --start /dev/zero --out {out}", "--start"},
    {"optimise --start {dir} --out {out}", "--start"},
    {"optimise --space /dev/zero --out {out}", "--space"},
    {"info --urdf /dev/zero", "--urdf"},
    {"indicators --front /dev/zero", "--front"},
    {"indicators --front {dir}", "--front"},
    {"evaluate --problem zdt1 --in /dev/zero --out {out}/f.csv", "--in"},
    // Space files: wrong TOML types name file, parameter and key; several problems, one line.
    {"optimise --space {dir}/free0.toml --out {out}", "speed: 'free' must be true or false"},
    {"optimise --space {dir}/type5.toml --out {out}", "speed: 'type' must be a string"},
    {"optimise --space {dir}/many.toml --out {out}", "2 problems"},
    // Options that do nothing for the chosen optimiser or problem, and duplicate objectives.
    {"optimise --problem zdt1 --space {dir}/free0.toml --out {out}", "--space"},
    {"optimise --problem zdt1 --objectives speed --out {out}", "--objectives"},
    {"optimise --problem zdt1:3 --out {out}", "zdt1"},
    {"optimise --problem gait-basic:3 --out {out}", "gait-basic:3"},
    {"optimise --optimiser ga --weights 1 --out {out}", "--weights"},
    {"optimise --optimiser nlopt:LN_BOBYQA --population 10 --out {out}", "--population"},
    {"optimise --optimiser random --around-start --out {out}", "--around-start"},
    {"optimise --optimiser nsga2 --objectives speed,speed --out {out}", "'speed' is named twice"},
    {"optimise --optimiser nsga2 --objectives speed, --out {out}", "--objectives"},
    // In terms of the flags the user has: ga keeps 4 elites, there is no --elites option.
    {"optimise --optimiser ga --population 4 --out {out}", "--population >= 5"},
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// Every path under `dir` with its bytes (folders as "/"): equal snapshots, identical folders.
// gaitlab.lock is left out: it names the pid of the last command that opened the folder.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    if (rel == "gaitlab.lock") continue;
    if (e.is_directory()) {
      files[rel] = "/";
      continue;
    }
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    files[rel] = s.str();
  }
  return files;
}

class BadInput : public testing::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    const char* space_head = "base = \"basic\"\n[[parameter]]\nname = \"speed\"\n";
    write("free0.toml", std::string(space_head) + "lower = 0.02\nupper = 0.15\nfree = 0\n");
    write("type5.toml", std::string(space_head) + "lower = 0.02\nupper = 0.15\ntype = 5\n");
    write("many.toml", std::string(space_head) +
                           "lower = 0.02\nupper = 0.15\nfree = \"no\"\n"
                           "[[parameter]]\nname = \"walk_height\"\nlower = 1\nupper = 0\n");
    write("fast.toml", "speed = 1e308\n");
  }

  // A fresh output folder with a sentinel file for each row.
  fs::path fresh_out() const {
    const fs::path out = dir_ / "out";
    fs::remove_all(out);
    fs::create_directories(out);
    std::ofstream(out / "sentinel.txt") << "kept as it was\n";
    return out;
  }
};

TEST_F(BadInput, EveryRowExitsTwoWithOneLineAndWritesNothing) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const Row& row : kRows) {
    const fs::path out = fresh_out();
    const std::string args =
        replace_all(replace_all(row.args, "{out}", out.string()), "{dir}", dir_.string());
    const auto before = snapshot(out);
    const Outcome r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
    EXPECT_THAT(r.err, ::testing::StartsWith("gaitlab: error: ")) << args;
    EXPECT_THAT(r.err, ::testing::HasSubstr(row.what)) << args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(snapshot(out), before) << args << ": the output folder changed";
  }
  // Nothing above may start a rollout or an optimisation: ~80 rows of parsing and loading.
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 60.0) << "some row ran physics before refusing its input";
}

// The limits are stated where the user looks for them.
TEST_F(BadInput, HelpStatesTheLimits) {
  const Outcome r = run("optimise --help");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* limit : {"1..100000", "1..1000000", "0..4294967295", "0..1024"})
    EXPECT_THAT(r.out, ::testing::HasSubstr(limit)) << limit;
  const Outcome w = run("walk --help");
  ASSERT_EQ(w.code, 0) << w.err;
  for (const char* limit : {"0..1 m/s", "-360..360 deg/s", "0.00694444..3600 s"})
    EXPECT_THAT(w.out, ::testing::HasSubstr(limit)) << limit;
  EXPECT_THAT(run("stand --help").out, ::testing::HasSubstr("0.01..100 kg"));
  EXPECT_THAT(run("truefront --help").out, ::testing::HasSubstr("1..1000000"));
}

TEST_F(BadInput, VersionComesFromTheProject) {
  const Outcome r = run("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::MatchesRegex("gaitlab [0-9]+\\.[0-9]+\\.[0-9]+\n"));
}

// Strict lists still take what they should: signs, exponents, decimals.
TEST_F(BadInput, StrictListsAcceptPlainNumbers) {
  const Outcome r = run("fk --leg L1 --angles -0.1,1e-1,.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["angles_rad"], nlohmann::json::parse("[-0.1, 0.1, 0.5]"));
}

// A run folder whose history.csv is binary: the message quotes it printable and bounded, on one
// line, and the folder is left as it was.
TEST_F(BadInput, BinaryHistoryIsQuotedPrintable) {
  const std::string out = path("run");
  const std::string base = "optimise --problem zdt1 --optimiser nsga2 --population 8 --out " + out;
  ASSERT_EQ(run(base + " --generations 1").code, 0);
  std::string junk = "# gaitlab\n";
  for (int rep = 0; rep < 20; ++rep)
    for (int c = 1; c < 256; ++c)
      if (c != '\n' && c != '\r' && c != ',' && c != '#') junk += static_cast<char>(c);
  junk += "\n";
  std::ofstream(fs::path(out) / "history.csv", std::ios::binary) << junk;
  const auto before = snapshot(out);
  const Outcome r = run(base + " --generations 2 --resume");
  EXPECT_EQ(r.code, 2) << r.err.substr(0, 300);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_THAT(r.err, ::testing::HasSubstr("history.csv"));
  EXPECT_LE(r.err.size(), 2100u);
  EXPECT_TRUE(std::all_of(r.err.begin(), r.err.end() - 1, [](char c) {
    return c >= 0x20 && c < 0x7f;
  })) << "non-printable bytes in the message";
  EXPECT_EQ(snapshot(out), before);
}

}  // namespace
}  // namespace gaitlab
