#pragma once
// One optimisation job end to end, as `gaitlab optimise` runs it: problem and optimiser by name,
// the run's constraints (core/constrained_problem.hpp), the driver (driver/run) with checkpoints
// into DIR, and, for problems with point files (Problem::point_file: the gaits' walk parameters),
// DIR/best.toml and, for a multi-objective run, DIR/front/<row>.toml for every row of front.csv
// (row 0 = its first data row), each loadable by `gaitlab walk --params`. The thesis table and the
// experiment runner run their jobs here too.
//
// "Best" is the run's own criterion (Criterion below): a single-objective run (ga; nlopt; nsga2 or
// random on one objective) ranks by its objective or weighted sum among the points that meet
// every constraint, best.toml is that point, and no best exists when none meets them. A
// multi-objective run (nsga2 / random on several objectives) has a front, not a best: best.toml is
// front.csv's first row (the feasible non-dominated point best in the first objective), and its
// header says so.
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "benchmarks/catalogue.hpp"
#include "driver/run.hpp"
#include "optimisers/registry.hpp"

namespace gaitlab {

struct OptimiseJob {
  std::string optimiser = "ga";        // registry name
  std::string problem = "gait-basic";  // catalogue name; with problem_object, that one's name
  // default null: the catalogue's `problem`; else this problem object (a user's, e.g. from
  // Python), run like any catalogue problem and named `problem` in the stored configuration.
  std::shared_ptr<const Problem> problem_object;
  ProblemConfig problem_config;
  OptimiserConfig optimiser_config;
  // "NAME<=VALUE" / "NAME>=VALUE" on an objective or a metric (core/constrained_problem.hpp).
  std::vector<std::string> constraints;
  // Budgets (may be raised on resume): 0 and 0 = 10 generations; evaluations alone = no
  // generation limit; both = whichever comes first. The budget is never overrun (driver/run.hpp).
  std::size_t generations = 0;
  std::size_t evaluations = 0;
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0 = all cores; results never depend on it
  std::string start;     // optional start point: a point file (.toml) or a front .csv (first row)
  std::string out;       // run folder
  bool resume = false;
  bool quiet = false;
  bool cache = true;                 // RunOptions::cache: outputs are byte-identical either way
  std::size_t checkpoint_every = 0;  // RunOptions::checkpoint_every (0: no generation rule)
  double checkpoint_seconds = 1.0;   // RunOptions::checkpoint_seconds
  double progress_interval_s = 1.0;  // RunOptions::progress_interval_s
  // default empty: passed to RunOptions::on_generation (see driver/run.hpp).
  std::function<void(std::size_t, std::size_t, const Population&)> on_generation;
};

// Every field of `job` that shapes its result, as (name, value) text, in a fixed order: the
// stored run configuration is exactly these plus the problem's own settings, so a resume that
// changes any of them is refused. Budgets, threads, out, resume, quiet and the callback are left
// out on purpose (they do not change the result, or may be raised on resume).
std::vector<std::pair<std::string, std::string>> job_fields(const OptimiseJob& job);

// How a run ranks its points.
struct Criterion {
  enum class Kind { objective, weighted_sum, front } kind = Kind::objective;
  std::size_t objective = 0;    // Kind::objective
  std::vector<double> weights;  // Kind::weighted_sum, over the minimised objectives
  // "speed (maximised, m/s)", "weighted sum 1*speed + 0.5*gyro (minimised; maximised objectives
  // negated)", "Pareto front of 3 objectives".
  std::string describe(const Problem& problem) const;
};
Criterion criterion_of(const OptimiseJob& job, const Problem& problem);
// The criterion's value of an evaluation, in its own sense and unit (an objective raw; a weighted
// sum over the minimised objectives). Meaningless for Kind::front.
double criterion_value(const Criterion& c, const Problem& problem, const Evaluation& e);

struct OptimiseOutcome {
  std::unique_ptr<Problem> problem;  // the problem as the run saw it (constraints included)
  Criterion criterion;
  RunResult run;
  std::size_t best = 0;        // index in run.population of the best (see the header comment)
  bool has_best = false;       // false: no point meets the constraints (or none is feasible)
  double best_value = 0.0;     // criterion_value of the best; for a front, its first objective
  std::size_t front_size = 0;  // rows of front.csv that meet every constraint
  // "best speed 0.109 m/s", "front of 12 feasible non-dominated points (best speed 0.2 m/s)",
  // "no point meets the constraints (least violation 0.01)": the closing line's words.
  std::string best_text;
  // A multi-objective run's hypervolume (NaN otherwise, or when the front is empty) and the
  // words naming its reference point.
  double hypervolume = std::numeric_limits<double>::quiet_NaN();
  std::string reference;
  std::string start_source;  // where the start point came from ("row 1 of N ..."); empty: none
};

// The run's full configuration as TOML (job_fields, the objectives, the problem's settings).
std::string job_config(const OptimiseJob& job, const Problem& problem);
// The problem `job` runs: the catalogue's, wrapped in its constraints when it has any.
std::unique_ptr<Problem> job_problem(const OptimiseJob& job);
// Under MPI run_job's batches go to the worker ranks (core/mpi.hpp), which build the problem
// from this descriptor: the fields of `job` that shape `problem` and its settings, as TOML.
std::string job_descriptor(const OptimiseJob& job, const Problem& problem);
// The problem a job_descriptor names, built as job_problem builds it; std::runtime_error when
// the problem built here does not give back the same descriptor (another space file, say).
std::unique_ptr<Problem> descriptor_problem(const std::string& descriptor);
OptimiseOutcome run_job(const OptimiseJob& job);
// The start point a file gives for `problem` (see OptimiseJob::start); `source`, when given,
// says which of how many rows of the file it is (or the .toml path).
Vector start_point(const Problem& problem, const std::string& path, std::string* source = nullptr);

}  // namespace gaitlab
