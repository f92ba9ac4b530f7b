#pragma once
// `gaitlab table`: the thesis's results table reproduced (four outcomes: the basic and tripod
// walks with their defaults and trained by the thesis's GA) and taken further on the same rollout
// budget: NSGA-II on (speed, lateral, rotation, gyro), a BOBYQA refinement of the GA best, and
// the physical-honesty figures (slip, support, leg contacts, sector) for every row, and honestly
// trained rows: speed under constraints that forbid winning by sliding, rolling or legs
// leaving their sectors (issue 12), with the speed ladder that shows which constraint binds.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/physics.hpp"

namespace gaitlab {

struct TableOptions {
  std::string out;   // table.md, table.csv, params/, front.png go here (`--out results/thesis`: the
                     // committed table)
  std::string work;  // run folders; empty: a temporary folder, removed after
  std::size_t seeds = 5;         // training seeds per gait; the median is shown
  std::size_t first_seed = 1;    // seeds first_seed .. first_seed + seeds - 1 (held-out checks)
  std::size_t generations = 20;  // GA generations (population 10, 40% elites)
  unsigned threads = 0;          // 0: all cores; the figures never depend on it
  std::size_t refine_evaluations = 40;  // BOBYQA budget for refining the trained GA best
  // Honest rows: NSGA-II maximising speed under honest_constraints(), population x (1 +
  // generations) rollouts per seed, the same seeds.
  bool honest = true;
  std::size_t honest_population = 40;
  std::size_t honest_generations = 30;
  // Robust rows (robust_<gait>, with honest): the honest runs again, every point scored on both
  // engines by the worse (GaitProblem's engines), so the walk does not win by one simulator's
  // quirks. Only when this build has both engines.
  bool robust = true;
  // The physics every rollout of the table runs on (sub-steps, servo, stiffness, solver); the
  // servo-stiffness sensitivity runs the table with kp x0.5 and x2 (robots/steve/README.md).
  PhysicsOptions physics;
  // default 0 / 0 (no shard): run only the shard_index-th (1-based) of shard_count slices of the
  // optimisation jobs (studies/batch.hpp in_shard) into `work` (required), and write nothing to
  // `out` (not required); a run without a shard over the same `work` then writes the table,
  // resuming every finished job at no cost.
  std::size_t shard_index = 0, shard_count = 0;
  bool plot = true;  // run tools/plot_front.py for front.png
  bool quiet = false;
  bool valid(std::string* why) const;
};

struct TableRow {
  std::string outcome;  // basic, trained_basic, tripod, trained_tripod, honest_basic, honest_tripod
  double fitness = 0, forward_m = 0, lateral_m = 0, rotation_deg = 0, gyro_deg = 0, speed_mps = 0,
         slip_ratio = 0, support_ratio = 0;
  double unreachable_updates = 0;
  double leg_contact_steps = 0, max_sector_deg = 0;  // leg honesty (robots/steve/README.md)
  double fitness_q1 = 0, fitness_q3 = 0, speed_q1 = 0, speed_q3 = 0;  // over seeds
  // Trained (median-seed) rows: the 95% percentile bootstrap interval of the median speed over
  // the seeds (analysis/stats.hpp, 10,000 resamples); NaN for rows that are not a median.
  double speed_ci_lo = std::numeric_limits<double>::quiet_NaN();
  double speed_ci_hi = std::numeric_limits<double>::quiet_NaN();
  std::size_t evaluations = 0;     // rollouts behind the row (per seed for trained rows)
  std::size_t seed = 0;            // the run shown (median fitness); 0 for untrained rows
  bool slides = false;             // slip_ratio > 0.1: the walk wins by sliding, flagged
  bool left_sector = false;        // max_sector_deg > 22.5: a hip yaw left its sector, flagged
  std::size_t feasible_seeds = 0;  // honest rows: seeds that found a walk meeting every constraint
  // The physics cross-check of the row's walk (robots/steve/convergence.hpp): the walk at the
  // table's physics step and at 2x and 4x finer ones; each figure's change from the finest,
  // and servo torque reversals at the table's step (chatter: over 100 is flagged). A row whose
  // speed, lateral, slip, rotation, gyro or sector moves by more than its tolerance is flagged
  // ⚠ not converged: part of it was made by the integrator.
  long torque_reversals = 0;
  bool chatters = false;
  bool converged = false;
  std::string worst;  // the figure furthest outside its tolerance, "" when converged
  double speed_fine = 0, lateral_fine = 0, rotation_fine = 0, gyro_fine = 0, slip_fine = 0,
         sector_fine = 0;  // at 4x the table's sub-steps
  int substeps_fine = 0;
  // The cross-engine check of the row's walk (studies/engine_transfer.hpp): the same walk on
  // the other engine, its figures there, the transfer ratio (speed there / speed here) and the
  // honest rows' constraints it breaks there. other_engine "" (and NaN figures) when this build
  // has only one engine.
  std::string other_engine;
  double speed_other = std::numeric_limits<double>::quiet_NaN();
  double rotation_other = std::numeric_limits<double>::quiet_NaN();
  double gyro_other = std::numeric_limits<double>::quiet_NaN();
  double slip_other = std::numeric_limits<double>::quiet_NaN();
  double transfer = std::numeric_limits<double>::quiet_NaN();
  // The walk re-run on the table's engine for that check: speed_mps again for a single-engine
  // row; for a robust row (whose figures are the worse engine's), its speed on this engine.
  double speed_own = std::numeric_limits<double>::quiet_NaN();
  std::string broken_other;      // "; "-joined, "" when none
  bool engine_specific = false;  // |transfer - 1| > 0.25 or a constraint breaks there
};

// What one honest row aims at and what stops it.
struct HonestSummary {
  std::string gait;
  std::vector<std::string> constraints;  // the run's, as "NAME<=VALUE"
  double untrained_speed = 0;            // the preset walk's speed, m/s
  double target_factor = 0;              // issue 12: 2x basic, 3x tripod
  double speed_mps = 0;                  // the honest row's speed: the fastest over the seeds
  std::vector<double> seed_speeds;       // each seed's best honest speed (NaN: none found)
  // The honest walk re-run with its commanded speed raised: the speed it reached and the
  // constraints it then broke (with their values), which is the constraint that binds.
  struct Step {
    double commanded_mps = 0, achieved_mps = 0;
    std::vector<std::string> broken;  // "max_sector_deg 24.1 > 22.5"
  };
  std::vector<Step> ladder;
};

struct ParetoSummary {
  std::string gait;
  std::size_t evaluations = 0;       // per seed
  double hv_nsga2 = 0, hv_ga = 0;    // medians over seeds, same reference per seed
  std::size_t dominating_seeds = 0;  // seeds whose front dominates or equals the median GA row
  // Seeds whose front holds a point of eq. (19) fitness >= the median GA row's. Eq. (19) rises
  // with speed and falls with |lateral|, rotation and gyro, so a dominating point is also at
  // least as fit: this count bounds dominating_seeds from above.
  std::size_t fitter_seeds = 0;
  std::vector<double> knee;       // speed, lateral, rotation, gyro of the knee point
  std::vector<double> fastest;    // fastest point no worse in rotation and gyro ("" if none)
  std::vector<double> reference;  // minimised-space reference point of the median seed
  std::size_t front_size = 0;     // median seed's front size
};

struct TableResult {
  std::vector<TableRow> rows;
  std::vector<ParetoSummary> pareto;
  std::vector<HonestSummary> honest;
  double refine_gain = 0;  // BOBYQA fitness gain over the trained basic GA best
  double refine_start = 0;
  std::size_t refine_evaluations = 0;
  std::size_t evaluations = 0;   // rollouts in all
  double seconds = 0;            // wall time of this call
  std::size_t resumed_jobs = 0;  // jobs continued from a --work checkpoint
  double job_seconds = 0;        // the jobs' own wall time, summed over their sessions
  unsigned threads = 0;
};

// A row whose slip_ratio is over this is flagged ⚠ slides; one with more servo torque reversals
// than kChatterReversals over its 5 s, ⚠ chatters.
inline constexpr double kSlideLimit = 0.1;
inline constexpr long kChatterReversals = 100;

// The honest rows' constraints for `gait`: slip_ratio <= 0.2, no leg-leg contact, every hip yaw
// inside its sector (max_sector_deg <= 22.5), support_ratio >= 0.95, and rotation and gyro no
// worse than the thesis's trained row of the gait (data/reference/thesis_table.csv).
std::vector<std::string> honest_constraints(const std::string& gait);

// The pipeline: claim --out, plan the jobs (studies/table_plan.hpp), run them (studies/batch.hpp),
// analyse their outcomes (studies/table_analysis.hpp), check every row's walk (preset rows,
// speed ladders, convergence, the BOBYQA refinement), render (studies/table_report.hpp), write.
TableResult run_table(const TableOptions& options);

// An MPI worker's side of run_table: one optimisation job of the plan, named by its task text
// (kind "table"), into the shared work folder; the reply is batch_reply's.
std::string table_task(const std::string& task);

}  // namespace gaitlab
