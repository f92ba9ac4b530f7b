// Issue-level acceptance of the optimisation core on the real gait problem: determinism across
// thread counts, kill -9 and resume, and the thesis GA and a BOBYQA refinement improving the walk.
#include "results/optimise_job.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "results/run_files.hpp"
#include "tests/gaitlab_binary.hpp"
#include "tests/temp_path.hpp"

using namespace gaitlab;
namespace fs = std::filesystem;

namespace {
std::string fresh_dir(const std::string& name) {
  const auto d = gaitlab::testing::temp_path(name);
  fs::remove_all(d);
  return d.string();
}
std::string bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
OptimiseJob small_gait_job(const std::string& out, unsigned threads) {
  OptimiseJob job;
  job.optimiser = "nsga2";
  job.problem = "gait-basic";
  job.optimiser_config.population = 8;
  job.generations = 3;
  job.seed = 5;
  job.threads = threads;
  job.out = out;
  job.quiet = true;
  return job;
}
double default_fitness(const std::string& gait) {
  ProblemConfig pc;
  pc.gait_objectives = {"fitness"};
  auto p = make_problem("gait-" + gait, pc);
  return p->evaluate(p->default_point()).objectives[0];
}
}  // namespace

TEST(OptimiseJob, SmallGaitRunIsByteIdenticalOnOneAndTwoThreads) {
  const auto a = fresh_dir("t1"), b = fresh_dir("t2");
  run_job(small_gait_job(a, 1));
  run_job(small_gait_job(b, 2));
  const std::string front = bytes(a + "/front.csv");
  EXPECT_GT(std::count(front.begin(), front.end(), '\n'), 5);  // comments, header, >= 1 row
  EXPECT_EQ(front, bytes(b + "/front.csv"));
  EXPECT_EQ(bytes(a + "/checkpoint/population.csv"), bytes(b + "/checkpoint/population.csv"));
  EXPECT_TRUE(fs::exists(a + "/best.toml"));
}

TEST(OptimiseJob, KillNineThenResumeEndsByteIdentical) {
  const auto whole = fresh_dir("whole"), killed = fresh_dir("killed");
  auto args = [](const std::string& out, bool resume) {
    std::vector<std::string> a{GAITLAB_BINARY,  "optimise", "--optimiser",  "nsga2",
                               "--gait",        "basic",    "--population", "8",
                               "--generations", "6",        "--seed",       "3",
                               "--threads",     "2",        "--out",        out};
    if (resume) a.push_back("--resume");
    return a;
  };
  auto run = [](const std::vector<std::string>& a) {
    std::string cmd;
    for (auto& s : a) cmd += s + " ";
    return std::system((cmd + " >/dev/null 2>&1").c_str());
  };
  ASSERT_EQ(run(args(whole, false)), 0);
  // Start the same run, kill -9 it once a few generations are checkpointed.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto a = args(killed, false);
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stderr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (;;) {
    std::size_t gen = 0;
    if (fs::exists(killed + "/checkpoint/state.toml")) {
      const std::string s = bytes(killed + "/checkpoint/state.toml");
      const auto at = s.find("generation = ");
      if (at != std::string::npos) gen = std::stoul(s.substr(at + 13));
    }
    if (gen >= 2 || std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_FALSE(fs::exists(killed + "/front.csv"));
  ASSERT_EQ(run(args(killed, true)), 0);
  EXPECT_EQ(bytes(whole + "/front.csv"), bytes(killed + "/front.csv"));
  EXPECT_EQ(bytes(whole + "/checkpoint/population.csv"),
            bytes(killed + "/checkpoint/population.csv"));
}

TEST(OptimiseJob, ThesisGaBeatsTheDefaultBasicWalkByFivePercent) {
  // Population 10, 8 generations: 58 rollouts, so a single run is a lottery on whether the
  // mutation (1/n per gene) ever touches the genes that matter. The claim is tested on the
  // median of three seeds, each run reported.
  const double base = default_fitness("basic");
  std::vector<double> best;
  for (std::uint64_t seed : {1, 2, 3}) {
    OptimiseJob job;
    job.optimiser = "ga";
    job.problem = "gait-basic";
    job.problem_config.gait_objectives = {"fitness"};
    job.generations = 8;
    job.seed = seed;
    job.out = fresh_dir("ga" + std::to_string(seed));
    job.quiet = true;
    const auto out = run_job(job);
    ASSERT_TRUE(out.has_best);
    ASSERT_GE(out.best_fitness, base);  // elitism: never worse than the default it starts from
    best.push_back(out.best_fitness);
    std::cout << "ga seed " << seed << ": best fitness " << out.best_fitness << " (default " << base
              << ")\n";
  }
  std::sort(best.begin(), best.end());
  EXPECT_GT(best[1], 1.05 * base) << "median of 3 seeds; default " << base;
}

TEST(OptimiseJob, BobyqaFromTheDefaultWalkEndsNoWorse) {
  const double base = default_fitness("basic");
  OptimiseJob job;
  job.optimiser = "nlopt:LN_BOBYQA";
  job.problem = "gait-basic";
  job.problem_config.gait_objectives = {"fitness"};
  job.optimiser_config.evaluations_per_generation = 40;
  job.generations = 1;
  job.out = fresh_dir("bobyqa");
  job.quiet = true;
  const auto out = run_job(job);
  ASSERT_TRUE(out.has_best);
  EXPECT_GE(out.best_fitness, base);
}

TEST(OptimiseJob, UnknownNamesAndAMismatchedResumeAreInputErrors) {
  OptimiseJob job = small_gait_job(fresh_dir("bad"), 1);
  job.optimiser = "cmaes";
  EXPECT_THROW(run_job(job), InputError);
  job = small_gait_job(fresh_dir("bad2"), 1);
  job.problem = "gait-hexapod";
  EXPECT_THROW(run_job(job), InputError);
  job = small_gait_job(fresh_dir("bad3"), 1);
  job.problem_config.gait_objectives = {"speed", "sped"};
  EXPECT_THROW(run_job(job), InputError);
  // A resume with another seed is refused and the folder is left as it was.
  job = small_gait_job(fresh_dir("bad4"), 1);
  job.generations = 1;
  run_job(job);
  const std::string before = bytes(job.out + "/front.csv");
  job.resume = true;
  job.seed = 99;
  job.generations = 2;
  EXPECT_THROW(run_job(job), InputError);
  EXPECT_EQ(before, bytes(job.out + "/front.csv"));
}
