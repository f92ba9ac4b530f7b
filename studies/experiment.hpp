#pragma once
// Experiments: the grid problem x optimiser x seed, each cell one resumable run_job folder (under
// mpirun, whole runs go to the worker ranks, each run on one rank; core/mpi.hpp)
//   DIR/runs/<problem>/<optimiser>/seed<k>/   (run k uses seed k, k = 1..seeds; ':' in a name
//                                             becomes '-' in its folder)
// followed by quality indicators per run and per generation and summary statistics (median,
// IQR, Wilcoxon rank-sum against a baseline optimiser). Files written into DIR:
//   experiment.toml  the grid configuration; a rerun with a different one is an InputError
//   runs.csv         one row per run: indicators of its final front, evaluations, seconds
//   history.csv      one row per run and generation: indicators against evaluations
//   summary.csv/.md  median, quartiles, best marked, rank-sum p-value, Holm-adjusted p, A12
//                    and a better/worse/equal marker per (problem, optimiser) against the
//                    baseline; Friedman average ranks across problems; warnings when the seed
//                    count cannot reach p < 0.05 or the optimisers' budgets differ
//   summary.tex      the per-problem tables in LaTeX
//   references.csv   the hypervolume reference point of each problem
// and per run, beside run_job's files, generations.csv: every generation's feasible
// non-dominated front in the indicator space (below), appended as the run goes, so history.csv
// is complete after a resume.
//
// Indicator space (every indicator works on minimised vectors): benchmarks, all their objectives
// (maximised ones negated). Gait problems, (-speed, |lateral|, rotation, gyro) taken from the
// rollout metrics, whatever objectives the optimiser saw, so ga (optimising fitness) and the
// multi-objective optimisers are measured alike.
//
// Optimiser objectives: multi-objective optimisers (nsga2, random) see every objective of a
// benchmark and speed, lateral, rotation, gyro of a gait. Single-objective ones (ga, nlopt:*)
// optimise objective 0 of a multi-objective benchmark (f1 for ZDT/DTLZ) and the thesis fitness
// of a gait; their final population is then measured in the full indicator space.
//
// Hypervolume reference: a benchmark's default_reference(); otherwise (gait, sum-of-values) the
// nadir of the union of all final fronts of that problem plus 10% of the union's range in each
// objective (0.1 max(1, |nadir|) where the range is 0), so it is fixed by the runs alone.
// Indicators that need a true front (igd, igd_plus, gd, convergence, spread) are NA without one;
// spread is defined for 2 objectives only.
#include <cstddef>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/physics.hpp"
#include "core/problem.hpp"
#include "optimisers/registry.hpp"

namespace gaitlab {

// A registry optimiser under a name of its own with its own settings, so that variants of one
// optimiser stand side by side in a grid (e.g. "nsga2-eta5" = nsga2 with eta_c=5, eta_m=5).
struct OptimiserVariant {
  std::string optimiser;       // registry name
  OptimiserSettings settings;  // canonical_settings() of it
};

// A problem of the user's (e.g. written in Python) that an experiment runs under a name of its
// own, with the constraints ("NAME<=V") it carries.
struct ExperimentProblem {
  std::shared_ptr<const Problem> problem;
  std::vector<std::string> constraints;
};

struct ExperimentOptions {
  // Catalogue names, or keys of problem_objects; >= 1, no repeats. "NAME:M" runs a scalable
  // benchmark (DTLZ, WFG, C-DTLZ) with M objectives ("dtlz2:5"); plain NAME takes its default.
  std::vector<std::string> problems;
  // default empty: a name of `problems` found here runs this object instead of the catalogue's
  // (such runs stay on rank 0 under mpirun: a worker could not rebuild them).
  std::map<std::string, ExperimentProblem> problem_objects;
  // Registry names or keys of `variants`; >= 1, no repeats.
  std::vector<std::string> optimisers;
  // default empty: named variants (each used in `optimisers`; a name must not be a registry
  // name, and may hold letters, digits and - _ . + only).
  std::map<std::string, OptimiserVariant> variants;
  // default empty: "NAME<=V" / "NAME>=V" on an objective or metric, for every run of every
  // problem (each problem must have NAME); fronts and indicators count feasible points only.
  std::vector<std::string> constraints;
  std::size_t seeds = 0;  // >= 1: runs use seeds 1..seeds
  // Budget per run, exactly one of the two > 0. evaluations: the driver's max_evaluations (a run
  // stops after the first generation reaching it); generations: evolve steps after generation 0.
  std::size_t evaluations = 0;
  std::size_t generations = 0;
  std::size_t population = 0;  // default 0: each optimiser's own default
  // default bullet: the physics engine of the gait problems' rollouts (no effect on the others).
  PhysicsOptions::Engine engine = PhysicsOptions::Engine::bullet;
  std::string baseline;  // default "": the first optimiser; else one of `optimisers`
  std::string preset;    // default "": none; "deb2002" adds the Deb et al. 2002 comparison
  std::size_t truth_points = 500;  // default 500 (Deb 2002): true-front sample size, >= 2
  // default 0 (all cores): threads for the grid's runs; with more runs to go than threads, the
  // runs go side by side, one thread each (a Python problem's grid: one run at a time, all
  // threads for its Evaluator). Results never depend on it.
  unsigned threads = 0;
  std::string out;  // experiment folder, created if absent; must not be empty
  // default 0 / 0 (no shard): run only the shard_index-th (1-based) of shard_count slices of the
  // grid (cells i with i % shard_count == shard_index - 1, grid order), for job arrays without
  // MPI. A shard writes its run folders and experiment.toml only; the summary files come from
  // a run without a shard over the same folder (merge). Shards may run at once: each holds a
  // shared lock on DIR/gaitlab.lock, a run without a shard an exclusive one.
  std::size_t shard_index = 0;
  std::size_t shard_count = 0;
  // default false: true writes the summary files from runs that are all complete, and refuses
  // (InputError naming the first missing run) to run any itself.
  bool merge = false;
  bool quiet = false;           // default false: true prints no progress
  std::ostream* log = nullptr;  // default nullptr: progress goes to std::cerr
};

// Throws InputError naming the violated field (unknown names list the valid ones).
void validate(const ExperimentOptions& options);

// "NAME=OPTIMISER:KEY=VALUE,KEY=VALUE" (or "NAME=OPTIMISER" for the defaults) as a variant;
// InputError starting with `what` when malformed or a setting is invalid.
std::pair<std::string, OptimiserVariant> parse_variant(const std::string& text,
                                                       const std::string& what);

// Deb, Pratap, Agarwal, Meyarivan 2002 (Tables II, III), real-coded NSGA-II: population 100,
// 250 generations, 10 runs on ZDT1-4, ZDT6 (SBX eta 20, PM eta 20, p_c 0.9, p_m 1/n are the
// nsga2 defaults), plus DTLZ2 for the hypervolume figure. `out` is left empty.
ExperimentOptions deb2002_options();

// The grid configuration as TOML text (everything but threads, baseline, out, quiet, log).
std::string experiment_config(const ExperimentOptions& options);

// Indicator values; NaN means not applicable (NA in the files).
struct Indicators {
  double hypervolume = 0;
  double igd = 0;
  double igd_plus = 0;
  double gd = 0;
  double convergence = 0;  // Deb 2002 Upsilon
  double spread = 0;       // Deb 2002 Delta
};
// Names in file-column order, and whether larger is better.
const std::vector<std::string>& indicator_names();
bool larger_is_better(const std::string& indicator);
double indicator_value(const Indicators& v, const std::string& indicator);

// `front` (minimised, non-dominated) against an optional true-front sample (empty: none).
Indicators compute_indicators(const std::vector<Vector>& front, const Vector& reference,
                              const std::vector<Vector>& truth);

struct RunRecord {
  std::string problem, optimiser;
  std::size_t seed = 0;
  std::size_t generations = 0;  // final generation number
  std::size_t evaluations = 0;
  std::size_t front_size = 0;
  Indicators indicators;
  double seconds = 0;     // wall time over all sessions [s]
  bool executed = false;  // run (fresh or resumed) by this call; false: found complete
};

struct ExperimentResult {
  std::vector<RunRecord> runs;  // grid order: problem, then optimiser, then seed
  std::size_t executed = 0;     // runs this call ran (fresh or resumed)
  std::size_t resumed = 0;      // of which continued from a checkpoint
  std::size_t skipped = 0;      // runs already complete, not run again
  std::size_t shard_runs = 0;   // a shard: the runs of its slice (runs stays empty)
  // Runs this call ran, by the MPI rank that ran them (index 0: this process; without mpirun
  // the one entry is `executed`); empty when none ran.
  std::vector<std::size_t> runs_by_rank;
  std::map<std::string, Vector> references;  // hypervolume reference per problem
  std::vector<std::string> files;            // files written into out
};

// Runs (or resumes) the grid into options.out and writes the files above (a shard: its slice of
// the runs and experiment.toml only).
ExperimentResult run_experiment(const ExperimentOptions& options);

// Under mpirun, run_experiment hands whole runs to the worker ranks; this is a worker's side:
// one run of the grid named by the task text (into its folder, with its generations.csv), and
// the reply rank 0 reads.
std::string experiment_task(const std::string& task);

}  // namespace gaitlab
