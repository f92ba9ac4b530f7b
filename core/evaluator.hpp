#pragma once
// Batch evaluation: the one place that knows about threads (a later MPI backend goes here too).
// Results are written by index, so the output never depends on the thread count or scheduling.
#include <atomic>
#include <cstddef>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

class Evaluator {
 public:
  // threads == 0 means all hardware threads.
  explicit Evaluator(unsigned threads = 0);
  unsigned threads() const { return threads_; }
  // Evaluate a batch in parallel; a problem that throws marks that point infeasible with the
  // exception's message as the reason, and the batch goes on.
  std::vector<Evaluation> evaluate(const Problem& problem, const std::vector<Vector>& batch) const;
  // Total number of single evaluations done through this evaluator.
  std::size_t count() const { return count_.load(); }
  void set_count(std::size_t n) { count_.store(n); }
  // Budget: total evaluations allowed (0 = no limit). An optimiser sizes each batch to
  // remaining(); a batch larger than that is an InputError (it names the budget), never an
  // overrun.
  void set_limit(std::size_t total) { limit_ = total; }
  std::size_t limit() const { return limit_; }
  // Evaluations still allowed; SIZE_MAX when there is no limit.
  std::size_t remaining() const;

 private:
  unsigned threads_;
  mutable std::atomic<std::size_t> count_{0};
  std::size_t limit_ = 0;
};

}  // namespace gaitlab
