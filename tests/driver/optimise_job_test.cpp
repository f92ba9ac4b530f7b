// Issue-level acceptance of the optimisation core on the real gait problem: determinism across
// thread counts, kill -9 and resume, and the thesis GA and a BOBYQA refinement improving the walk.
#include "driver/optimise_job.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <thread>

#include "core/error.hpp"
#include "driver/run_files.hpp"
#include "tests/cli_fixture.hpp"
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
    // Every generation checkpointed, so the kill below lands between checkpoints.
    for (const char* s : {"--checkpoint-seconds", "0"}) a.push_back(s);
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
      const auto at = s.find("\ngeneration = ");  // not evaluations_per_generation in config
      if (at != std::string::npos) gen = std::stoul(s.substr(at + 14));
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
    ASSERT_GE(out.best_value, base);  // elitism: never worse than the default it starts from
    best.push_back(out.best_value);
    std::cout << "ga seed " << seed << ": best fitness " << out.best_value << " (default " << base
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
  EXPECT_GE(out.best_value, base);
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

// ---- constraints and "best" (issue 18), budgets and stored configuration (issue 11) ----------

namespace {
OptimiseJob zdt1_job(const std::string& optimiser, const std::string& out) {
  OptimiseJob job;
  job.optimiser = optimiser;
  job.problem = "zdt1";
  job.seed = 3;
  job.out = out;
  job.quiet = true;
  return job;
}

// Every point of the final population and of front.csv: feasible / violation say exactly whether
// f1 >= bound holds.
void expect_violation_exactly_where_broken(const OptimiseOutcome& out, const std::string& dir,
                                           double bound) {
  std::size_t generation = 0;
  const Population pop =
      read_population_csv(*out.problem, dir + "/checkpoint/population.csv", generation);
  std::size_t broken = 0;
  for (const auto& ind : pop) {
    const bool breaks = ind.eval.objectives[0] < bound;
    broken += breaks;
    EXPECT_EQ(ind.eval.violation > 0, breaks) << ind.eval.objectives[0];
    EXPECT_EQ(ind.eval.feasible, !breaks);
  }
  for (const auto& ind : read_front_csv(*out.problem, dir + "/front.csv"))
    EXPECT_EQ(ind.eval.violation > 0, ind.eval.objectives[0] < bound);
  std::cout << "[ info ] " << broken << " of " << pop.size() << " points break f1>=" << bound
            << "\n";
}
}  // namespace

// The unconstrained optimum of f1 (ga, nlopt) or the front's best-f1 end (nsga2, random) is
// f1 = 0; f1 >= 0.3 rules it out. Each optimiser's reported best meets the constraint.
TEST(OptimiseJob, EveryOptimiserHonoursAConstraintItsOptimumBreaks) {
  for (const std::string optimiser : {"ga", "nsga2", "random", "nlopt:LN_COBYLA"}) {
    OptimiseJob job = zdt1_job(optimiser, fresh_dir("c-" + optimiser.substr(0, 5)));
    job.constraints = {"f1>=0.3"};
    job.evaluations = 600;
    if (optimiser == "nsga2" || optimiser == "random") job.optimiser_config.population = 20;
    // Every generation (the initial ones hold plenty of breakers): violation > 0 exactly there.
    std::size_t seen = 0, broken = 0;
    job.on_generation = [&](std::size_t, std::size_t, const Population& pop) {
      for (const auto& ind : pop) {
        const bool breaks = ind.eval.objectives[0] < 0.3;
        ++seen;
        broken += breaks;
        EXPECT_EQ(ind.eval.violation > 0, breaks) << optimiser;
        EXPECT_EQ(ind.eval.feasible, !breaks) << optimiser;
      }
    };
    const auto out = run_job(job);
    // random keeps only its archive, which holds no breaker once a point meets the constraint.
    if (optimiser != "random") {
      EXPECT_GT(broken, 0u) << optimiser;
    }
    EXPECT_LT(broken, seen) << optimiser;
    ASSERT_TRUE(out.has_best) << optimiser;
    const auto& best = out.run.population[out.best];
    EXPECT_TRUE(best.eval.feasible) << optimiser;
    EXPECT_GE(best.eval.objectives[0], 0.3) << optimiser;
    EXPECT_LT(best.eval.objectives[0], 0.5) << optimiser;  // it did pursue f1 downwards
    expect_violation_exactly_where_broken(out, job.out, 0.3);
    // Without the constraint the same run's best breaks it: the test means something.
    OptimiseJob free = zdt1_job(optimiser, fresh_dir("u-" + optimiser.substr(0, 5)));
    free.evaluations = 600;
    free.optimiser_config.population = job.optimiser_config.population;
    const auto u = run_job(free);
    ASSERT_TRUE(u.has_best);
    EXPECT_LT(u.run.population[u.best].eval.objectives[0], 0.3) << optimiser;
  }
}

TEST(OptimiseJob, AConstraintNothingMeetsGivesNoBest) {
  OptimiseJob job = zdt1_job("random", fresh_dir("c-impossible"));
  job.constraints = {"f1>=2"};
  job.optimiser_config.population = 20;
  job.generations = 2;
  const auto out = run_job(job);
  EXPECT_FALSE(out.has_best);
  EXPECT_EQ(out.front_size, 0u);
  EXPECT_NE(out.best_text.find("no point meets the constraints"), std::string::npos);
  for (const auto& ind : out.run.population) {
    EXPECT_FALSE(ind.eval.feasible);
    EXPECT_GT(ind.eval.violation, 0.0);
  }
}

TEST(OptimiseJob, ConstraintsOnMetricsWork) {
  // The gait problem records slip_ratio as a metric, not an objective.
  auto problem = job_problem([] {
    OptimiseJob j;
    j.problem = "gait-basic";
    j.constraints = {"slip_ratio<=0.2", "support_ratio>=0.5"};
    return j;
  }());
  const auto c = problem->constraints();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c[0].on_metric);
  const Evaluation e = problem->evaluate(problem->default_point());
  const auto names = problem->metric_names();
  const double slip =
      e.metrics[std::find(names.begin(), names.end(), "slip_ratio") - names.begin()];
  EXPECT_EQ(e.feasible, slip <= 0.2 && e.reason.find("support") == std::string::npos);
}

// The command, on a smaller budget: COBYLA on the tripod under the thesis's stability.
// best.toml must meet both constraints when walked again (or there is no best.toml).
TEST(OptimiseJob, CobylaTripodBestMeetsBothConstraints) {
  OptimiseJob job;
  job.optimiser = "nlopt:LN_COBYLA";
  job.problem = "gait-tripod";
  job.problem_config.gait_objectives = {"speed", "rotation", "gyro"};
  job.constraints = {"rotation<=4.8228", "gyro<=88.1472"};
  job.evaluations = 40;
  job.out = fresh_dir("cobyla-tripod");
  job.quiet = true;
  const auto out = run_job(job);
  EXPECT_EQ(out.run.evaluations, 40u);
  EXPECT_EQ(out.run.stop, StopReason::evaluations);
  // Seed 1 finds walks that meet both within 40 rollouts (a run that found none would say so
  // and write no best.toml: AConstraintNothingMeetsGivesNoBest).
  ASSERT_TRUE(out.has_best) << out.best_text;
  const Vector x = out.problem->read_point_file(job.out + "/best.toml");
  const Evaluation e = out.problem->evaluate(x);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_LE(e.objectives[1], 4.8228);
  EXPECT_LE(e.objectives[2], 88.1472);
  EXPECT_EQ(e.objectives[0], out.best_value);  // speed, m/s, as the run reported it
  EXPECT_NE(bytes(job.out + "/best.toml").find("among the points that meet every constraint"),
            std::string::npos);
}

TEST(OptimiseJob, AnEvaluationBudgetIsSpentExactlyAndResumesBitIdentically) {
  // random, population 100: generations of 100, 100 and a last one cut to 50.
  OptimiseJob job = zdt1_job("random", fresh_dir("budget"));
  job.evaluations = 250;
  const auto out = run_job(job);
  EXPECT_EQ(out.run.evaluations, 250u);
  EXPECT_EQ(out.run.generations, 2u);
  EXPECT_EQ(out.run.stop, StopReason::evaluations);
  // Stopped after generation 1, then resumed with the budget alone: the same files.
  OptimiseJob part = zdt1_job("random", fresh_dir("budget-part"));
  part.evaluations = 250;
  part.generations = 1;
  EXPECT_EQ(run_job(part).run.stop, StopReason::generations);
  part.generations = 0;
  part.resume = true;
  const auto resumed = run_job(part);
  EXPECT_EQ(resumed.run.evaluations, 250u);
  EXPECT_EQ(bytes(job.out + "/front.csv"), bytes(part.out + "/front.csv"));
  EXPECT_EQ(bytes(job.out + "/checkpoint/population.csv"),
            bytes(part.out + "/checkpoint/population.csv"));
  // Both budgets: whichever comes first.
  OptimiseJob both = zdt1_job("ga", fresh_dir("budget-both"));
  both.generations = 3;
  both.evaluations = 10000;
  const auto b = run_job(both);
  EXPECT_EQ(b.run.stop, StopReason::generations);
  EXPECT_EQ(b.run.evaluations, 10u + 3u * 6u);
  // An NLopt refiner spends the budget it is given, not whole 50-evaluation runs.
  OptimiseJob nl = zdt1_job("nlopt:LN_BOBYQA", fresh_dir("budget-nlopt"));
  nl.evaluations = 30;
  const auto n = run_job(nl);
  EXPECT_LE(n.run.evaluations, 30u);
  EXPECT_TRUE(n.run.stop == StopReason::evaluations || n.run.stop == StopReason::optimiser);
}

TEST(OptimiseJob, BestIsReportedInTheObjectivesOwnSense) {
  // ga minimises f1 of ZDT1: the best is a small positive f1, not its negation.
  OptimiseJob job = zdt1_job("ga", fresh_dir("sense"));
  job.generations = 2;
  const auto out = run_job(job);
  ASSERT_TRUE(out.has_best);
  EXPECT_GE(out.best_value, 0.0);
  EXPECT_EQ(out.best_value, out.run.population[out.best].eval.objectives[0]);
  EXPECT_EQ(out.best_text.rfind("best f1 ", 0), 0u) << out.best_text;
  EXPECT_EQ(out.best_text.find("-"), std::string::npos) << out.best_text;
  // A multi-objective run reports its front, not a scalar.
  OptimiseJob mo = zdt1_job("nsga2", fresh_dir("sense-mo"));
  mo.generations = 2;
  mo.optimiser_config.population = 20;
  const auto m = run_job(mo);
  EXPECT_EQ(m.best_text.rfind("front of ", 0), 0u) << m.best_text;
  EXPECT_EQ(m.criterion.kind, Criterion::Kind::front);
  // ... and its hypervolume against ZDT1's reference (1.1, 1.1), which equals the 2-D staircase
  // area of front.csv's objective columns computed here by hand.
  EXPECT_NE(m.best_text.find("hypervolume "), std::string::npos) << m.best_text;
  EXPECT_NE(m.best_text.find("reference 1.1,1.1"), std::string::npos) << m.best_text;
  const CsvTable front = read_csv(mo.out + "/front.csv");
  std::vector<std::pair<double, double>> pts;
  for (std::size_t r = 0; r < front.rows.size(); ++r)
    pts.push_back({front.number(r, front.column("f1")), front.number(r, front.column("f2"))});
  std::sort(pts.begin(), pts.end());
  double area = 0, prev_f2 = 1.1;
  for (auto [f1, f2] : pts)
    if (f1 < 1.1 && f2 < prev_f2) {
      area += (1.1 - f1) * (prev_f2 - f2);
      prev_f2 = f2;
    }
  EXPECT_NEAR(m.hypervolume, area, 1e-12);
  // A gait front has no conventional reference: the words say which one was used.
  OptimiseJob gait;
  gait.optimiser = "nsga2";
  gait.problem = "gait-basic";
  gait.optimiser_config.population = 4;
  gait.generations = 1;
  gait.out = fresh_dir("sense-gait");
  gait.quiet = true;
  const auto g = run_job(gait);
  EXPECT_GT(g.hypervolume, 0.0);
  EXPECT_NE(g.best_text.find("reference: the front's nadir + 10% of its range"), std::string::npos)
      << g.best_text;
}

// Every result-changing option is part of the stored configuration: a resume that changes any
// of them is refused, and the folder is left as it was.
TEST(OptimiseJob, ResumeRefusesAChangeToAnyResultChangingOption) {
  const std::vector<std::pair<std::string, std::function<void(OptimiseJob&)>>> changes = {
      {"optimiser", [](OptimiseJob& j) { j.optimiser = "random"; }},
      {"problem", [](OptimiseJob& j) { j.problem = "zdt2"; }},
      {"seed", [](OptimiseJob& j) { j.seed = 4; }},
      {"start", [](OptimiseJob& j) { j.start = "elsewhere.csv"; }},
      {"constraints", [](OptimiseJob& j) { j.constraints = {"f1<=0.5"}; }},
      {"population", [](OptimiseJob& j) { j.optimiser_config.population = 12; }},
      {"objective", [](OptimiseJob& j) { j.optimiser_config.objective = 1; }},
      {"target", [](OptimiseJob& j) { j.optimiser_config.target = 0.1; }},
      {"archive", [](OptimiseJob& j) { j.optimiser_config.archive = 7; }},
      {"evaluations_per_generation",
       [](OptimiseJob& j) { j.optimiser_config.evaluations_per_generation = 9; }},
      {"scalarisation",
       [](OptimiseJob& j) { j.optimiser_config.scalarisation = Scalarisation::weighted_sum; }},
      {"weights",
       [](OptimiseJob& j) {
         j.optimiser_config.weights = {1, 0};
       }},
      {"around_start", [](OptimiseJob& j) { j.optimiser_config.around_start = true; }},
      {"dtlz_objectives", [](OptimiseJob& j) { j.problem_config.objectives = 3; }},
      {"gait_objectives", [](OptimiseJob& j) { j.problem_config.gait_objectives = {"speed"}; }},
      {"space", [](OptimiseJob& j) { j.problem_config.space = "other.toml"; }},
  };
  const OptimiseJob base = zdt1_job("ga", fresh_dir("refuse"));
  // One change per stored field: a field added to job_fields without a case here fails.
  const auto fields = job_fields(base);
  ASSERT_EQ(fields.size(), changes.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    EXPECT_EQ(fields[i].first, changes[i].first);
    OptimiseJob changed = base;
    changes[i].second(changed);
    EXPECT_NE(job_fields(changed)[i].second, fields[i].second) << fields[i].first;
  }
  OptimiseJob first = base;
  first.generations = 1;
  run_job(first);
  const std::string before = bytes(base.out + "/checkpoint/state.toml");
  // Changes the ga run can be asked to resume with (the rest fail earlier or the same way).
  for (const char* name : {"seed", "constraints", "population", "target", "archive",
                           "evaluations_per_generation", "around_start", "dtlz_objectives"}) {
    OptimiseJob again = base;
    again.resume = true;
    again.generations = 2;
    for (auto& [n, change] : changes)
      if (n == name) change(again);
    EXPECT_THROW(run_job(again), InputError) << name;
    EXPECT_EQ(before, bytes(base.out + "/checkpoint/state.toml")) << name;
  }
  // Weights (nlopt): a resume with other weights is refused.
  OptimiseJob w = zdt1_job("nlopt:LN_BOBYQA", fresh_dir("refuse-w"));
  w.optimiser_config.scalarisation = Scalarisation::weighted_sum;
  w.optimiser_config.weights = {1, 0};
  w.evaluations = 5;
  run_job(w);
  w.resume = true;
  w.evaluations = 10;
  w.optimiser_config.weights = {0, 1};
  EXPECT_THROW(run_job(w), InputError);
}

// A gait run's stored configuration names its physics: a resume on another sub-step count, servo
// model or stiffness is refused (exit 2 in the CLI) and the folder is left as it was.
TEST(OptimiseJob, GaitResumeRefusesOtherPhysics) {
  OptimiseJob base = small_gait_job(fresh_dir("physics"), 2);
  base.generations = 1;
  run_job(base);
  const std::string before = bytes(base.out + "/checkpoint/state.toml");
  const std::vector<std::pair<std::string, std::function<void(PhysicsOptions&)>>> changes = {
      {"substeps", [](PhysicsOptions& p) { p.substeps = 3; }},
      {"servo", [](PhysicsOptions& p) { p.servo = PhysicsOptions::Servo::implicit_pd; }},
      {"kp", [](PhysicsOptions& p) { p.kp *= 2; }},
      {"kd", [](PhysicsOptions& p) { p.kd *= 2; }},
      {"solver", [](PhysicsOptions& p) { p.solver_iterations = 10; }},
  };
  for (auto& [name, change] : changes) {
    OptimiseJob again = base;
    again.resume = true;
    again.generations = 2;
    change(again.problem_config.rollout.physics);
    EXPECT_THROW(run_job(again), InputError) << name;
    EXPECT_EQ(before, bytes(base.out + "/checkpoint/state.toml")) << name;
  }
  OptimiseJob same = base;
  same.resume = true;
  same.generations = 2;
  EXPECT_NO_THROW(run_job(same));
}

// ---- the optimise and walk commands as a user runs them -------------------------------------

namespace {
class OptimiseCli : public gaitlab::testing::CliTest {};

// The last "best ..." words of a line: up to the two spaces before "feasible" or the ";".
std::string best_words_of(const std::string& line) {
  const auto at = line.rfind("best f1 ");
  if (at == std::string::npos) return "";
  return line.substr(at, line.find_first_of(" ;", at + 8) - at);
}
}  // namespace

TEST_F(OptimiseCli, ProgressClosingLineAndJsonAgreeInTheObjectivesSense) {
  const auto r = run("optimise --problem zdt1 --optimiser ga --generations 3 --out " + path("a"));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string last_progress = r.err.substr(r.err.rfind("generation 3/3"));
  const std::string progress = best_words_of(last_progress), closing = best_words_of(r.out);
  EXPECT_FALSE(progress.empty()) << r.err;
  EXPECT_EQ(progress, closing) << r.out;
  EXPECT_THAT(r.out, ::testing::HasSubstr("stopped by the generation limit"));
  const auto j =
      run_json("optimise --problem zdt1 --optimiser ga --generations 3 --out " + path("b"));
  ASSERT_TRUE(j["best"].is_object());
  const double value = j["best"]["value"];
  EXPECT_GE(value, 0.0);  // f1 as the CSVs print it, not -f1
  EXPECT_EQ(j["best"]["objectives"]["f1"]["value"].get<double>(), value);
  EXPECT_EQ(closing, "best f1 " + std::string(j["summary"]).substr(8, closing.size() - 8));
  EXPECT_EQ(j["stopped_by"], "generation limit");
  // Multi-objective: a front, not a scalar.
  const auto m =
      run("optimise --problem zdt1 --optimiser nsga2 --population 20 --evaluations 70 "
          "--out " +
          path("c"));
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_THAT(m.out, ::testing::HasSubstr("70 evaluations"));
  EXPECT_THAT(m.out, ::testing::HasSubstr("stopped by the evaluation budget"));
  EXPECT_THAT(m.out, ::testing::HasSubstr("front of "));
}

TEST_F(OptimiseCli, ClosingLineAndJsonCountCacheHitsAndNoCacheChangesNoFile) {
  // The thesis GA on whole numbers in [0, 10]: mutation at 1/5 often changes nothing.
  const std::string args =
      "optimise --problem sum-of-values --optimiser ga --generations 15 --seed 3 "
      "--checkpoint-every "
      "4 ";
  const auto j = run_json(args + "--out " + path("cached"));
  const auto k = run_json(args + "--no-cache --out " + path("plain"));
  EXPECT_EQ(j["evaluations"], k["evaluations"]);
  EXPECT_EQ(j["session_evaluations"], j["evaluations"]);
  EXPECT_GT(j["cache_hits"].get<std::size_t>(), 0u);
  EXPECT_EQ(k["cache_hits"], 0);
  for (const char* f : {"front.csv", "checkpoint/population.csv"})
    EXPECT_EQ(bytes(path("cached") + "/" + f), bytes(path("plain") + "/" + f)) << f;
  const auto r = run(args + "--out " + path("line"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out,
              ::testing::HasSubstr(
                  "(this session " + std::to_string(j["evaluations"].get<std::size_t>()) + ", " +
                  std::to_string(j["cache_hits"].get<std::size_t>()) + " of them cache hits)"));
}

TEST_F(OptimiseCli, WeightsWithConstraintsAreAWeightedSumSubjectToThem) {
  // minimise 1*f1 + 0*f2 subject to f1 >= 0.3: the best is f1 = 0.3 or a little above.
  const auto j = run_json(
      "optimise --problem zdt1 --optimiser nlopt:LN_COBYLA --weights 1,0 "
      "--constraint 'f1>=0.3' --evaluations 200 --out " +
      path("w"));
  EXPECT_THAT(std::string(j["criterion"]), ::testing::HasSubstr("weighted sum 1*f1 + 0*f2"));
  ASSERT_TRUE(j["best"].is_object());
  const double f1 = j["best"]["objectives"]["f1"]["value"];
  EXPECT_GE(f1, 0.3);
  EXPECT_LT(f1, 0.31);
  EXPECT_EQ(j["best"]["value"].get<double>(), f1);
  expect_input_error(
      "optimise --problem zdt1 --optimiser nlopt:LN_BOBYQA --constraint 'f1>=0.3' "
      "--out " +
          path("x"),
      "nlopt:LN_BOBYQA does not support constraints; use nlopt:LN_COBYLA");
  expect_input_error("optimise --problem zdt1 --optimiser ga --weights 1,0 --out " + path("y"),
                     "--weights applies to nlopt:* (not 'ga') only");
  expect_input_error(
      "optimise --problem zdt1 --optimiser nlopt:LN_COBYLA --weights 1 --out " + path("z"),
      "--weights: 1 weight(s) given; 'zdt1' has 2 objective(s)");
  expect_input_error("optimise --problem zdt1 --constraint 'speed<=1' --out " + path("v"),
                     "'speed' is neither an objective nor a metric of 'zdt1'");
  EXPECT_FALSE(fs::exists(path("x")));
}

TEST_F(OptimiseCli, WalkRefusesAParamsFileOfAnotherGait) {
  ProblemConfig pc;
  auto basic = make_problem("gait-basic", pc);
  write("basic.toml", basic->point_file(basic->default_point(), "the basic preset"));
  expect_input_error("walk --gait tripod --params " + path("basic.toml") + " --seconds 0.1",
                     "--params '" + path("basic.toml") + "' is a basic walk but --gait is tripod");
  // Without --gait the file's gait wins, and the output says which gait walked.
  auto tripod = make_problem("gait-tripod", pc);
  write("tripod.toml", tripod->point_file(tripod->default_point(), "the tripod preset"));
  const auto r = run("walk --params " + path("tripod.toml") + " --seconds 0.2");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("tripod walk"));
}

TEST(OptimiseJob, TheEvaluationCacheLeavesEveryFileOfAGaGaitRunByteIdentical) {
  const auto on = fresh_dir("cache_on"), off = fresh_dir("cache_off");
  auto job = [](const std::string& out, bool cache) {
    OptimiseJob j;
    j.optimiser = "ga";
    j.problem = "gait-basic";
    j.generations = 3;
    j.seed = 2;
    j.threads = 2;
    j.out = out;
    j.quiet = true;
    j.cache = cache;
    return j;
  };
  const auto a = run_job(job(on, true));
  const auto b = run_job(job(off, false));
  EXPECT_EQ(a.run.evaluations, b.run.evaluations);
  EXPECT_GT(a.run.cache_hits, 0u);  // the comparison below is not vacuous
  EXPECT_EQ(b.run.cache_hits, 0u);
  for (const char* f : {"front.csv", "best.toml", "checkpoint/population.csv"})
    EXPECT_EQ(bytes(on + "/" + f), bytes(off + "/" + f)) << f;
  auto sa = parse_state_toml(bytes(on + "/checkpoint/state.toml"), "on");
  auto sb = parse_state_toml(bytes(off + "/checkpoint/state.toml"), "off");
  EXPECT_EQ(sa.rng_state, sb.rng_state);
  EXPECT_EQ(sa.population_hash, sb.population_hash);
  EXPECT_EQ(sa.config_text, sb.config_text);
  EXPECT_EQ(sa.evaluations, sb.evaluations);
  EXPECT_EQ(sa.history.erase("elapsed_s"), 1u);
  EXPECT_EQ(sb.history.erase("elapsed_s"), 1u);
  EXPECT_EQ(sa.history, sb.history);  // every history.csv column but the wall time
}

// The physics flags reach a gait run's stored configuration: a resume with another stiffness,
// servo or sub-step count is refused in one line naming the stored line, and the flags are
// refused on a problem that does not simulate.
TEST_F(OptimiseCli, GaitResumeWithOtherPhysicsIsRefused) {
  const std::string run_args =
      "optimise --gait basic --optimiser random --population 4 --out " + path("g");
  ASSERT_EQ(run(run_args + " --generations 1 --kp 20").code, 0);
  const std::string resume = run_args + " --generations 2 --resume";
  expect_input_error(resume + " --kp 21", "physics_servo");
  expect_input_error(resume + " --kp 20 --servo implicit_pd", "physics_servo");
  expect_input_error(resume + " --kp 20 --substeps 3", "physics_substeps");
  if (engine_available(PhysicsOptions::Engine::mujoco))
    expect_input_error(resume + " --kp 20 --engine mujoco", "physics_engine");
  EXPECT_EQ(run(resume + " --kp 20").code, 0);
  expect_input_error("optimise --problem zdt1 --kp 20 --out " + path("z"), "--kp");
  expect_input_error("optimise --problem zdt1 --engine mujoco --out " + path("z"), "--engine");
  expect_input_error("optimise --gait basic --engine foo --out " + path("z"), "--engine");
}

// ---- the progress line's hypervolume --------------------------------------------------------

#include "analysis/hypervolume.hpp"
#include "analysis/indicators.hpp"
#include "benchmarks/catalogue.hpp"

namespace {
// ZDT1 without its reference point, as a user's problem (or the gait problem) has none.
class NoReference : public Problem {
 public:
  NoReference() : inner_(make_problem("zdt1")) {}
  std::string name() const override { return "zdt1-noref"; }
  std::size_t dimension() const override { return inner_->dimension(); }
  Vector lower() const override { return inner_->lower(); }
  Vector upper() const override { return inner_->upper(); }
  std::vector<ObjectiveInfo> objectives() const override { return inner_->objectives(); }
  Evaluation evaluate(const Vector& x) const override { return inner_->evaluate(x); }

 private:
  std::unique_ptr<Problem> inner_;
};
}  // namespace

// Without a problem reference the progress line measures every generation against one point,
// set from the first generation's front and stated (it followed each front's own nadir before,
// so a run's figure could fall while its front improved).
TEST(OptimiseJob, ProgressHypervolumeUsesOneReferenceForTheRun) {
  OptimiseJob job;
  job.problem = "zdt1-noref";
  job.problem_object = std::make_shared<NoReference>();
  job.optimiser = "nsga2";
  job.optimiser_config.population = 20;
  job.generations = 12;
  job.threads = 1;
  job.progress_interval_s = 0;  // a line per generation
  job.out = gaitlab::testing::temp_path("progress_reference").string();
  fs::remove_all(job.out);
  std::vector<Population> pops;
  job.on_generation = [&](std::size_t, std::size_t, const Population& p) { pops.push_back(p); };
  std::ostringstream err;
  std::streambuf* old = std::cerr.rdbuf(err.rdbuf());
  run_job(job);
  std::cerr.rdbuf(old);
  ASSERT_EQ(pops.size(), 13u);
  const Problem& problem = *job.problem_object;
  auto points = [&](const Population& p) {
    std::vector<Vector> out;
    for (std::size_t i : nondominated_feasible(problem, p)) out.push_back(p[i].eval.objectives);
    return out;
  };
  const Vector ref = nadir_reference(points(pops.front()));
  const std::string text = err.str();
  const std::string key = "hypervolume ";
  std::size_t lines = 0, differs = 0;
  for (std::size_t at = 0; (at = text.find(key, at)) != std::string::npos; at += key.size()) {
    const double shown = std::stod(text.substr(at + key.size()));
    const std::string stated = "(reference fixed at generation 0's nadir + 10%; best";
    EXPECT_EQ(text.compare(text.find('(', at), stated.size(), stated), 0) << text.substr(at, 120);
    const std::size_t line_start = text.rfind('\n', at) + 1;  // npos + 1 == 0
    ASSERT_EQ(text.compare(line_start, 11, "generation "), 0) << text.substr(line_start, 80);
    const std::size_t g = std::stoul(text.substr(line_start + 11));
    const double fixed = hypervolume(points(pops[g]), ref);
    const double moving = hypervolume(points(pops[g]), nadir_reference(points(pops[g])));
    EXPECT_NEAR(shown, fixed, 1e-5 * std::abs(fixed)) << "generation " << g;
    differs += std::abs(moving - fixed) > 1e-3 * std::abs(fixed);
    ++lines;
  }
  EXPECT_GE(lines, 2u) << text;
  EXPECT_GE(differs, 1u) << "the test cannot tell a fixed reference from a moving one";
}
