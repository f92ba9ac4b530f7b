#pragma once
// The optimisation driver shared by every optimiser: budget, checkpoints, history, progress and
// resume, so each optimiser only implements initialise/evolve/done (optimisers/optimiser.hpp).
//
// Out-dir layout (driver/run_files.hpp has the formats):
//   gaitlab.lock               held (flock) for the run's life: a second run on the folder is an
//                              InputError naming the holder's pid (driver/run_folder.hpp);
//                              removed when the run ends well, kept by a killed or failed one
//   checkpoint/population.csv  the last complete generation
//   checkpoint/state.toml      generation, evaluations, RNG state, population hash, config_text,
//                              checksums of history.csv's columns and of each of its own fields
//   history.csv                one row per generation, 0 = the initial population
//   front.csv                  written at the end
// Every write replaces a file atomically through a temporary of a name unique to the writer
// (NAME.tmp.<pid>.<n>). After every checkpointed generation (RunOptions::checkpoint_every,
// checkpoint_seconds: by default one per second; generation 0 and the last are always checkpointed;
// resume continues from the last checkpoint, so the final files do not depend on the cadence) the
// files are written in the order history.csv, checkpoint/population.pending.csv, state.toml (the
// commit point), then the pending file is renamed over population.csv. A kill -9 at any instant
// leaves one of:
//   - no state.toml: only files this command writes before its first commit (history.csv, the
//     pending file, temporaries) in a folder whose lock file names optimise. A fresh run accepts
//     that folder, removes those files and starts again; --resume says it holds no run.
//   - a state.toml whose population is on disk (as population.csv, or as the pending file when
//     the kill fell between the last two steps; resume finishes that rename) and a history with
//     at least its rows (later rows are dropped): --resume continues it.
// Temporaries a kill leaves are removed by the next run that claims the folder. A state.toml that
// cannot be written (a full disk) fails the run and removes the pending file: nothing committed.
//
// Fresh run: the folder must be absent, empty, or the leftovers above; anything else (a finished
// run, a best.toml, another command's files, a user's file) is an InputError naming the folder
// and what it holds, and nothing in it is touched.
//
// Resume: the checkpoint is checked completely before anything is written: every state.toml
// field against its checksum, population.csv against population_hash, history.csv's rows up to
// the checkpoint against their column checksums, and the population's values against the
// problem (genes finite, within bounds, whole for integer genes; violation finite >= 0; feasible
// individuals with finite objectives). A corrupt, truncated or mismatched checkpoint is an
// InputError naming the file and the field, and leaves the folder untouched. A resumed run ends
// byte-identical (population.csv, front.csv, history.csv but for elapsed_s) to an uninterrupted
// one.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "core/evaluator.hpp"
#include "core/problem.hpp"
#include "optimisers/optimiser.hpp"

namespace gaitlab {

class RunFolder;

struct RunOptions {
  // default 100: generations to run (evolve calls after the initial population, generation 0);
  // 0 = no generation limit (then max_evaluations must be > 0). May be raised on resume, so it
  // must NOT appear in config_text.
  std::size_t generations = 100;
  // default 0 (unlimited): total evaluations, never exceeded. The driver sets it as the
  // Evaluator's limit; optimisers size each batch to Evaluator::remaining(), so the generation
  // that reaches the budget is truncated to what is left and the run ends at exactly this count
  // (an initial population larger than the budget is an InputError). Whichever of generations and
  // max_evaluations comes first stops the run (RunResult::stop says which). Like generations, a
  // budget: keep it out of config_text if it may be raised.
  std::size_t max_evaluations = 0;
  std::uint64_t seed = 1;  // default 1: seeds the run's Rng; checked against the checkpoint
  std::string out_dir;     // default empty (invalid): the run's folder, created if absent
  bool resume = false;     // default false: true continues the checkpoint in out_dir
  // default empty: the run's full configuration as TOML text (problem, optimiser options, ...
  // but NOT generations / max_evaluations). Stored in state.toml; on resume it must be equal.
  std::string config_text;
  bool quiet = false;           // default false: true prints no progress lines
  std::ostream* log = nullptr;  // default nullptr: progress lines go to std::cerr
  // default 1 s: at most one progress line per this many seconds (a redrawn terminal line: per
  // 0.1 s), the first and last generation always; 0: a line per generation.
  double progress_interval_s = 1.0;
  // default empty: text for the progress line (e.g. hypervolume); empty gives the best first
  // objective and the feasible count.
  std::function<std::string(const Population&)> summary;
  // default empty: called with (generation, total evaluations, population) after each
  // generation (generation 0 included), after its checkpoint is committed when it has one. On
  // resume it is first called for the checkpoint's generation, so a consumer that keeps its own
  // per-generation file can rebuild the row a kill may have cost it (rows for that generation and
  // later are stale).
  std::function<void(std::size_t, std::size_t, const Population&)> on_generation;
  // default nullptr: the driver opens and locks out_dir itself (driver/run_folder.hpp). A caller
  // that writes more into the folder after the run (run_job's best.toml) opens it first and
  // passes it here, so one lock covers every write; its dir() must be out_dir.
  RunFolder* folder = nullptr;
  // default true: the Evaluator's per-run cache (core/evaluator.hpp) answers points the run has
  // already evaluated, for a deterministic problem; every output is byte-identical either way,
  // so it is not part of config_text. It starts empty on resume.
  bool cache = true;
  // When a generation is checkpointed (history.csv and checkpoint/): when checkpoint_every
  // generations (0: no such rule) or checkpoint_seconds of wall time have passed since the last
  // checkpoint, whichever comes first; the first and the last generation always. Both bound the
  // work a kill loses, which --resume runs again to the same result, so neither is part of
  // config_text. The default, 1 s and no generation rule, checkpoints every generation of a gait
  // run (one takes seconds) and keeps a 0.2 ms benchmark generation from paying a ~2 ms
  // checkpoint each time (issue 14); checkpoint_seconds = 0 checkpoints every generation.
  std::size_t checkpoint_every = 0;
  double checkpoint_seconds = 1.0;  // s, >= 0; infinity: no time rule
};

// Throws InputError naming the violated field.
void validate(const RunOptions& options);

enum class StopReason {
  generations,  // the generation limit was reached
  evaluations,  // the evaluation budget was spent
  optimiser,    // the optimiser's own rule (Optimiser::done: converged, target reached)
};
// "generation limit", "evaluation budget", "optimiser's own stopping rule".
const char* describe(StopReason reason);

struct RunResult {
  Population population;        // the final population
  std::size_t generations = 0;  // generation number of `population` (0 = initial)
  std::size_t evaluations = 0;  // total evaluations requested, over all sessions (the budget's)
  // Of this session's evaluations, those answered from the per-run cache (RunOptions::cache), so
  // this session simulated (evaluations - evaluations at its start) - cache_hits.
  std::size_t cache_hits = 0;
  std::size_t session_evaluations = 0;  // evaluations requested in this call
  double elapsed_s = 0.0;               // wall time, summed over all sessions [s]
  double session_s = 0.0;               // wall time of this call [s]
  bool optimiser_done = false;          // the optimiser's done() held for the final population
  bool budget_reached = false;          // max_evaluations was reached
  StopReason stop = StopReason::generations;  // what ended the run (first that held, in the
                                              // order optimiser, evaluations, generations)
  bool resumed = false;                       // continued from a checkpoint
};

// Runs (or resumes) an optimisation into options.out_dir. The driver owns `evaluator`'s count:
// it is set to 0 on a fresh run and to the checkpoint's count on resume, so an optimiser that
// reads it behaves the same either way; its cache is on (RunOptions::cache) for the call only.
// `start` is passed to Optimiser::initialise (fresh runs).
// A fresh run into a folder that already holds a run is an InputError (nothing is overwritten).
RunResult run_optimisation(const Optimiser& optimiser, const Problem& problem, Evaluator& evaluator,
                           const RunOptions& options, const Vector& start = {});

// First line where two texts differ, for readable configuration-mismatch messages:
// "line 3: 'seed = 1' <label_a>, 'seed = 2' <label_b>".
std::string first_difference(const std::string& a, const std::string& b, const std::string& label_a,
                             const std::string& label_b);

}  // namespace gaitlab
