#include "objectives/gait_convergence.hpp"

#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/rng.hpp"
#include "objectives/gait_problem.hpp"

namespace gaitlab::steve {

SpaceConvergence converge_random_walks(std::shared_ptr<const Robot> robot, const std::string& gait,
                                       std::size_t walks, std::uint64_t seed,
                                       const RolloutOptions& options, unsigned threads) {
  if (walks == 0) throw InputError("convergence: at least one walk");
  const GaitProblem problem(robot, gait, "", {"speed"}, options);
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  Rng rng(seed);
  SpaceConvergence out;
  out.gait = gait;
  // Candidates in batches of `walks`, screened at the default step; the first feasible ones in
  // draw order are kept, so the choice does not depend on the thread count.
  while (out.points.size() < walks && out.draws < 50 * walks) {
    std::vector<Vector> batch(walks);
    for (auto& x : batch) {
      x.resize(lo.size());
      for (std::size_t i = 0; i < lo.size(); ++i) {
        x[i] = rng.uniform(lo[i], hi[i]);
        if (integer[i]) x[i] = std::round(x[i]);
      }
    }
    std::vector<char> feasible(batch.size(), 0);
    run_concurrently(batch.size(), threads, [&](std::size_t k) {
      feasible[k] = problem.evaluate(batch[k]).feasible ? 1 : 0;
    });
    for (std::size_t k = 0; k < batch.size() && out.points.size() < walks; ++k) {
      ++out.draws;
      if (feasible[k]) out.points.push_back(batch[k]);
    }
  }
  out.reports.resize(out.points.size());
  run_concurrently(out.points.size(), threads, [&](std::size_t k) {
    out.reports[k] = check_convergence(*robot, problem.decode(out.points[k]), options);
  });
  for (auto& r : out.reports) out.converged += r.converged;
  return out;
}

}  // namespace gaitlab::steve
