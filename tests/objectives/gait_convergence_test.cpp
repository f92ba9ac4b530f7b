// Convergence over a search space (objectives/gait_convergence.hpp): seeded, the same walks and
// figures on any thread count, only walks feasible at the default step.
#include "objectives/gait_convergence.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

TEST(GaitConvergence, SeededAndIndependentOfTheThreadCount) {
  const auto robot = std::shared_ptr<const Robot>(Robot::load());
  const auto a = converge_random_walks(robot, "tripod", 2, 7, {}, 1);
  const auto b = converge_random_walks(robot, "tripod", 2, 7, {}, 2);
  ASSERT_EQ(a.points.size(), 2u);
  ASSERT_EQ(a.reports.size(), 2u);
  EXPECT_GE(a.draws, 2u);
  EXPECT_NE(a.points[0], a.points[1]);
  EXPECT_EQ(a.points, b.points);
  std::size_t converged = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(a.reports[k].runs.front().result.feasible);
    EXPECT_EQ(a.reports[k].change, b.reports[k].change);
    EXPECT_EQ(a.reports[k].converged, b.reports[k].converged);
    converged += a.reports[k].converged;
  }
  EXPECT_EQ(a.converged, converged);
  EXPECT_THROW(converge_random_walks(robot, "tripod", 0, 7, {}, 1), InputError);
}
