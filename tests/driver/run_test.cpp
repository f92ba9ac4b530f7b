#include "driver/run.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"
#include "optimisers/ga.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

// ---- toy problems --------------------------------------------------------------------------

// Single objective: f = |x|^2 (minimise). Infeasible when x0 > 4, with a reason holding a comma.
class Sphere : public Problem {
 public:
  std::string name() const override { return "sphere"; }
  std::size_t dimension() const override { return 3; }
  Vector lower() const override { return {-5, -5, -5}; }
  Vector upper() const override { return {5, 5, 5}; }
  std::vector<std::string> variable_names() const override { return {"a_m", "b_m", "c_m"}; }
  std::vector<ObjectiveInfo> objectives() const override { return {{"f", Sense::minimise, "m^2"}}; }
  std::vector<std::string> metric_names() const override { return {"norm_m"}; }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    double s = 0;
    for (double v : x) s += v * v;
    e.objectives = {s};
    e.metrics = {std::sqrt(s)};
    if (x[0] > 4) {
      e.feasible = false;
      e.reason = "a_m above 4, out of range";
      e.violation = x[0] - 4;
    }
    return e;
  }
};

// Two objectives: speed = x0 (maximise), cost = x0^2 + x1 (minimise); records "fitness".
// Infeasible when x1 > 0.8.
class TradeOff : public Problem {
 public:
  std::string name() const override { return "tradeoff"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {0, 0}; }
  Vector upper() const override { return {1, 1}; }
  // Spelled out: inlining Problem's default trips GCC 12's false -Wrestrict (PR 105329).
  std::vector<std::string> variable_names() const override { return {"x0", "x1"}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"speed", Sense::maximise, "m/s"}, {"cost", Sense::minimise, "J"}};
  }
  std::vector<std::string> metric_names() const override { return {"fitness"}; }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {x[0], x[0] * x[0] + x[1]};
    e.metrics = {x[0] - e.objectives[1]};
    if (x[1] > 0.8) {
      e.feasible = false;
      e.reason = "x1 > 0.8";
      e.violation = x[1] - 0.8;
    }
    return e;
  }
};

// ---- toy optimisers ------------------------------------------------------------------------

// Scalar badness for the toys: infeasible worst, then the sum of minimised objectives.
double badness(const Problem& p, const Individual& ind) {
  if (!ind.eval.feasible) return 1e9 + ind.eval.violation;
  double s = 0;
  for (double v : minimised(ind.eval, p.objectives())) s += v;
  return s;
}

Vector random_point(const Problem& p, Rng& rng) {
  Vector x;
  const Vector lo = p.lower(), hi = p.upper();
  for (std::size_t i = 0; i < lo.size(); ++i) x.push_back(rng.uniform(lo[i], hi[i]));
  return x;
}

Population evaluate_all(const Problem& p, const std::vector<Vector>& xs, const Evaluator& ev) {
  auto evals = ev.evaluate(p, xs);
  Population pop;
  for (std::size_t i = 0; i < xs.size(); ++i) pop.push_back({xs[i], evals[i]});
  return pop;
}

// (1+1)-style random walk per individual; its step shrinks with evaluator.count(), so a resume
// that did not restore the count would diverge.
class RandomWalk : public Optimiser {
 public:
  explicit RandomWalk(std::size_t n = 8, double stop_below = -1) : n_(n), stop_below_(stop_below) {}
  std::string name() const override { return "random_walk"; }
  Population initialise(const Problem& p, const Vector& start, const Evaluator& ev,
                        Rng& rng) const override {
    std::vector<Vector> xs;
    if (!start.empty()) xs.push_back(start);
    while (xs.size() < n_) xs.push_back(random_point(p, rng));
    return evaluate_all(p, xs, ev);
  }
  Population evolve(const Problem& p, const Population& cur, const Evaluator& ev,
                    Rng& rng) const override {
    const double step = 0.3 / (1.0 + static_cast<double>(ev.count()) / 50.0);
    const Vector lo = p.lower(), hi = p.upper();
    std::vector<Vector> xs;
    for (auto& ind : cur) {
      if (xs.size() == ev.remaining()) break;  // the budget's last generation is cut
      Vector x = ind.x;
      for (std::size_t i = 0; i < x.size(); ++i)
        x[i] = std::clamp(x[i] + step * (2 * rng.uniform() - 1) * (hi[i] - lo[i]), lo[i], hi[i]);
      xs.push_back(x);
    }
    Population children = evaluate_all(p, xs, ev);
    Population next = cur;
    for (std::size_t i = 0; i < children.size(); ++i)
      if (badness(p, children[i]) < badness(p, next[i])) next[i] = children[i];
    return next;
  }
  bool done(const Problem& p, const Population& pop) const override {
    for (auto& ind : pop)
      if (ind.eval.feasible && badness(p, ind) < stop_below_) return true;
    return false;
  }

 private:
  std::size_t n_;
  double stop_below_;
};

// Evaluates a few fresh random points per generation and keeps the n best by the scalar
// badness: the population keeps dominated and infeasible points, so front filtering matters.
class FewPoints : public Optimiser {
 public:
  std::string name() const override { return "few_points"; }
  Population initialise(const Problem& p, const Vector&, const Evaluator& ev,
                        Rng& rng) const override {
    std::vector<Vector> xs;
    for (int i = 0; i < 10; ++i) xs.push_back(random_point(p, rng));
    return evaluate_all(p, xs, ev);
  }
  Population evolve(const Problem& p, const Population& cur, const Evaluator& ev,
                    Rng& rng) const override {
    std::vector<Vector> xs;
    for (int i = 0; i < 4; ++i) xs.push_back(random_point(p, rng));
    Population all = cur;
    for (auto& ind : evaluate_all(p, xs, ev)) all.push_back(ind);
    // Keep the 10 best, but let one random survivor through so dominated points stay.
    const std::size_t lucky = rng.below(all.size());
    std::stable_sort(all.begin(), all.end(), [&](const Individual& a, const Individual& b) {
      return badness(p, a) < badness(p, b);
    });
    Population next(all.begin(), all.begin() + 9);
    next.push_back(all[std::max<std::size_t>(lucky, 9)]);
    return next;
  }
};

// ---- helpers -------------------------------------------------------------------------------

fs::path fresh_dir(const std::string& name) {
  const fs::path d = gaitlab::testing::temp_path(name);
  fs::remove_all(d);
  return d;
}

std::string bytes(const fs::path& f) {
  return read_file_bytes(f.string());
}

// Every file's bytes but the lock file's (which holds the pid of the last run that opened it).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename() == "gaitlab.lock")
      continue;
    else if (e.is_regular_file())
      out[fs::relative(e.path(), dir).string()] = bytes(e.path());
    else
      out[fs::relative(e.path(), dir).string() + "/"] = "";
  return out;
}

void write(const fs::path& f, const std::string& text) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out << text;
}

RunOptions opts(const fs::path& dir, std::size_t generations, std::uint64_t seed = 7) {
  RunOptions o;
  o.generations = generations;
  o.seed = seed;
  o.out_dir = dir.string();
  o.quiet = true;
  o.checkpoint_seconds = 0;  // every generation: the kill tests walk through every commit
  o.config_text =
      "[problem]\nname = \"toy\"\n[optimiser]\nsize = 8\nnote = \"a \\\"quoted\\\" word\"\n";
  return o;
}

RunResult run(const Optimiser& opt, const Problem& prob, const RunOptions& o, unsigned threads = 1,
              const Vector& start = {}) {
  Evaluator ev(threads);
  return run_optimisation(opt, prob, ev, o, start);
}

// History without the elapsed_s column (wall time differs between runs by nature).
std::vector<std::vector<std::string>> history_untimed(const fs::path& dir) {
  CsvTable t = read_csv((dir / "history.csv").string());
  const std::size_t el = t.column("elapsed_s");
  for (auto& r : t.rows) r.erase(r.begin() + static_cast<long>(el));
  return t.rows;
}

void expect_same_run(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(bytes(a / "checkpoint/population.csv"), bytes(b / "checkpoint/population.csv"));
  EXPECT_EQ(bytes(a / "front.csv"), bytes(b / "front.csv"));
  EXPECT_EQ(history_untimed(a), history_untimed(b));
  const auto sa = parse_state_toml(bytes(a / "checkpoint/state.toml"), "a");
  const auto sb = parse_state_toml(bytes(b / "checkpoint/state.toml"), "b");
  EXPECT_EQ(sa.rng_state, sb.rng_state);
  EXPECT_EQ(sa.evaluations, sb.evaluations);
  EXPECT_EQ(sa.generation, sb.generation);
}

// Runs the InputError-raising resume and checks the folder did not change at all.
std::string expect_resume_refused(const Optimiser& opt, const Problem& prob, const RunOptions& o) {
  const auto before = snapshot(o.out_dir);
  std::string message;
  try {
    run(opt, prob, o);
    ADD_FAILURE() << "resume accepted";
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_EQ(snapshot(o.out_dir), before) << "the folder changed: " << message;
  return message;
}

// ---- tests ---------------------------------------------------------------------------------

TEST(Run, InterruptedAfterEveryGenerationEndsByteIdentical) {
  Sphere sphere;
  TradeOff tradeoff;
  RandomWalk walk;
  FewPoints few;
  const std::size_t G = 6;
  for (auto [opt, prob] :
       {std::pair<const Optimiser*, const Problem*>{&walk, &sphere}, {&few, &tradeoff}}) {
    const fs::path whole = fresh_dir("whole_" + prob->name());
    const RunResult full = run(*opt, *prob, opts(whole, G));
    EXPECT_EQ(full.generations, G);
    for (std::size_t k = 0; k < G; ++k) {
      SCOPED_TRACE(prob->name() + " interrupted after generation " + std::to_string(k));
      const fs::path part = fresh_dir("part_" + prob->name());
      // An "interruption" after generation k: a run whose budget was k (the checkpoint of a
      // killed run is the same, since it is written before the next generation starts).
      if (k == 0) {
        RunOptions o = opts(part, 1);
        // Stop right after the initial population (8 or 10 points): the budget is never overrun.
        o.max_evaluations = opt == &walk ? 8 : 10;
        run(*opt, *prob, o);
      } else {
        run(*opt, *prob, opts(part, k));
      }
      EXPECT_EQ(parse_state_toml(bytes(part / "checkpoint/state.toml"), "s").generation, k);
      RunOptions o = opts(part, G);
      o.resume = true;
      const RunResult resumed = run(*opt, *prob, o);
      EXPECT_TRUE(resumed.resumed);
      EXPECT_EQ(resumed.generations, G);
      EXPECT_EQ(resumed.evaluations, full.evaluations);
      expect_same_run(whole, part);
    }
  }
}

TEST(Run, ResumeWithRaisedGenerations) {
  Sphere prob;
  RandomWalk opt;
  const fs::path whole = fresh_dir("raised_whole"), part = fresh_dir("raised_part");
  run(opt, prob, opts(whole, 9));
  run(opt, prob, opts(part, 4));
  RunOptions o = opts(part, 6);
  o.resume = true;
  EXPECT_EQ(run(opt, prob, o).generations, 6u);
  o.generations = 9;  // raised twice
  EXPECT_EQ(run(opt, prob, o).generations, 9u);
  expect_same_run(whole, part);
  EXPECT_EQ(history_untimed(part).size(), 10u);
}

TEST(Run, ResumeOfAFinishedRunChangesNothingButTiming) {
  Sphere prob;
  RandomWalk opt;
  const fs::path d = fresh_dir("finished");
  run(opt, prob, opts(d, 3));
  const std::string pop = bytes(d / "checkpoint/population.csv");
  const std::string front = bytes(d / "front.csv");
  RunOptions o = opts(d, 3);
  o.resume = true;
  const RunResult r = run(opt, prob, o);
  EXPECT_EQ(r.generations, 3u);
  EXPECT_EQ(r.evaluations, 32u);
  EXPECT_EQ(bytes(d / "checkpoint/population.csv"), pop);
  EXPECT_EQ(bytes(d / "front.csv"), front);
}

TEST(Run, HistoryRowsAfterTheCheckpointAreDropped) {
  // A kill after history.csv was written but before the checkpoint: history is one row ahead.
  Sphere prob;
  RandomWalk opt;
  const fs::path whole = fresh_dir("hist_whole"), part = fresh_dir("hist_part");
  run(opt, prob, opts(whole, 5));
  run(opt, prob, opts(part, 2));
  std::string h = bytes(part / "history.csv");
  h += "3,32,0.5,0.6,8,1.5\n4,40,0.4,0.5,8,2.5\n";
  write(part / "history.csv", h);
  RunOptions o = opts(part, 5);
  o.resume = true;
  run(opt, prob, o);
  expect_same_run(whole, part);
  // Also when resuming needs no further generation.
  const fs::path done = fresh_dir("hist_done");
  run(opt, prob, opts(done, 2));
  write(done / "history.csv", bytes(done / "history.csv") + "3,32,0.5,0.6,8,1.5\n");
  o = opts(done, 2);
  o.resume = true;
  run(opt, prob, o);
  EXPECT_EQ(history_untimed(done).size(), 3u);
}

TEST(Run, KillBetweenStateCommitAndRenameIsRecovered) {
  TradeOff prob;
  FewPoints opt;
  const fs::path whole = fresh_dir("kill_whole"), part = fresh_dir("kill_part");
  run(opt, prob, opts(whole, 5));
  run(opt, prob, opts(part, 2));
  const std::string gen2 = bytes(part / "checkpoint/population.csv");
  RunOptions o = opts(part, 3);
  o.resume = true;
  run(opt, prob, o);
  // Rebuild the instant after state.toml (generation 3) was committed, before the rename.
  fs::rename(part / "checkpoint/population.csv", part / "checkpoint/population.pending.csv");
  write(part / "checkpoint/population.csv", gen2);
  o.generations = 5;
  run(opt, prob, o);
  expect_same_run(whole, part);
  EXPECT_FALSE(fs::exists(part / "checkpoint/population.pending.csv"));
}

TEST(Run, KillBeforeStateCommitLeavesAStalePendingFileThatIsIgnored) {
  TradeOff prob;
  FewPoints opt;
  const fs::path whole = fresh_dir("stale_whole"), part = fresh_dir("stale_part");
  run(opt, prob, opts(whole, 4));
  run(opt, prob, opts(part, 2));
  write(part / "checkpoint/population.pending.csv", "generation,individual\n3,0\n");
  RunOptions o = opts(part, 4);
  o.resume = true;
  run(opt, prob, o);
  expect_same_run(whole, part);
}

// A state.toml that cannot be written (a full disk; here a folder in its place) fails the run
// with an InputError and leaves no pending population behind: nothing was committed.
TEST(Run, AStateThatCannotBeWrittenLeavesNoPendingPopulation) {
  TradeOff prob;
  FewPoints opt;
  const fs::path dir = fresh_dir("state_unwritable");
  {
    RunFolder f(dir.string(), "optimise");
    f.after_step = [&](const std::string& step) {
      if (step == "write checkpoint/population.pending.csv")
        fs::create_directories(dir / "checkpoint/state.toml/blocked");
    };
    RunOptions o = opts(dir, 3);
    o.folder = &f;
    EXPECT_THROW(run(opt, prob, o), InputError);
  }
  EXPECT_TRUE(fs::exists(dir / "history.csv"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint/population.pending.csv"));
  fs::remove_all(dir / "checkpoint/state.toml");
  run(opt, prob, opts(dir, 3));  // what is left is a fresh run's to take
  const fs::path whole = fresh_dir("state_unwritable_whole");
  run(opt, prob, opts(whole, 3));
  expect_same_run(whole, dir);
}

class CorruptCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    run(opt, prob, opts(dir, 3));
    resume = opts(dir, 6);
    resume.resume = true;
  }
  fs::path file(const char* name) const { return dir / "checkpoint" / name; }
  void edit_state(const std::function<void(CheckpointState&)>& f) {
    CheckpointState s = parse_state_toml(bytes(file("state.toml")), "state");
    f(s);
    write(file("state.toml"), state_toml(s));
  }
  Sphere prob;
  RandomWalk opt;
  fs::path dir;
  RunOptions resume;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST_F(CorruptCheckpoint, TruncatedPopulation) {
  const std::string p = bytes(file("population.csv"));
  write(file("population.csv"), p.substr(0, p.size() / 2));
  const auto msg = expect_resume_refused(opt, prob, resume);
  EXPECT_TRUE(contains(msg, "population.csv does not match state.toml")) << msg;
}

TEST_F(CorruptCheckpoint, EditedValueBreaksTheHash) {
  std::string p = bytes(file("population.csv"));
  const auto last_line = p.rfind('\n', p.size() - 2) + 1;
  ASSERT_EQ(p.substr(last_line, 4), "3,7,");
  p[last_line + 4] = p[last_line + 4] == '1' ? '2' : '1';  // a different gene value
  write(file("population.csv"), p);
  const auto msg = expect_resume_refused(opt, prob, resume);
  EXPECT_TRUE(contains(msg, "hash")) << msg;
  EXPECT_TRUE(contains(msg, "column 'x.a_m' was edited")) << msg;
}

TEST_F(CorruptCheckpoint, BadRngText) {
  edit_state([](CheckpointState& s) { s.rng_state = "not an engine state"; });
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "RNG"));
  edit_state([](CheckpointState& s) { s.rng_state = s.rng_state.substr(0, 200); });
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "RNG"));
  edit_state([](CheckpointState& s) { s.rng_state += " 12"; });  // trailing garbage
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "RNG"));
}

TEST_F(CorruptCheckpoint, MissingStateFile) {
  fs::remove(file("state.toml"));
  const auto msg = expect_resume_refused(opt, prob, resume);
  EXPECT_TRUE(contains(msg, "state.toml is missing")) << msg;
}

TEST_F(CorruptCheckpoint, MissingPopulationFile) {
  fs::remove(file("population.csv"));
  const auto msg = expect_resume_refused(opt, prob, resume);
  EXPECT_TRUE(contains(msg, "population.csv is missing")) << msg;
}

TEST_F(CorruptCheckpoint, TruncatedStateFile) {
  const std::string s = bytes(file("state.toml"));
  write(file("state.toml"), s.substr(0, s.size() / 3));
  const auto msg = expect_resume_refused(opt, prob, resume);
  EXPECT_TRUE(contains(msg, "state.toml")) << msg;
}

TEST_F(CorruptCheckpoint, StateGenerationDisagreesWithPopulation) {
  edit_state([](CheckpointState& s) { s.generation = 2; });
  const auto msg = expect_resume_refused(opt, prob, resume);
  EXPECT_TRUE(contains(msg, "holds generation 3, state.toml says 2")) << msg;
}

TEST_F(CorruptCheckpoint, MissingOrShortHistory) {
  const std::string h = bytes(dir / "history.csv");
  write(dir / "history.csv", h.substr(0, h.rfind('\n', h.size() - 2) + 1));  // drop last row
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "generation 3"));
  fs::remove(dir / "history.csv");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "history.csv is missing"));
}

TEST_F(CorruptCheckpoint, MismatchedConfigSeedOptimiserProblemOrGenerations) {
  RunOptions o = resume;
  o.config_text = "[problem]\nname = \"toy\"\n[optimiser]\nsize = 9\n";
  auto msg = expect_resume_refused(opt, prob, o);
  EXPECT_TRUE(contains(msg, "line 4: 'size = 9' here, 'size = 8' in the checkpoint")) << msg;
  o = resume;
  o.seed = 8;
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, o), "seed 7"));
  FewPoints other;
  EXPECT_TRUE(contains(expect_resume_refused(other, prob, resume), "optimiser 'random_walk'"));
  TradeOff other_problem;
  EXPECT_TRUE(contains(expect_resume_refused(opt, other_problem, resume), "problem 'sphere'"));
  o = resume;
  o.generations = 2;
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, o), "beyond generations 2"));
}

// Edits of state.toml's text (no checksum recomputed): each is refused naming the field.
TEST_F(CorruptCheckpoint, EditedStateFieldsAreNamed) {
  const std::string original = bytes(file("state.toml"));
  auto edit = [&](const std::string& from, const std::string& to) {
    const auto at = original.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    std::string s = original;
    s.replace(at, from.size(), to);
    write(file("state.toml"), s);
  };
  edit("evaluations = 32", "evaluations = 33");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume),
                       "state.toml': 'evaluations' does not match its checksum"));
  const auto rng = original.find("rng_state = \"") + 13;
  edit(original.substr(rng, 6), original[rng] == '1' ? "2" + original.substr(rng + 1, 5)
                                                     : "1" + original.substr(rng + 1, 5));
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume),
                       "'rng_state' does not match its checksum"));
  edit("elapsed_s = ", "elapsed_s = 1");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "'elapsed_s'"));
  edit("[checksums]", "[checksum]");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "'checksums' is missing"));
  write(file("state.toml"), original);
  EXPECT_NO_THROW(run(opt, prob, resume));  // the control: unedited, it resumes
}

TEST_F(CorruptCheckpoint, EditedHistoryValueIsNamed) {
  const std::string original = bytes(dir / "history.csv");
  for (const char* column : {"best", "evaluations", "feasible_count", "median"}) {
    CsvTable t = parse_csv(original, "history");
    t.rows[1][t.column(column)] = "1";
    write(dir / "history.csv", t.to_string());
    EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume),
                         std::string("history.csv column '") + column + "' (generations 0..3)"))
        << column;
  }
  CsvTable t = parse_csv(original, "history");
  t.rows[2][t.column("elapsed_s")] = "inf";
  write(dir / "history.csv", t.to_string());
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "elapsed_s must be finite"));
}

// Sphere with its second gene an integer (same name and files).
class IntegerSphere : public Sphere {
 public:
  std::vector<bool> integer() const override { return {false, true, false}; }
};

// Values the driver can never write, with population_hash recomputed so only the value check
// can catch them: each is refused naming the row and the gene (or field).
TEST_F(CorruptCheckpoint, ImpossibleValuesAreRefusedEvenWithARecomputedHash) {
  const std::string original = bytes(file("population.csv"));
  auto set = [&](const Problem& problem, std::size_t row, const std::string& column,
                 const std::string& value) {
    CsvTable t = parse_csv(original, "population");
    const std::string whole = "1";
    if (&problem != &prob)  // the integer problem: every row's b_m made whole first
      for (auto& r : t.rows) r[t.column("x.b_m")].assign(whole);
    if (row < t.rows.size()) t.rows[row][t.column(column)] = value;
    const std::string text = t.to_string();
    write(file("population.csv"), text);
    edit_state([&](CheckpointState& s) { s.population_hash = content_hash(text); });
  };
  for (const char* v : {"nan", "inf", "-inf"}) {
    set(prob, 2, "x.a_m", v);
    EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume),
                         "population.csv row 3, gene 'a_m': " + std::string(v) + " is not finite"))
        << v;
  }
  set(prob, 0, "x.c_m", "5.5");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume),
                       "row 1, gene 'c_m': 5.5 is outside its bounds [-5, 5]"));
  set(prob, 4, "violation", "-1");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume), "row 5, violation: -1"));
  CsvTable t = parse_csv(original, "population");
  std::size_t feasible = 0;
  while (t.rows[feasible][t.column("feasible")] != "1") ++feasible;
  set(prob, feasible, "f", "nan");
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, resume),
                       "objective 'f': nan is not finite in a feasible individual"));

  IntegerSphere integer_problem;
  set(integer_problem, 99, "x.b_m", "");  // every b_m whole: accepted by the value check
  EXPECT_NO_THROW(run(opt, integer_problem, resume));
  SetUp();
  set(integer_problem, 3, "x.b_m", "2.5");
  EXPECT_TRUE(contains(expect_resume_refused(opt, integer_problem, resume),
                       "row 4, gene 'b_m': 2.5 is not a whole number"));
}

TEST(Run, ResumeWithoutACheckpoint) {
  const fs::path d = fresh_dir("nothing");
  fs::create_directories(d);
  Sphere prob;
  RandomWalk opt;
  RunOptions o = opts(d, 3);
  o.resume = true;
  EXPECT_TRUE(contains(expect_resume_refused(opt, prob, o), "holds no run"));
}

TEST(Run, RefusesToOverwriteARun) {
  const fs::path d = fresh_dir("overwrite");
  Sphere prob;
  RandomWalk opt;
  run(opt, prob, opts(d, 2));
  const auto before = snapshot(d);
  try {
    run(opt, prob, opts(d, 2, 99));
    FAIL() << "overwrote a run";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "already holds a run")) << e.what();
    EXPECT_TRUE(contains(e.what(), "--resume")) << e.what();
  }
  EXPECT_EQ(snapshot(d), before);
  // A folder holding files this command did not write is refused untouched, whatever they are.
  for (const char* name : {"notes.txt", "best.toml", "history.csv"}) {
    const fs::path other = fresh_dir(std::string("other_") + name);
    fs::create_directories(other);
    write(other / name, "hello");
    try {
      run(opt, prob, opts(other, 1));
      ADD_FAILURE() << "wrote into a folder holding " << name;
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), "'" + other.string() + "' holds " + name)) << e.what();
    }
    EXPECT_EQ(bytes(other / name), "hello");
    EXPECT_FALSE(fs::exists(other / "checkpoint"));
  }
}

TEST(Run, ASecondRunOnALockedFolderIsRefused) {
  const fs::path d = fresh_dir("locked");
  Sphere prob;
  RandomWalk opt;
  RunFolder held(d.string(), "optimise");
  try {
    run(opt, prob, opts(d, 1));
    FAIL() << "ran into a locked folder";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(
        e.what(), "is in use by another gaitlab run (pid " + std::to_string(::getpid()) + ")"))
        << e.what();
  }
  EXPECT_TRUE(held.entries().empty());
  RunOptions resume = opts(d, 1);
  resume.resume = true;
  EXPECT_THROW(run(opt, prob, resume), InputError);
}

// A kill after any step of the driver's writes (every write, rename and remove, in order, in a
// fresh run and in a resumed one) leaves a folder that --resume or a fresh run accepts, and
// finishing it gives the uninterrupted run's files byte for byte.
TEST(Run, AKillAfterAnyStepLeavesAFolderThatResumeOrAFreshRunAccepts) {
  struct Killed {};
  TradeOff prob;
  FewPoints opt;
  const std::size_t G = 3;
  const fs::path whole = fresh_dir("steps_whole");
  std::vector<std::string> steps;
  {
    RunFolder f(whole.string(), "optimise");
    f.after_step = [&](const std::string& step) { steps.push_back(step); };
    RunOptions o = opts(whole, G);
    o.folder = &f;
    run(opt, prob, o);
  }
  // 4 steps per generation (history, pending, state, rename), then front.csv.
  ASSERT_EQ(steps.size(), 4 * (G + 1) + 1);
  EXPECT_EQ(steps[0], "write history.csv");
  EXPECT_EQ(steps[2], "write checkpoint/state.toml");
  // Stops a run after its k-th step (k = 0: before its first write), as a kill would.
  auto killed_run = [&](const fs::path& dir, const RunOptions& base, std::size_t k) {
    RunFolder f(dir.string(), "optimise");
    std::size_t done = 0;
    f.after_step = [&](const std::string&) {
      if (++done >= k) throw Killed{};
    };
    RunOptions o = base;
    o.folder = &f;
    if (k == 0) return;  // killed right after taking the lock
    try {
      run(opt, prob, o);
      ADD_FAILURE() << "not killed at step " << k;
    } catch (const Killed&) {
    }
  };
  // Either --resume or a fresh run must take the folder; then the run must end as `whole`.
  auto finish = [&](const fs::path& dir) {
    RunOptions o = opts(dir, G);
    o.resume = true;
    try {
      run(opt, prob, o);
    } catch (const InputError& resume_refused) {
      o.resume = false;
      try {
        run(opt, prob, o);
      } catch (const InputError& fresh_refused) {
        ADD_FAILURE() << "neither accepts the folder: " << resume_refused.what() << " / "
                      << fresh_refused.what();
        return;
      }
    }
    expect_same_run(whole, dir);
    EXPECT_FALSE(fs::exists(dir / "checkpoint/population.pending.csv"));
  };
  for (std::size_t k = 0; k < steps.size(); ++k) {
    SCOPED_TRACE("fresh run killed after step " + std::to_string(k) +
                 (k ? " (" + steps[k - 1] + ")" : ""));
    const fs::path part = fresh_dir("steps_part");
    killed_run(part, opts(part, G), k);
    // A kill in the middle of the next write leaves its temporary too.
    write(part / ("history.csv.tmp." + std::to_string(::getpid() + 1) + ".0"), "half a fi");
    finish(part);
  }
  // A resumed session killed after each of its steps.
  for (std::size_t k = 0; k <= 4 * 2 + 2; ++k) {
    SCOPED_TRACE("resumed run killed after step " + std::to_string(k));
    const fs::path part = fresh_dir("steps_resumed");
    run(opt, prob, opts(part, 1));
    RunOptions o = opts(part, G);
    o.resume = true;
    killed_run(part, o, k);
    finish(part);
  }
}

TEST(Run, FrontHoldsOnlyNondominatedFeasiblePointsAndFitness) {
  TradeOff prob;
  FewPoints opt;
  const fs::path d = fresh_dir("front_multi");
  run(opt, prob, opts(d, 8));
  std::size_t generation = 0;
  const Population pop =
      read_population_csv(prob, (d / "checkpoint/population.csv").string(), generation);
  const CsvTable front = read_csv((d / "front.csv").string());
  EXPECT_EQ(front.comment_value("objectives"), "speed:max,cost:min");
  ASSERT_TRUE(front.has_column("m.fitness"));
  const std::size_t is = front.column("speed"), ic = front.column("cost"),
                    ifz = front.column("feasible"), ii = front.column("individual");
  // Brute force over the population file: every feasible individual that no feasible one
  // dominates, and nothing else.
  std::vector<std::size_t> expected;
  for (std::size_t a = 0; a < pop.size(); ++a) {
    if (!pop[a].eval.feasible) continue;
    bool dominated = false;
    for (std::size_t b = 0; b < pop.size(); ++b) {
      if (!pop[b].eval.feasible) continue;
      const double sa = pop[a].eval.objectives[0], ca = pop[a].eval.objectives[1];
      const double sb = pop[b].eval.objectives[0], cb = pop[b].eval.objectives[1];
      if (sb >= sa && cb <= ca && (sb > sa || cb < ca)) dominated = true;
    }
    if (!dominated) expected.push_back(a);
  }
  ASSERT_LT(expected.size(), pop.size()) << "toy population has no dominated point to filter";
  std::vector<std::size_t> got;
  for (std::size_t r = 0; r < front.rows.size(); ++r) {
    EXPECT_EQ(front.rows[r][ifz], "1");
    got.push_back(static_cast<std::size_t>(front.number(r, ii)));
    if (r > 0) {
      EXPECT_GE(front.number(r - 1, is), front.number(r, is));  // best speed first
    }
    EXPECT_EQ(front.number(r, is), pop[got.back()].eval.objectives[0]);
    EXPECT_EQ(front.number(r, ic), pop[got.back()].eval.objectives[1]);
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);
}

TEST(Run, SingleObjectiveFrontIsThePopulationBestFirstWithAFitnessColumn) {
  Sphere prob;
  RandomWalk opt;
  const fs::path d = fresh_dir("front_single");
  // Start from an infeasible point and stop after the initial population, so it holds one.
  RunOptions o = opts(d, 1);
  o.max_evaluations = 8;
  run(opt, prob, o, 1, {4.9, 4.9, 4.9});
  const CsvTable front = read_csv((d / "front.csv").string());
  EXPECT_EQ(front.comment_value("objectives"), "f:min");
  EXPECT_TRUE(contains(front.comment_value("fitness"), "equals objective f"));
  ASSERT_EQ(front.rows.size(), 8u);
  const std::size_t f = front.column("f"), fit = front.column("fitness"),
                    feas = front.column("feasible");
  bool seen_infeasible = false;
  for (std::size_t r = 0; r < front.rows.size(); ++r) {
    EXPECT_EQ(front.rows[r][fit], front.rows[r][f]);
    if (front.rows[r][feas] == "0") {
      seen_infeasible = true;
      EXPECT_EQ(front.rows[r][front.column("reason")], "a_m above 4%2C out of range");
    } else {
      EXPECT_FALSE(seen_infeasible) << "feasible after infeasible in row " << r;
      if (r > 0) {
        EXPECT_LE(front.number(r - 1, f), front.number(r, f));
      }
    }
  }
  EXPECT_TRUE(seen_infeasible);
  // And it reads back into the same individuals.
  const Population back = read_front_csv(prob, (d / "front.csv").string());
  EXPECT_EQ(back.size(), 8u);
  EXPECT_EQ(back[0].eval.objectives[0], front.number(0, f));
}

TEST(Run, HistoryHasOneRowPerGeneration) {
  Sphere prob;
  RandomWalk opt;
  const fs::path d = fresh_dir("history");
  const RunResult r = run(opt, prob, opts(d, 5));
  const CsvTable h = read_csv((d / "history.csv").string());
  ASSERT_EQ(h.rows.size(), 6u);
  EXPECT_TRUE(contains(h.comment_value("best"), "[m^2]"));
  EXPECT_TRUE(contains(h.comment_value("elapsed_s"), "[s]"));
  double previous_best = INFINITY;
  for (std::size_t g = 0; g <= 5; ++g) {
    EXPECT_EQ(h.number(g, h.column("generation")), static_cast<double>(g));
    EXPECT_EQ(h.number(g, h.column("evaluations")), 8.0 * static_cast<double>(g + 1));
    const double best = h.number(g, h.column("best"));
    EXPECT_LE(best, previous_best);  // the walk is elitist
    EXPECT_LE(best, h.number(g, h.column("median")));
    previous_best = best;
    if (g) {
      EXPECT_GE(h.number(g, h.column("elapsed_s")), h.number(g - 1, h.column("elapsed_s")));
    }
  }
  double best = INFINITY;
  std::size_t feasible = 0;
  for (auto& ind : r.population)
    if (ind.eval.feasible) {
      best = std::min(best, ind.eval.objectives[0]);
      ++feasible;
    }
  EXPECT_EQ(h.number(5, h.column("best")), best);
  EXPECT_EQ(h.number(5, h.column("feasible_count")), static_cast<double>(feasible));
}

TEST(Run, DeterministicWithOneAndTwoThreads) {
  TradeOff prob;
  FewPoints few;
  Sphere sphere;
  RandomWalk walk;
  const fs::path a = fresh_dir("threads1"), b = fresh_dir("threads2");
  run(few, prob, opts(a, 6), 1);
  run(few, prob, opts(b, 6), 2);
  expect_same_run(a, b);
  const fs::path c = fresh_dir("threads1s"), e = fresh_dir("threads2s");
  run(walk, sphere, opts(c, 6), 1);
  run(walk, sphere, opts(e, 3), 2);
  RunOptions o = opts(e, 6);
  o.resume = true;
  run(walk, sphere, o, 1);  // resumed with another thread count
  expect_same_run(c, e);
  // A different seed gives a different run (the comparison above could not pass vacuously).
  const fs::path f = fresh_dir("seed8");
  run(walk, sphere, opts(f, 6, 8), 1);
  EXPECT_NE(bytes(c / "checkpoint/population.csv"), bytes(f / "checkpoint/population.csv"));
}

TEST(Run, MaxEvaluationsIsSpentExactlyNeverOverrun) {
  Sphere prob;
  RandomWalk opt;
  const fs::path d = fresh_dir("budget");
  RunOptions o = opts(d, 50);
  o.max_evaluations = 20;  // 8 per generation: 8, 16, then a generation cut to 4 -> 20
  const RunResult r = run(opt, prob, o);
  EXPECT_EQ(r.generations, 2u);
  EXPECT_EQ(r.evaluations, 20u);
  EXPECT_TRUE(r.budget_reached);
  EXPECT_EQ(r.stop, StopReason::evaluations);
  EXPECT_FALSE(r.optimiser_done);
  // No generation limit: the budget alone runs to its end.
  o = opts(fresh_dir("budget_only"), 0);
  o.max_evaluations = 44;
  const RunResult b = run(opt, prob, o);
  EXPECT_EQ(b.evaluations, 44u);
  EXPECT_EQ(b.generations, 5u);
  EXPECT_EQ(b.stop, StopReason::evaluations);
  // An initial population larger than the budget is refused, not overrun.
  o = opts(fresh_dir("budget_small"), 3);
  o.max_evaluations = 5;
  EXPECT_THROW(run(opt, prob, o), InputError);
}

TEST(Run, OptimiserDoneStopsTheRun) {
  Sphere prob;
  RandomWalk opt(8, 1e9);  // any feasible point satisfies it
  const fs::path d = fresh_dir("done");
  const RunResult r = run(opt, prob, opts(d, 50));
  EXPECT_EQ(r.generations, 0u);
  EXPECT_TRUE(r.optimiser_done);
  EXPECT_TRUE(fs::exists(d / "front.csv"));
  RandomWalk never(8, -1);
  const RunResult r2 = run(never, prob, opts(fresh_dir("not_done"), 3));
  EXPECT_EQ(r2.generations, 3u);
  EXPECT_FALSE(r2.optimiser_done);
}

// A progress log's lines, as run() wrote them to `log`.
std::vector<std::string> log_lines(const std::ostringstream& log) {
  std::vector<std::string> lines;
  std::istringstream in(log.str());
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(Run, ProgressLinesUnlessQuiet) {
  Sphere prob;
  RandomWalk opt;
  std::ostringstream log;
  RunOptions o = opts(fresh_dir("progress"), 3);
  o.quiet = false;
  o.log = &log;
  o.progress_interval_s = 0;  // a line per generation
  o.summary = [](const Population& p) { return "size " + std::to_string(p.size()); };
  run(opt, prob, o);
  const std::vector<std::string> lines = log_lines(log);
  ASSERT_EQ(lines.size(), 4u);
  for (std::size_t g = 0; g < 4; ++g) {
    const std::string head = "generation " + std::to_string(g) + "/3  evaluations " +
                             std::to_string(8 * (g + 1)) + "  size 8  elapsed ";
    EXPECT_EQ(lines[g].substr(0, head.size()), head);
    EXPECT_TRUE(contains(lines[g], " s  ETA ")) << lines[g];
  }
  std::ostringstream quiet_log;
  o = opts(fresh_dir("progress_quiet"), 3);
  o.log = &quiet_log;
  run(opt, prob, o);
  EXPECT_TRUE(quiet_log.str().empty());
}

// By default a fast run prints a line a second at most (the first and the last generation
// always), and builds the summary of the lines it prints only.
TEST(Run, ProgressLinesAreRateLimitedAndOnlyPrintedOnesBuildTheirSummary) {
  Sphere prob;
  RandomWalk opt;
  std::ostringstream log;
  RunOptions o = opts(fresh_dir("progress_limited"), 2000);
  o.quiet = false;
  o.log = &log;
  EXPECT_EQ(o.progress_interval_s, 1.0);
  std::size_t summaries = 0;
  o.summary = [&](const Population&) { return "call " + std::to_string(++summaries); };
  const auto t0 = std::chrono::steady_clock::now();
  run(opt, prob, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<std::string> lines = log_lines(log);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_LE(lines.size(), 2u + static_cast<std::size_t>(seconds)) << log.str();
  EXPECT_EQ(summaries, lines.size());
  EXPECT_EQ(lines.front().rfind("generation 0/2000 ", 0), 0u);
  EXPECT_EQ(lines.back().rfind("generation 2000/2000 ", 0), 0u);
  EXPECT_TRUE(contains(lines.back(), "ETA 0.0 s")) << lines.back();
  o = opts(fresh_dir("progress_bad"), 1);
  o.progress_interval_s = -1;
  EXPECT_THROW(validate(o), InputError);
}

TEST(Run, ValidationNamesTheField) {
  auto message = [](const RunOptions& o) {
    try {
      validate(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  RunOptions o = opts(fresh_dir("valid"), 3);
  EXPECT_EQ(message(o), "accepted");
  o.generations = 0;
  EXPECT_TRUE(contains(message(o), "generations")) << message(o);
  o = opts(fresh_dir("valid"), 3);
  o.out_dir.clear();
  EXPECT_TRUE(contains(message(o), "out_dir")) << message(o);
  o = opts(fresh_dir("valid"), 3);
  o.config_text = "this is = = not toml";
  EXPECT_TRUE(contains(message(o), "config_text")) << message(o);
  // run_optimisation validates before touching the disk.
  Sphere prob;
  RandomWalk opt;
  EXPECT_THROW(run(opt, prob, o), InputError);
  EXPECT_FALSE(fs::exists(o.out_dir));
}

// Sphere that counts the evaluations really run.
class CountedSphere : public Sphere {
 public:
  Evaluation evaluate(const Vector& x) const override {
    ++calls;
    return Sphere::evaluate(x);
  }
  mutable std::atomic<std::size_t> calls{0};
};

// A sparser checkpoint cadence writes fewer checkpoints, never other files: the run ends as one
// checkpointed every generation, and a kill after any of its steps resumes to the same files.
TEST(Run, CheckpointEveryNGenerationsEndsTheSameAndSurvivesAKillAnywhere) {
  struct Killed {};
  TradeOff prob;
  FewPoints opt;
  const std::size_t G = 7;
  const fs::path whole = fresh_dir("every_whole");
  run(opt, prob, opts(whole, G));
  auto sparse_opts = [&](const fs::path& dir) {
    RunOptions o = opts(dir, G);
    o.checkpoint_every = 3;
    o.checkpoint_seconds = std::numeric_limits<double>::infinity();  // no time rule
    return o;
  };
  const fs::path sparse = fresh_dir("every_sparse");
  std::vector<std::size_t> committed, reported;
  std::size_t steps = 0;
  {
    RunFolder f(sparse.string(), "optimise");
    f.after_step = [&](const std::string& step) {
      ++steps;
      if (step == "write checkpoint/state.toml")
        committed.push_back(
            parse_state_toml(bytes(sparse / "checkpoint/state.toml"), "state").generation);
    };
    RunOptions o = sparse_opts(sparse);
    o.folder = &f;
    o.on_generation = [&](std::size_t g, std::size_t, const Population&) { reported.push_back(g); };
    run(opt, prob, o);
  }
  EXPECT_EQ(committed, (std::vector<std::size_t>{0, 3, 6, 7}));  // the first and last always
  EXPECT_EQ(reported, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(steps, 4 * committed.size() + 1);
  expect_same_run(whole, sparse);
  for (std::size_t k = 1; k < steps; ++k) {
    SCOPED_TRACE("killed after step " + std::to_string(k));
    const fs::path part = fresh_dir("every_part");
    {
      RunFolder f(part.string(), "optimise");
      std::size_t done = 0;
      f.after_step = [&](const std::string&) {
        if (++done >= k) throw Killed{};
      };
      RunOptions o = sparse_opts(part);
      o.folder = &f;
      EXPECT_THROW(run(opt, prob, o), Killed);
    }
    RunOptions o = sparse_opts(part);
    o.resume = fs::exists(part / "checkpoint/state.toml");
    run(opt, prob, o);
    expect_same_run(whole, part);
  }
  RunOptions bad = opts(fresh_dir("every_bad"), G);
  bad.checkpoint_every = 0;  // no generation rule: valid
  EXPECT_NO_THROW(validate(bad));
  bad.checkpoint_seconds = std::nan("");
  EXPECT_THROW(validate(bad), InputError);
  bad.checkpoint_seconds = -1;
  EXPECT_THROW(validate(bad), InputError);
}

TEST(Run, DefaultCadenceCheckpointsByTimeNotEveryGeneration) {
  // RunOptions' default: one checkpoint per second of wall time at most, the first and last
  // generation always. 60 toy generations take far less than a second.
  TradeOff prob;
  FewPoints opt;
  const fs::path dir = fresh_dir("default_cadence");
  std::size_t commits = 0;
  {
    RunFolder f(dir.string(), "optimise");
    f.after_step = [&](const std::string& step) {
      if (step == "write checkpoint/state.toml") ++commits;
    };
    RunOptions o = opts(dir, 60);
    o.checkpoint_seconds = RunOptions{}.checkpoint_seconds;
    o.checkpoint_every = RunOptions{}.checkpoint_every;
    o.folder = &f;
    run(opt, prob, o);
  }
  EXPECT_EQ(RunOptions{}.checkpoint_seconds, 1.0);
  EXPECT_EQ(RunOptions{}.checkpoint_every, 0u);
  EXPECT_GE(commits, 2u);   // the first and the last
  EXPECT_LT(commits, 61u);  // not every generation (each would have to take 1 s)
  const fs::path whole = fresh_dir("default_cadence_whole");
  run(opt, prob, opts(whole, 60));
  expect_same_run(whole, dir);
}

TEST(Run, CheckpointSecondsAddsCheckpointsBetweenTheEveryNOnes) {
  TradeOff prob;
  FewPoints opt;
  const fs::path dir = fresh_dir("seconds");
  std::size_t commits = 0;
  {
    RunFolder f(dir.string(), "optimise");
    f.after_step = [&](const std::string& step) {
      if (step == "write checkpoint/state.toml") ++commits;
    };
    RunOptions o = opts(dir, 6);
    o.folder = &f;
    o.checkpoint_every = 100;
    o.checkpoint_seconds = 1e-9;  // every generation takes longer than that
    run(opt, prob, o);
  }
  EXPECT_EQ(commits, 7u);
  const fs::path whole = fresh_dir("seconds_whole");
  run(opt, prob, opts(whole, 6));
  expect_same_run(whole, dir);
}

TEST(Run, TheEvaluationCacheChangesNoOutputAndCountsItsHits) {
  const Ga ga{GaOptions{}};  // the thesis GA: elites copied, mutation 1/n (often changes nothing)
  CountedSphere with, without;
  const fs::path on = fresh_dir("cache_on"), off = fresh_dir("cache_off");
  const RunResult r_on = run(ga, with, opts(on, 30), 2);
  RunOptions o = opts(off, 30);
  o.cache = false;
  const RunResult r_off = run(ga, without, o, 2);
  expect_same_run(on, off);
  EXPECT_EQ(r_on.evaluations, r_off.evaluations);
  EXPECT_EQ(r_on.session_evaluations, r_on.evaluations);
  EXPECT_GT(r_on.cache_hits, 0u);
  EXPECT_EQ(r_off.cache_hits, 0u);
  EXPECT_EQ(with.calls.load(), r_on.evaluations - r_on.cache_hits);
  EXPECT_EQ(without.calls.load(), r_off.evaluations);

  // Stopped at generation 12 and resumed (the cache starts empty): still the same run, and the
  // session's figures are the session's.
  CountedSphere resumed_problem;
  const fs::path resumed = fresh_dir("cache_resumed");
  const RunResult first = run(ga, resumed_problem, opts(resumed, 12), 1);
  o = opts(resumed, 30);
  o.resume = true;
  resumed_problem.calls = 0;
  const RunResult second = run(ga, resumed_problem, o, 1);
  expect_same_run(on, resumed);
  EXPECT_EQ(second.evaluations, r_on.evaluations);
  EXPECT_EQ(second.session_evaluations, r_on.evaluations - first.evaluations);
  EXPECT_EQ(resumed_problem.calls.load(), second.session_evaluations - second.cache_hits);
}

}  // namespace
}  // namespace gaitlab
