#include "core/evaluator.hpp"

#include <algorithm>
#include <exception>
#include <limits>
#include <string>
#include <thread>

#include "core/error.hpp"

namespace gaitlab {

Evaluator::Evaluator(unsigned threads)
    : threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())) {}

std::size_t Evaluator::remaining() const {
  if (limit_ == 0) return std::numeric_limits<std::size_t>::max();
  const std::size_t n = count();
  return n < limit_ ? limit_ - n : 0;
}

std::vector<Evaluation> Evaluator::evaluate(const Problem& problem,
                                            const std::vector<Vector>& batch) const {
  if (batch.size() > remaining())
    throw InputError("the evaluation budget of " + std::to_string(limit_) + " (" +
                     std::to_string(count()) + " spent) cannot hold a batch of " +
                     std::to_string(batch.size()) + " evaluations (e.g. the initial population)");
  std::vector<Evaluation> out(batch.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < batch.size();) {
      try {
        out[i] = problem.evaluate(batch[i]);
      } catch (const std::exception& e) {
        out[i] = Evaluation{};
        out[i].objectives.assign(problem.objectives().size(), 0.0);
        out[i].feasible = false;
        out[i].reason = e.what();
        out[i].violation = 1.0;
      }
    }
  };
  const unsigned n = std::min<std::size_t>(threads_, std::max<std::size_t>(1, batch.size()));
  if (n <= 1) {
    work();
  } else {
    std::vector<std::jthread> pool;
    for (unsigned t = 0; t < n; ++t) pool.emplace_back(work);
  }
  count_ += batch.size();
  return out;
}

}  // namespace gaitlab
