#pragma once
// Batch evaluation: the one place that knows about threads and MPI ranks (core/mpi.hpp, kept out
// of this header). Results are written by index, so the output never depends on the thread or
// rank count or on scheduling.
//
// Per-run evaluation cache (off by default; driver/run.cpp turns it on for one run): while on,
// a point of a batch that is bitwise equal to one evaluated earlier with the cache on (in an
// earlier batch or earlier in the same batch) is answered with that Evaluation instead of being
// evaluated again, for problems whose Problem::deterministic() holds. Such a problem would have
// returned the same Evaluation, so no output changes; only fewer rollouts run. count() still
// counts every evaluation requested (a budget is the optimiser's requests), cache_hits() those
// answered from the cache, so simulated = count() - cache_hits() over the cache's life.
#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

class Evaluator {
 public:
  // threads == 0 means all hardware threads (on an MPI worker: the CPUs that rank may use).
  explicit Evaluator(unsigned threads = 0);
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;
  unsigned threads() const { return threads_; }
  // Evaluate a batch in parallel; a problem that throws marks that point infeasible with the
  // exception's message as the reason, and the batch goes on. A Problem::batched() problem gets
  // the points to evaluate (the cache's misses) in one evaluate_batch call on this thread; what
  // it throws propagates.
  std::vector<Evaluation> evaluate(const Problem& problem, const std::vector<Vector>& batch) const;
  // Total number of single evaluations requested through this evaluator (cache hits included).
  std::size_t count() const { return count_.load(); }
  void set_count(std::size_t n) { count_.store(n); }
  // Budget: total evaluations allowed (0 = no limit). An optimiser sizes each batch to
  // remaining(); a batch larger than that is an InputError (it names the budget), never an
  // overrun.
  void set_limit(std::size_t total) { limit_ = total; }
  std::size_t limit() const { return limit_; }
  // Evaluations still allowed; SIZE_MAX when there is no limit.
  std::size_t remaining() const;

  // Turns the cache (header comment) on or off; either way it is emptied and cache_hits() reset.
  // While on, it serves one problem object: a batch of another is a std::logic_error. It holds
  // at most cache_capacity entries and is emptied when a batch would overflow it.
  void set_cache(bool on);
  bool cache() const { return cache_on_; }
  // Evaluations answered from the cache since the last set_cache.
  std::size_t cache_hits() const { return hits_; }
  static constexpr std::size_t cache_capacity = std::size_t{1} << 14;

  // Under MPI (core/mpi.hpp), batches of `problem` run on the worker ranks, each of which builds
  // it from `descriptor` (with `threads` threads per rank, as given to the constructor); the
  // cache and the count stay here. Without workers, or for any other problem, batches run on
  // this process's threads. nullptr clears it.
  void set_remote(const Problem* problem, std::string descriptor);

 private:
  struct Cache;
  unsigned threads_;
  unsigned requested_threads_;
  const Problem* remote_ = nullptr;
  std::string descriptor_;
  mutable std::atomic<std::size_t> count_{0};
  std::size_t limit_ = 0;
  bool cache_on_ = false;
  mutable std::size_t hits_ = 0;
  std::unique_ptr<Cache> cache_;
};

// Whole tasks side by side, for callers with independent jobs (gaitlab table's optimisation
// runs): task(0) .. task(n - 1) on min(threads, n) threads (0: all hardware threads), each task
// on one thread, started in index order. Once a task has thrown, no further task starts; the
// exception of the lowest-numbered task that threw is rethrown after the running ones end.
// Every task numbered below it has run, so the caller sees the exception a loop in index order
// would have met first, whatever the scheduling. threads <= 1 is that loop, on this thread.
void run_concurrently(std::size_t n, unsigned threads,
                      const std::function<void(std::size_t)>& task);

}  // namespace gaitlab
