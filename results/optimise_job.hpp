#pragma once
// One optimisation job end to end, as `gaitlab optimise` runs it: problem and optimiser by name,
// the driver (results/run) with checkpoints into DIR, and for gait problems DIR/best.toml, loadable
// by `gaitlab walk --params`. The thesis table and the experiment runner run their jobs here too.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "benchmarks/catalogue.hpp"
#include "optimisers/registry.hpp"
#include "results/run.hpp"

namespace gaitlab {

struct OptimiseJob {
  std::string optimiser = "ga";        // registry name
  std::string problem = "gait-basic";  // catalogue name
  ProblemConfig problem_config;
  OptimiserConfig optimiser_config;
  std::size_t generations = 10;  // may be raised on resume
  std::size_t evaluations = 0;   // budget; 0 = generations only
  std::uint64_t seed = 1;
  unsigned threads = 0;  // 0 = all cores; results never depend on it
  std::string start;     // optional start point: walk params .toml or a front .csv
  std::string out;       // run folder
  bool resume = false;
  bool quiet = false;
  // default empty: passed to RunOptions::on_generation (see results/run.hpp).
  std::function<void(std::size_t, std::size_t, const Population&)> on_generation;
};

struct OptimiseOutcome {
  std::unique_ptr<Problem> problem;
  RunResult run;
  std::size_t best = 0;  // index in run.population of the best feasible point
  bool has_best = false;
  double best_fitness = 0;   // its "fitness" metric, else its first objective
  std::string start_source;  // where the start point came from ("row 1 of N ..."); empty: none
};

// The run's full configuration as TOML (everything that shapes the result, never the thread
// count or the generation/evaluation budget, which a resume may change).
std::string job_config(const OptimiseJob& job, const Problem& problem);
OptimiseOutcome run_job(const OptimiseJob& job);
// The start point a file gives for `problem` (see OptimiseJob::start); `source`, when given,
// says which of how many rows of the file it is (or the .toml path).
Vector start_point(const Problem& problem, const std::string& path, std::string* source = nullptr);

}  // namespace gaitlab
