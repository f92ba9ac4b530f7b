#pragma once
// `gaitlab table`, stage 3 (analyse): the table's rows and summaries from its finished runs, as
// values. Pure: no rollouts and no files, so each piece is testable on made-up populations.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "driver/optimise_job.hpp"
#include "studies/thesis_table.hpp"

namespace gaitlab {

// The seed of the table's bootstrap resampling: fixed, so a table is the same bytes every time.
inline constexpr std::uint64_t kTableBootstrapSeed = 20261221;

// Where GaitProblem::metric_names() keeps each figure the table reads, found by name once.
struct GaitMetrics {
  std::size_t forward, lateral, rotation, gyro, speed, fitness, slip, support, unreachable,
      leg_contacts, sector;
  // std::logic_error naming a metric the problem lacks.
  explicit GaitMetrics(const Problem& gait_problem);
};

// A row from one walk's metrics (quartiles collapsed onto the value; flags from its figures).
TableRow row_from(const std::string& outcome, const Vector& metrics, const GaitMetrics& m);

// The row of run `chosen` of `runs` (its best point), with fitness and speed quartiles over the
// runs `over`; seeds are counted from `first_seed`.
TableRow seed_row(const std::string& outcome, const std::vector<OptimiseOutcome>& runs,
                  const std::vector<std::size_t>& over, std::size_t chosen, std::size_t first_seed,
                  const GaitMetrics& m);

// One point of an NSGA-II front in the table's figures (speed, |lateral|, rotation, gyro).
struct FrontPoint {
  std::size_t seed = 0;
  Vector figures;
  double fitness = 0, slip_ratio = 0;
};

// Everything the table says about one gait but its preset row and its walk checks.
struct GaitAnalysis {
  TableRow trained;              // the GA run with the median best fitness
  std::size_t trained_seed = 0;  // its seed: params/trained_<gait>.toml is its best.toml
  // best_trained_<gait>: the GA run with the highest best fitness, as the thesis reported one
  // chosen run (thesis.md lines 613-617), so that run is compared like with like.
  TableRow best;
  std::size_t best_seed = 0;
  ParetoSummary pareto;
  std::vector<FrontPoint> front;  // every seed's front, for nsga2_<gait>_front.csv
  TableRow honest;                // honest_<gait>; seed 0 when no seed found an honest walk
  HonestSummary honest_summary;   // without its speed ladder (a rollout stage's)
  std::size_t evaluations = 0;    // rollouts of the gait's GA, NSGA-II and honest runs
};

// An honest row (or a robust one: honest over both engines) and its summary from its runs, in
// seed order from `first_seed`: the fastest walk over the seeds that met every constraint.
struct HonestAnalysis {
  TableRow row;  // seed 0 when no seed found an honest walk
  HonestSummary summary;
  std::size_t evaluations = 0;
};
HonestAnalysis analyse_honest(const std::string& outcome, const std::string& gait,
                              const std::vector<OptimiseOutcome>& honest, const TableRow& untrained,
                              const std::vector<std::string>& constraints, std::size_t first_seed);

// `ga`, `nsga2` and `honest` (empty without honest rows) hold the gait's runs in seed order from
// `first_seed`; `untrained` is its preset row; `constraints` the honest runs'. std::runtime_error
// when a GA run found no feasible walk.
GaitAnalysis analyse_gait(const std::string& gait, const std::vector<OptimiseOutcome>& ga,
                          const std::vector<OptimiseOutcome>& nsga2,
                          const std::vector<OptimiseOutcome>& honest, const TableRow& untrained,
                          const std::vector<std::string>& constraints, std::size_t first_seed);

}  // namespace gaitlab
