#pragma once
// The studies' one batch runner: independent runs (the table's optimisation jobs and walk
// checks, the experiment's grid cells) side by side on threads, or as whole runs on MPI worker
// ranks, with one progress line that counts the runs under way by their done fraction. A run's
// files and figures never depend on its thread count (core/evaluator.hpp), so a batch gives the
// same results however it is scheduled. Shards (a job array without MPI) are the caller's slice
// of its item list: in_shard below is the rule both studies use.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace gaitlab {

struct BatchItem {
  std::string what;             // progress text, e.g. "nsga2 gait-basic seed 3"
  std::size_t generations = 0;  // the run's budget, for its done fraction (0: no such budget)
  std::size_t evaluations = 0;  // (both 0: the fraction stays 0 until the run ends)
  // Under mpirun: the text a worker runs this item from (study_task in studies/study_task.hpp);
  // empty: the item runs on rank 0 (a Python problem, a walk check), one at a time.
  std::string task;
};

// What a finished run reports.
struct BatchDone {
  std::size_t evaluations = 0;
  bool resumed = false;  // continued from a checkpoint
  std::string summary;   // appended to its progress line ("" : none)
  std::size_t rank = 0;  // the MPI rank that ran it (0: this process)
};

struct BatchOptions {
  unsigned threads = 0;      // 0: every core; split between the runs going side by side
  bool side_by_side = true;  // false: one run at a time with every thread (a Python problem)
  std::string label = "run";
  bool quiet = false;
  std::ostream* log = nullptr;  // progress; nullptr: std::cerr
};

// Reported by a run after each of its generations: the generation and the run's evaluations.
using InRun = std::function<void(std::size_t generation, std::size_t evaluations)>;
// Runs item k on `threads` threads (0: the evaluator's default), reporting through `in_run`.
// Called on rank 0 only, from up to min(threads, items) threads at once.
using BatchFn = std::function<BatchDone(std::size_t k, unsigned threads, const InRun& in_run)>;

// Runs every item, once each, and returns their reports in item order. Without MPI (or with
// items that have no task): min(threads, items) at a time, threads / that many each. Under
// mpirun with every item holding a task: one item per free worker rank (mpi::run_tasks), each
// reply read by parse_batch_reply. `done(k, report)` is called as each item ends (serialised).
// The first exception of a run is rethrown after the running ones end (run_concurrently's rule).
std::vector<BatchDone> run_batch(
    const std::vector<BatchItem>& items, const BatchOptions& options, const BatchFn& run,
    const std::function<void(std::size_t, const BatchDone&)>& done = {});

// A worker's reply for a finished item, and its reading on rank 0 (TOML: resumed, evaluations,
// summary, and the rank of the process that wrote it).
std::string batch_reply(const BatchDone& done);
BatchDone parse_batch_reply(const std::string& reply);

// The shard rule of every study: item i of a list belongs to shard `index` (1-based) of `count`
// when i % count == index - 1, so each slice mixes the list's kinds; count 0: no shards, all.
bool in_shard(std::size_t i, std::size_t index, std::size_t count);

}  // namespace gaitlab
