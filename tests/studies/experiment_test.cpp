// gaitlab experiment, run as the user runs it: the grid's files, resume without redoing finished
// runs (after deleted files and after a kill -9), thread-count independence, bad inputs.
#include "studies/experiment.hpp"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/csv.hpp"
#include "driver/run_folder.hpp"
#include "optimisers/random_search.hpp"
#include "optimisers/registry.hpp"
#include "tests/cli_fixture.hpp"
#include "tests/gaitlab_binary.hpp"

extern char** environ;

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

// The grid of the brief: 3 optimisers x 2 cheap problems x 5 seeds, a small budget.
const std::string kGrid =
    "experiment --problems zdt1,dtlz2 --optimisers nsga2,random,ga --seeds 5 --evaluations 400 "
    "--population 20";
const std::vector<std::string> kIndicators{"hypervolume", "igd",         "igd_plus",
                                           "gd",          "convergence", "spread"};

using testing::Outcome;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs.csv without its last column (seconds, the only field that may differ between runs).
std::string without_seconds(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

class Experiment : public testing::CliTest {};

TEST_F(Experiment, GridWritesEveryFileWithTheRightRowsAndColumns) {
  const auto j = run_json(kGrid + " --threads 1 --out " + path("e"));
  EXPECT_EQ(j["runs"], 30);
  EXPECT_EQ(j["executed"], 30);
  EXPECT_EQ(j["skipped"], 0);
  EXPECT_EQ(j["resumed"], 0);
  EXPECT_EQ(j["references"]["zdt1"], nlohmann::json::parse("[1.1, 1.1]"));

  const CsvTable runs = read_csv(path("e/runs.csv"));
  std::vector<std::string> columns{"problem",     "optimiser",   "seed",
                                   "generations", "evaluations", "front_size"};
  columns.insert(columns.end(), kIndicators.begin(), kIndicators.end());
  columns.push_back("seconds");
  EXPECT_EQ(runs.columns, columns);
  EXPECT_FALSE(runs.comments.empty());
  ASSERT_EQ(runs.rows.size(), 30u);
  std::set<std::string> cells;
  std::size_t history_rows = 0;
  for (std::size_t i = 0; i < runs.rows.size(); ++i) {
    const auto& r = runs.rows[i];
    cells.insert(r[0] + "/" + r[1] + "/" + r[2]);
    const double evaluations = runs.number(i, runs.column("evaluations"));
    EXPECT_GE(evaluations, 400);  // the budget is reached, by less than one generation more
    EXPECT_LT(evaluations, 420);
    history_rows += static_cast<std::size_t>(runs.number(i, runs.column("generations"))) + 1;
    const double hv = runs.number(i, runs.column("hypervolume"));
    EXPECT_GE(hv, 0.0);
    EXPECT_TRUE(std::isfinite(runs.number(i, runs.column("igd"))));
    // Spread (Deb's Delta) is for two objectives: NA on the 3-objective DTLZ2,
    // NA too on a front of fewer than 2 points (ga converging to one point).
    EXPECT_EQ(r[runs.column("spread")] == "NA",
              r[0] == "dtlz2" || runs.number(i, runs.column("front_size")) < 2)
        << r[0] << " " << r[1];
    EXPECT_TRUE(fs::exists(path("e/runs/" + r[0] + "/" + r[1] + "/seed" + r[2] + "/front.csv")));
  }
  EXPECT_EQ(cells.size(), 30u);
  EXPECT_TRUE(cells.count("dtlz2/ga/5"));

  const CsvTable history = read_csv(path("e/history.csv"));
  EXPECT_EQ(history.columns[3], "generation");
  EXPECT_EQ(history.columns[4], "evaluations");
  EXPECT_EQ(history.rows.size(), history_rows);
  // Evaluations rise along each run's rows; the last row of each run matches runs.csv.
  for (std::size_t i = 1; i < history.rows.size(); ++i)
    if (history.rows[i][3] != "0") {
      EXPECT_GT(history.number(i, 4), history.number(i - 1, 4)) << i;
    }

  const CsvTable summary = read_csv(path("e/summary.csv"));
  EXPECT_EQ(summary.columns, (std::vector<std::string>{
                                 "problem", "indicator", "optimiser", "runs", "median", "q1", "q3",
                                 "iqr", "best", "p_value", "p_holm", "a12", "marker", "baseline"}));
  ASSERT_EQ(summary.rows.size(), 2u * 6u * 3u);
  std::map<std::string, int> best;
  for (auto& r : summary.rows) {
    EXPECT_EQ(r[13], "nsga2");  // default baseline: the first optimiser
    if (r[0] == "dtlz2" && r[1] == "spread") {
      EXPECT_EQ(r[4], "NA");
    } else {
      EXPECT_EQ(r[9] == "NA", r[2] == "nsga2") << r[0] << " " << r[1] << " " << r[2];
    }
    best[r[0] + "/" + r[1]] += r[8] == "1";
  }
  for (auto& [row, n] : best)
    if (row != "dtlz2/spread") {
      EXPECT_GE(n, 1) << row;
    }
  // On ZDT1 every NSGA-II run beats every random-search run in IGD: with 5 runs against 5 the
  // exact two-sided rank-sum p-value is 2 / C(10, 5) = 2/252, and NSGA-II has the best median.
  for (std::size_t i = 0; i < summary.rows.size(); ++i) {
    const auto& r = summary.rows[i];
    if (r[0] == "zdt1" && r[1] == "igd" && r[2] == "random") {
      EXPECT_NEAR(summary.number(i, 9), 2.0 / 252.0, 1e-12);
      // Holm over the row's two comparisons (random, ga): at least the raw p, at most twice it.
      EXPECT_GE(summary.number(i, 10), summary.number(i, 9));
      EXPECT_LE(summary.number(i, 10), 2 * summary.number(i, 9) + 1e-15);
      EXPECT_EQ(summary.number(i, 11), 0.0);  // no random run beats an NSGA-II run
      EXPECT_EQ(r[12], "-");                  // worse at Holm-adjusted p < 0.05
    }
    if (r[2] == "nsga2") {
      EXPECT_EQ(r[10], "NA");
      EXPECT_EQ(r[12], "NA");
    }
    if (r[0] == "zdt1" && r[1] == "igd" && r[2] == "nsga2") {
      EXPECT_EQ(r[8], "1");
    }
  }

  const std::string md = slurp(path("e/summary.md"));
  EXPECT_THAT(md, ::testing::HasSubstr("## zdt1"));
  EXPECT_THAT(md, ::testing::HasSubstr("## dtlz2"));
  EXPECT_THAT(md, ::testing::HasSubstr("| hypervolume |"));
  EXPECT_THAT(md, ::testing::HasSubstr("**"));
  EXPECT_THAT(md, ::testing::HasSubstr(" ▽ p="));
  EXPECT_THAT(md, ::testing::HasSubstr("## Average ranks across problems (Friedman)"));
  EXPECT_THAT(md, ::testing::Not(::testing::HasSubstr("No comparison can be significant")));
  const std::string tex = slurp(path("e/summary.tex"));
  EXPECT_THAT(tex, ::testing::HasSubstr("\\begin{tabular}{llll}"));
  EXPECT_THAT(tex, ::testing::HasSubstr("$\\triangledown$"));
  EXPECT_THAT(tex, ::testing::HasSubstr("igd\\_plus"));  // escaped for LaTeX
  EXPECT_TRUE(fs::exists(path("e/experiment.toml")));
  EXPECT_EQ(read_csv(path("e/references.csv")).rows.size(), 2u);
  const CsvTable gens = read_csv(path("e/runs/zdt1/nsga2/seed1/generations.csv"));
  EXPECT_EQ(gens.comment_value("objectives"), "f1:min,f2:min");
}

TEST_F(Experiment, SummarySaysWhenSeedsCannotReachSignificanceOrBudgetsDiffer) {
  // 3 seeds: the smallest two-sided rank-sum p is 2 / C(6, 3) = 0.1, so every marker is '='.
  // A generation budget: ga evaluates its children only (population less its elites), nsga2 20
  // per generation, so they stop at different evaluation counts, and the summary says so.
  const auto j = run_json(
      "experiment --problems zdt1 --optimisers nsga2,ga --seeds 3 --generations 3 --population "
      "20 --threads 1 --out " +
      path("s"));
  const std::string md = slurp(path("s/summary.md"));
  EXPECT_THAT(md, ::testing::HasSubstr("**No comparison can be significant:** with 3 runs"));
  EXPECT_THAT(md, ::testing::HasSubstr("smallest p the rank-sum test can give is 0.1"));
  EXPECT_THAT(md, ::testing::HasSubstr("**Budgets differ on zdt1**"));
  const CsvTable summary = read_csv(path("s/summary.csv"));
  for (auto& r : summary.rows)
    if (r[2] == "ga" && r[4] != "NA") {
      EXPECT_EQ(r[12], "=") << r[1];
    }
  // One problem: no Friedman ranks.
  EXPECT_THAT(md, ::testing::Not(::testing::HasSubstr("Friedman")));
}

TEST_F(Experiment, ResultsDoNotDependOnTheThreadCount) {
  run_json(kGrid + " --threads 1 --out " + path("t1"));
  run_json(kGrid + " --threads 2 --out " + path("t2"));
  const std::string a = slurp(path("t1/runs.csv")), b = slurp(path("t2/runs.csv"));
  ASSERT_FALSE(a.empty());
  EXPECT_NE(a, without_seconds(a));  // the column is really there
  EXPECT_EQ(without_seconds(a), without_seconds(b));
  for (const char* f : {"history.csv", "summary.csv", "summary.md", "experiment.toml"})
    EXPECT_EQ(slurp(path(std::string("t1/") + f)), slurp(path(std::string("t2/") + f))) << f;
  // On 2 threads the 30 runs went two at a time, one thread each: every run's files are those
  // of the runs made one after another, but for the wall times in history.csv and the
  // checkpoint's state.toml (elapsed_s) and the lock files (the process that held them).
  std::size_t files = 0;
  for (auto& e : fs::recursive_directory_iterator(path("t1/runs"))) {
    const auto name = e.path().filename();
    if (!e.is_regular_file() || name == "history.csv" || name == "state.toml" ||
        name == "gaitlab.lock")
      continue;
    const fs::path other = path("t2/runs") / fs::relative(e.path(), path("t1/runs"));
    EXPECT_EQ(slurp(e.path()), slurp(other)) << other;
    ++files;
  }
  EXPECT_GE(files, 30u * 3u);
}

TEST_F(Experiment, ResumeRunsOnlyWhatIsMissing) {
  run_json(kGrid + " --threads 1 --out " + path("ref"));
  fs::copy(path("ref"), path("e"), fs::copy_options::recursive);
  // Simulated interruptions: the summary files are gone; one run lost its front.csv and the last
  // line of its generations.csv, torn (a kill while appending the last generation, which comes
  // after that generation's checkpoint); one run never started.
  for (const char* f : {"runs.csv", "history.csv", "summary.md", "summary.csv"})
    fs::remove(path(std::string("e/") + f));
  const fs::path cut = path("e/runs/zdt1/nsga2/seed3");
  fs::remove(cut / "front.csv");
  const std::string log = slurp(cut / "generations.csv");
  const std::size_t at = log.rfind('\n', log.size() - 2);
  std::ofstream(cut / "generations.csv", std::ios::binary | std::ios::trunc)
      << log.substr(0, at + 1) << "19,400,1";
  fs::remove_all(path("e/runs/dtlz2/random/seed5"));

  std::map<fs::path, std::pair<fs::file_time_type, std::string>> before;
  for (auto& f : fs::recursive_directory_iterator(path("e/runs")))
    if (f.is_regular_file()) before[f.path()] = {f.last_write_time(), slurp(f.path())};

  const auto j = run_json(kGrid + " --threads 2 --out " + path("e"));
  EXPECT_EQ(j["executed"], 2);
  EXPECT_EQ(j["resumed"], 1);
  EXPECT_EQ(j["skipped"], 28);
  std::size_t untouched = 0;
  for (auto& [file, old] : before) {
    if (file.string().rfind(cut.string(), 0) == 0) continue;
    EXPECT_EQ(fs::last_write_time(file), old.first) << file;
    EXPECT_EQ(slurp(file), old.second) << file;
    ++untouched;
  }
  EXPECT_GT(untouched, 28u * 4u);
  // The finished experiment equals the uninterrupted one.
  EXPECT_EQ(slurp(cut / "generations.csv"),
            slurp(path("ref/runs/zdt1/nsga2/seed3/generations.csv")));
  EXPECT_EQ(without_seconds(slurp(path("e/runs.csv"))),
            without_seconds(slurp(path("ref/runs.csv"))));
  for (const char* f : {"history.csv", "summary.csv", "summary.md"})
    EXPECT_EQ(slurp(path(std::string("e/") + f)), slurp(path(std::string("ref/") + f))) << f;

  // Run again: nothing left to do.
  const auto again = run_json(kGrid + " --out " + path("e"));
  EXPECT_EQ(again["executed"], 0);
  EXPECT_EQ(again["skipped"], 30);
}

TEST_F(Experiment, KilledExperimentResumesToTheSameResults) {
  run_json(kGrid + " --threads 1 --out " + path("ref"));
  // Start the same grid and kill -9 it once its runs are under way (wherever it is by then).
  std::vector<std::string> args{GAITLAB_BINARY};
  std::istringstream grid(kGrid + " --threads 1 --out " + path("e"));
  for (std::string a; grid >> a;) args.push_back(a);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  const fs::path marker = path("e/runs/zdt1/random/seed2/checkpoint/state.toml");
  for (int i = 0; i < 20000 && !fs::exists(marker); ++i)
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);

  const auto j = run_json(kGrid + " --threads 2 --out " + path("e"));
  EXPECT_EQ(j["executed"].get<int>() + j["skipped"].get<int>(), 30);
  EXPECT_EQ(without_seconds(slurp(path("e/runs.csv"))),
            without_seconds(slurp(path("ref/runs.csv"))));
  EXPECT_EQ(slurp(path("e/history.csv")), slurp(path("ref/history.csv")));
}

// Four shards at once, two of them duplicates of the other two, 20 times: of each pair exactly
// one exits 0 and the other exits 2 naming the holder's pid, before touching a run; the merge
// then finds every run complete and writes the summary of a single run's grid.
TEST_F(Experiment, DuplicateShardsAreRefusedAndNeverCorruptTheRun) {
  const std::string grid =
      "experiment --problems zdt1,zdt2,zdt3 --optimisers nsga2 --seeds 2 --generations 300 "
      "--threads 1 --quiet";
  run_json(grid + " --out " + path("ref"));
  auto spawn = [&](const std::string& shard, const std::string& out, const std::string& err) {
    std::vector<std::string> args{GAITLAB_BINARY};
    std::istringstream words(grid + " --shard " + shard + " --out " + out);
    for (std::string a; words >> a;) args.push_back(a);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    return pid;
  };
  for (int round = 0; round < 20; ++round) {
    const std::string out = path("e" + std::to_string(round));
    std::vector<pid_t> pids;
    const std::vector<std::string> shards{"1/2", "1/2", "2/2", "2/2"};
    for (std::size_t k = 0; k < shards.size(); ++k)
      pids.push_back(spawn(shards[k], out, path("err" + std::to_string(k))));
    std::vector<int> codes;
    for (pid_t pid : pids) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      codes.push_back(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    }
    for (std::size_t k = 0; k < shards.size(); k += 2) {
      const int zeros = (codes[k] == 0) + (codes[k + 1] == 0);
      EXPECT_EQ(zeros, 1) << "round " << round << " shard " << shards[k] << ": exits " << codes[k]
                          << ", " << codes[k + 1];
      const std::size_t loser = codes[k] == 0 ? k + 1 : k;
      EXPECT_EQ(codes[loser], 2);
      EXPECT_THAT(slurp(path("err" + std::to_string(loser))),
                  ::testing::HasSubstr("shard " + shards[k] + " is already running there (pid "));
    }
    const auto j = run_json(
        "experiment --problems zdt1,zdt2,zdt3 --optimisers nsga2 --seeds 2 "
        "--generations 300 --threads 1 --quiet --merge --out " +
        out);
    EXPECT_EQ(j["skipped"], 6) << "round " << round;
    EXPECT_EQ(without_seconds(slurp(out + "/runs.csv")),
              without_seconds(slurp(path("ref/runs.csv"))));
    EXPECT_EQ(slurp(out + "/summary.csv"), slurp(path("ref/summary.csv")));
    // Finished and merged: no lock file is left, the folder's nor any shard's or run's.
    for (auto& e : fs::recursive_directory_iterator(out))
      EXPECT_NE(e.path().filename().string().rfind("gaitlab.lock", 0), 0u) << e.path();
  }
}

// Variants of one optimiser stand side by side under their own names, each run equal to the
// same optimiser run by `optimise --set`; NAME:M problems run with M objectives.
TEST_F(Experiment, VariantsStandBesideTheirOptimiserAndEqualOptimiseSet) {
  const std::string grid =
      "experiment --problems zdt1,dtlz2:4,dtlz2 --optimisers nsga2,nsga2-eta5 --variant "
      "nsga2-eta5=nsga2:eta_m=5,eta_c=5.0 --seeds 2 --evaluations 400 --population 20 --out " +
      path("v");
  ASSERT_EQ(run_json(grid)["runs"], 12);
  const CsvTable runs = read_csv(path("v/runs.csv"));
  std::set<std::string> cells;
  for (auto& r : runs.rows) cells.insert(r[0] + " " + r[1]);
  EXPECT_EQ(cells,
            (std::set<std::string>{"zdt1 nsga2", "zdt1 nsga2-eta5", "dtlz2:4 nsga2",
                                   "dtlz2:4 nsga2-eta5", "dtlz2 nsga2", "dtlz2 nsga2-eta5"}));
  ASSERT_EQ(run("optimise --problem dtlz2:4 --optimiser nsga2 --set eta_c=5 "
                "--set eta_m=5 --population 20 --evaluations 400 --seed 2 --quiet --out " +
                path("o"))
                .code,
            0);
  const std::string variant = slurp(path("v/runs/dtlz2-4/nsga2-eta5/seed2/front.csv"));
  EXPECT_EQ(variant, slurp(path("o/front.csv")));
  EXPECT_NE(variant, slurp(path("v/runs/dtlz2-4/nsga2/seed2/front.csv")));
  EXPECT_NE(variant.find("f4"), std::string::npos);  // four objectives
  EXPECT_NE(slurp(path("v/summary.md")).find("`nsga2-eta5` = nsga2 with eta_c=5 eta_m=5"),
            std::string::npos);
  // The same grid resumes with nothing to do; other settings under the same name are refused.
  EXPECT_EQ(run_json(grid)["skipped"], 12);
  expect_input_error(
      "experiment --problems zdt1,dtlz2:4,dtlz2 --optimisers nsga2,nsga2-eta5 --variant "
      "nsga2-eta5=nsga2:eta_c=6 --seeds 2 --evaluations 400 --population 20 --out " +
          path("v"),
      "holds a different experiment");
  // The variants are in experiment.toml; an experiment without any writes the experiment.toml
  // it wrote before variants existed.
  EXPECT_NE(slurp(path("v/experiment.toml")).find("[variants.nsga2-eta5.settings]"),
            std::string::npos);
  ASSERT_EQ(run("experiment --problems zdt1 --optimisers nsga2 --seeds 1 --evaluations 100 "
                "--population 20 --quiet --out " +
                path("plain"))
                .code,
            0);
  EXPECT_EQ(slurp(path("plain/experiment.toml")).find("variants"), std::string::npos);
}

// --constraint applies to every run as `optimise --constraint` does; a name a problem lacks is
// refused before anything runs.
TEST_F(Experiment, ConstraintsApplyToEveryRunAsInOptimise) {
  ASSERT_EQ(run("experiment --problems zdt1 --optimisers nsga2 --constraint 'f1>=0.5' --seeds 1 "
                "--evaluations 300 --population 20 --quiet --out " +
                path("c"))
                .code,
            0);
  ASSERT_EQ(run("optimise --problem zdt1 --optimiser nsga2 --constraint 'f1>=0.5' --population 20 "
                "--evaluations 300 --seed 1 --quiet --out " +
                path("o"))
                .code,
            0);
  EXPECT_EQ(slurp(path("c/runs/zdt1/nsga2/seed1/front.csv")), slurp(path("o/front.csv")));
  const CsvTable front = read_csv(path("o/front.csv"));
  ASSERT_FALSE(front.rows.empty());
  for (std::size_t r = 0; r < front.rows.size(); ++r)
    EXPECT_GE(front.number(r, front.column("f1")), 0.5);
  EXPECT_NE(slurp(path("c/experiment.toml")).find("constraints = [ \"f1>=0.5\" ]"),
            std::string::npos);
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2 --constraint 'slip_ratio<=0.2' "
      "--seeds 1 --evaluations 100 --out " +
          path("bad"),
      "constraint on problem 'zdt1'");
  EXPECT_FALSE(fs::exists(path("bad")));
}

// The engine reaches every gait run as in optimise; it is in experiment.toml, so a rerun on
// the other engine is refused; a grid with no gait problem refuses it.
TEST_F(Experiment, EngineAppliesToTheGaitRunsAsInOptimise) {
  if (!engine_available(PhysicsOptions::Engine::mujoco)) GTEST_SKIP() << "no MuJoCo in this build";
  const std::string grid =
      "experiment --problems gait-basic --optimisers random --seeds 1 --evaluations 8 "
      "--population 4 --quiet --out " +
      path("m");
  ASSERT_EQ(run(grid + " --engine mujoco").code, 0);
  ASSERT_EQ(run("optimise --gait basic --optimiser random --population 4 --evaluations 8 --seed 1 "
                "--engine mujoco --quiet --out " +
                path("o"))
                .code,
            0);
  EXPECT_EQ(slurp(path("m/runs/gait-basic/random/seed1/front.csv")), slurp(path("o/front.csv")));
  EXPECT_NE(slurp(path("m/experiment.toml")).find("engine = \"mujoco\""), std::string::npos);
  expect_input_error(grid, "engine");
  expect_input_error(grid + " --engine mujoco_x", "--engine");
  expect_input_error(
      "experiment --problems zdt1 --optimisers random --seeds 1 --evaluations 8 "
      "--engine mujoco --out " +
          path("z"),
      "--engine applies to gait problems");
}

TEST_F(Experiment, VariantsAndObjectiveCountsAreChecked) {
  const std::string out = " --seeds 1 --evaluations 100 --out " + path("bad");
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2 --variant v=nsga2:eta_c=1" + out,
      "variant 'v' is not among the optimisers");
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2 --variant nsga2=nsga2:eta_c=1" + out,
      "has the name of an optimiser");
  // A variant names a folder under runs/PROBLEM/: ".." or a slash would leave it.
  for (const char* name : {"..", ".hidden", "a/b", "2fast"})
    expect_input_error("experiment --problems zdt1 --optimisers nsga2," + std::string(name) +
                           " --variant " + name + "=nsga2:eta_c=5" + out,
                       "variant '" + std::string(name) + "' is not a name");
  expect_input_error("experiment --problems zdt1 --optimisers v --variant v=nsga2:p_c=2" + out,
                     "variant 'v': nsga2: p_c");
  expect_input_error("experiment --problems zdt1 --optimisers v --variant v=cmaes" + out,
                     "unknown optimiser 'cmaes'");
  expect_input_error("experiment --problems zdt1:3 --optimisers nsga2" + out,
                     "zdt1 has exactly 2 objectives, not 3");
  expect_input_error("experiment --problems gait-basic:3 --optimisers nsga2" + out, "gait-basic:3");
  expect_input_error("experiment --problems dtlz2:x --optimisers nsga2" + out, "dtlz2:x");
  expect_input_error("experiment --problems dtlz2:3,dtlz2:3 --optimisers nsga2" + out, "twice");
  expect_input_error("experiment --preset deb2002 --variant v=nsga2 --out " + path("bad"),
                     "--variant");
  EXPECT_FALSE(fs::exists(path("bad")));
}

TEST_F(Experiment, BadInputsExitTwo) {
  const std::string out = " --out " + path("bad");
  expect_input_error(
      "experiment --problems zdt1,nope --optimisers nsga2 --seeds 2 --generations 2" + out,
      "unknown problem 'nope' (valid: zdt1");
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2,cmaes --seeds 2 --generations 2" + out,
      "unknown optimiser 'cmaes' (valid: ga, nsga2, nsga3, moead, smsemoa, random");
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2 --seeds 0 --generations 2" + out,
      "--seeds: must be a whole number in 1..1000");
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2 --seeds 2 --generations 2 --evaluations 50" +
          out,
      "both");
  expect_input_error("experiment --problems zdt1 --optimisers nsga2 --seeds 2" + out, "neither");
  expect_input_error(
      "experiment --problems zdt1 --optimisers nsga2 --seeds 2 --generations 2 --baseline ga" + out,
      "baseline 'ga'");
  expect_input_error("experiment --preset deb2002 --seeds 3" + out, "--preset deb2002 fixes");
  expect_input_error("experiment --preset deb2003" + out, "unknown preset");
  EXPECT_FALSE(fs::exists(path("bad")));

  // A folder holding another experiment's grid.
  ASSERT_EQ(
      run("experiment --problems zdt1 --optimisers random --seeds 2 --generations 2" + out).code,
      0);
  expect_input_error(
      "experiment --problems zdt1 --optimisers random --seeds 3 --generations 2" + out,
      "holds a different experiment");
  // The same grid resumes (nothing to do).
  EXPECT_EQ(run_json("experiment --problems zdt1 --optimisers random --seeds 2 --generations 2" +
                     out)["skipped"],
            2);
}

// An experiment never writes into a folder it did not make: an optimise run's history.csv (a
// name both commands write) survives, and so does any other file.
TEST_F(Experiment, RefusesAFolderThatIsNotAnExperiment) {
  ASSERT_EQ(run("optimise --problem zdt1 --optimiser random --population 4 --generations 2 --out " +
                path("run"))
                .code,
            0);
  const std::string history = read("run/history.csv");
  const std::string grid =
      "experiment --problems zdt1 --optimisers random --seeds 1 --generations 1 --out ";
  expect_input_error(grid + path("run"),
                     "--out '" + path("run") + "' holds checkpoint/, front.csv");
  expect_input_error(grid + path("run"), "it holds no gaitlab experiment (no experiment.toml)");
  EXPECT_EQ(read("run/history.csv"), history);
  EXPECT_FALSE(fs::exists(path("run/experiment.toml")));
  EXPECT_FALSE(fs::exists(path("run/runs")));
  fs::create_directories(path("mine"));
  write("mine/notes.txt", "keep");
  expect_input_error(grid + path("mine"), "holds notes.txt");
  EXPECT_EQ(read("mine/notes.txt"), "keep");
  // A folder whose experiment was killed before its first file: only the lock is there.
  { RunFolder killed(path("killed"), "experiment"); }
  EXPECT_EQ(run(grid + path("killed")).code, 0);
  // And an experiment's folder is not an optimise run.
  expect_input_error(
      "optimise --problem zdt1 --optimiser random --generations 1 --resume --out " + path("killed"),
      "it is a gaitlab experiment folder, not an optimise run");
}

// An optimiser added with register_optimiser runs in the grid, treated by its declared kind: a
// single-objective one on a gait problem optimises the thesis's fitness, as ga does, and is
// measured in the gait's four-figure indicator space like every other optimiser.
TEST_F(Experiment, RegisteredOptimiserRunsByItsDeclaredKind) {
  struct Scalar : RandomSearch {
    using RandomSearch::RandomSearch;
    std::string name() const override { return "test-scalar"; }
  };
  register_optimiser({"test-scalar",
                      OptimiserKind::single_objective,
                      [](const OptimiserConfig& c) -> std::unique_ptr<Optimiser> {
                        RandomSearchOptions o;
                        if (c.population) o.population = c.population;
                        return std::make_unique<Scalar>(o);
                      },
                      {"population"}});
  ExperimentOptions o;
  o.problems = {"gait-basic"};
  o.optimisers = {"nsga2", "test-scalar"};
  o.seeds = 1;
  o.generations = 1;
  o.population = 4;
  o.threads = 1;
  o.quiet = true;
  o.out = path("e");
  const ExperimentResult r = run_experiment(o);
  ASSERT_EQ(r.runs.size(), 2u);
  const CsvTable mine = read_csv(path("e/runs/gait-basic/test-scalar/seed1/front.csv"));
  const CsvTable nsga2 = read_csv(path("e/runs/gait-basic/nsga2/seed1/front.csv"));
  auto has = [](const CsvTable& t, const std::string& c) {
    return std::find(t.columns.begin(), t.columns.end(), c) != t.columns.end();
  };
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (auto& c : v) s += c + " ";
    return s;
  };
  EXPECT_TRUE(has(mine, "fitness")) << join(mine.columns);
  EXPECT_FALSE(has(mine, "speed")) << join(mine.columns);
  EXPECT_TRUE(has(nsga2, "speed")) << join(nsga2.columns);
  const CsvTable runs = read_csv(path("e/runs.csv"));
  ASSERT_EQ(runs.rows.size(), 2u);
  EXPECT_EQ(runs.rows[1][runs.column("optimiser")], "test-scalar");
  EXPECT_TRUE(std::isfinite(runs.number(1, runs.column("hypervolume"))));
}

TEST(ExperimentOptions, Deb2002PresetIsTheirSetup) {
  const ExperimentOptions o = deb2002_options();
  EXPECT_EQ(o.population, 100u);
  EXPECT_EQ(o.generations, 250u);
  EXPECT_EQ(o.seeds, 10u);
  EXPECT_EQ(o.optimisers, std::vector<std::string>{"nsga2"});
  for (const char* p : {"zdt1", "zdt2", "zdt3", "zdt4", "zdt6"})
    EXPECT_NE(std::find(o.problems.begin(), o.problems.end(), p), o.problems.end()) << p;
  EXPECT_EQ(o.truth_points, 500u);
}

// A refused experiment leaves the folders it did not create as they were: a --merge into a
// missing folder creates nothing, one into a foreign folder leaves no lock file.
TEST_F(Experiment, ARefusedExperimentLeavesNoTrace) {
  const std::string grid =
      "experiment --problems zdt1 --optimisers nsga2 --seeds 1 --generations 2 --quiet --out ";
  expect_input_error(grid + path("missing") + " --merge", "holds no experiment");
  EXPECT_FALSE(fs::exists(path("missing")));
  fs::create_directories(path("foreign"));
  std::ofstream(path("foreign/data.csv")) << "x\n1\n";
  expect_input_error(grid + path("foreign"), "holds no gaitlab experiment");
  EXPECT_FALSE(fs::exists(path("foreign/gaitlab.lock")));
  expect_input_error(grid + path("foreign") + " --merge", "holds no experiment");
  EXPECT_FALSE(fs::exists(path("foreign/gaitlab.lock")));
  EXPECT_EQ(slurp(path("foreign/data.csv")), "x\n1\n");
}

// Job arrays: N shards (two at once) into one folder, then --merge, give the unsharded files.
TEST_F(Experiment, ShardsThenMergeGiveTheFilesOfOneUnshardedRun) {
  const std::string grid =
      "experiment --problems zdt1,dtlz2 --optimisers nsga2,random --seeds 3 --evaluations 200 "
      "--population 20 --threads 1";
  run_json(grid + " --out " + path("ref"));
  const std::string shard = grid + " --out " + path("e") + " --shard ";
  // Shards 1 and 2 side by side (the shared lock lets them), as a job array would run them.
  const std::string both = std::string(GAITLAB_BINARY) + " " + shard + "1/3 --json >" +
                           path("s1.json") + " 2>/dev/null & " + GAITLAB_BINARY + " " + shard +
                           "2/3 --json >" + path("s2.json") + " 2>/dev/null; wait";
  ASSERT_EQ(std::system(both.c_str()), 0);
  for (const char* f : {"s1.json", "s2.json"}) {
    const auto j = nlohmann::json::parse(read(f));
    EXPECT_EQ(j["runs"], 4) << f;
    EXPECT_EQ(j["executed"], 4) << f;
  }
  EXPECT_FALSE(fs::exists(path("e/summary.md")));  // a shard writes no summary
  // A merge with shard 3 missing is refused, and writes nothing.
  expect_input_error(grid + " --out " + path("e") + " --merge",
                     "--merge: 4 of 12 runs are not done");
  EXPECT_FALSE(fs::exists(path("e/runs.csv")));
  const auto j3 = run_json(shard + "3/3");
  EXPECT_EQ(j3["runs"], 4);
  EXPECT_EQ(j3["executed"], 4);
  EXPECT_EQ(j3["shard"], "3/3");
  const auto merged = run_json(grid + " --out " + path("e") + " --merge");
  EXPECT_EQ(merged["executed"], 0);
  EXPECT_EQ(merged["skipped"], 12);
  const std::string a = slurp(path("ref/runs.csv"));
  EXPECT_NE(a, without_seconds(a));
  EXPECT_EQ(without_seconds(a), without_seconds(slurp(path("e/runs.csv"))));
  for (const char* f :
       {"history.csv", "summary.csv", "summary.md", "references.csv", "experiment.toml"})
    EXPECT_EQ(slurp(path(std::string("ref/") + f)), slurp(path(std::string("e/") + f))) << f;
  for (const char* run : {"zdt1/nsga2/seed1", "dtlz2/random/seed3"})
    EXPECT_EQ(slurp(path("ref/runs/" + std::string(run) + "/front.csv")),
              slurp(path("e/runs/" + std::string(run) + "/front.csv")))
        << run;
  // A shard again: its runs are all complete.
  EXPECT_EQ(run_json(shard + "2/3")["skipped"], 4);
}

TEST_F(Experiment, BadShardsExitTwo) {
  const std::string grid =
      "experiment --problems zdt1 --optimisers random --seeds 2 "
      "--generations 1 --out " +
      path("bad");
  for (const char* s : {"0/2", "3/2", "2", "a/b", "1/0", "-1/2", "1/2/3"})
    expect_input_error(grid + " --shard " + s, "--shard: expected K/N with 1 <= K <= N");
  expect_input_error(grid + " --shard 1/2 --merge", "give --shard or --merge, not both");
  EXPECT_FALSE(fs::exists(path("bad")));
  // A shard cannot start while a command without --shard holds the folder.
  {
    RunFolder held(path("held"), "experiment");
    expect_input_error(
        "experiment --problems zdt1 --optimisers random --seeds 2 --generations 1 "
        "--shard 1/2 --out " +
            path("held"),
        "is in use by another gaitlab command");
  }
  EXPECT_FALSE(fs::exists(path("held/experiment.toml")));
}

}  // namespace
}  // namespace gaitlab
