#pragma once
// Convergence over a gait's search space: seeded random walks drawn from the space, each run at
// the default physics step and at 2x and 4x finer ones (robots/steve/convergence.hpp). A space
// whose walks converge can be searched on the default step; a walk that wins only at one step
// wins by the integrator.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "robots/steve/convergence.hpp"
#include "robots/steve/robot.hpp"

namespace gaitlab::steve {

struct SpaceConvergence {
  std::string gait;
  std::size_t draws = 0;       // points drawn; those infeasible at the default step skipped
  std::vector<Vector> points;  // the walks checked, in draw order
  std::vector<ConvergenceReport> reports;
  std::size_t converged = 0;
};

// Draws points uniformly from `gait`'s parameter space (Rng(seed)) until `walks` of them are
// feasible at the default step (at most 50 x walks draws), and checks each for convergence on
// `threads` threads. The points, order and figures do not depend on `threads`.
SpaceConvergence converge_random_walks(std::shared_ptr<const Robot> robot, const std::string& gait,
                                       std::size_t walks, std::uint64_t seed,
                                       const RolloutOptions& options, unsigned threads);

}  // namespace gaitlab::steve
