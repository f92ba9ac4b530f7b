// Convergence in the physics step (robots/steve/convergence.hpp): the presets' figures do not
// depend on the integrator's step, the check compares the default step with the finest, and a
// walk that holds only at one step is reported.
#include "robots/steve/convergence.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

namespace {
const Robot& robot() {
  static auto r = Robot::load();
  return *r;
}
}  // namespace

// Both presets converge on the default servo and step: every figure of the default step within
// its tolerance of the same walk at 4x finer steps, and no servo reverses its torque.
TEST(Convergence, PresetsConvergeAtTheDefaultStep) {
  for (const char* gait : {"basic", "tripod"}) {
    SCOPED_TRACE(gait);
    const auto r = check_convergence(robot(), gait_preset(gait, robot().kinematics()), {});
    ASSERT_EQ(r.runs.size(), 3u);
    EXPECT_EQ(r.runs[0].substeps, PhysicsOptions{}.substeps);
    EXPECT_EQ(r.runs[2].substeps, 4 * PhysicsOptions{}.substeps);
    EXPECT_DOUBLE_EQ(r.runs[2].dt_s, PhysicsOptions{}.control_period / r.runs[2].substeps);
    EXPECT_TRUE(r.converged) << r.worst;
    EXPECT_EQ(r.worst, "");
    for (std::size_t i = 0; i < convergence_figures().size(); ++i) {
      const double fine = convergence_figure(r.runs.back().result, i);
      EXPECT_DOUBLE_EQ(r.change[i], convergence_figure(r.runs.front().result, i) - fine);
      EXPECT_LE(std::abs(r.change[i]), convergence_tolerance(i, fine))
          << convergence_figures()[i].name;
    }
    for (auto& run : r.runs) EXPECT_EQ(run.result.torque_reversals, 0);
  }
}

// The same check on the explicit PD at the default stiffness: it chatters at the default step,
// and the check says so (the torque reversals, and figures that move with the step).
TEST(Convergence, ExplicitServoAtTheDefaultStiffnessDoesNotConverge) {
  RolloutOptions o;
  o.physics.servo = PhysicsOptions::Servo::explicit_pd;
  auto fast = gait_preset("tripod", robot().kinematics());
  fast.speed = 0.15;
  const auto r = check_convergence(robot(), fast, o);
  EXPECT_GT(r.runs.front().result.torque_reversals, 100);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.worst, "");
}

TEST(Convergence, TolerancesAreTheIssuesWithFloors) {
  EXPECT_DOUBLE_EQ(convergence_tolerance(0, 0.1), 0.005);    // speed 5%
  EXPECT_DOUBLE_EQ(convergence_tolerance(1, 0.001), 0.005);  // lateral: 5 mm floor
  EXPECT_DOUBLE_EQ(convergence_tolerance(1, 0.2), 0.01);
  EXPECT_DOUBLE_EQ(convergence_tolerance(2, 10.0), 1.0);    // rotation: 1 deg
  EXPECT_DOUBLE_EQ(convergence_tolerance(3, 100.0), 5.0);   // gyro: 5%
  EXPECT_DOUBLE_EQ(convergence_tolerance(4, 0.06), 0.01);   // slip: 0.01 floor
  EXPECT_DOUBLE_EQ(convergence_tolerance(5, 22.5), 1.125);  // sector: 5%
}

TEST(Convergence, RefusesBadFactors) {
  const auto p = gait_preset("basic", robot().kinematics());
  EXPECT_THROW(check_convergence(robot(), p, {}, {1}), InputError);
  EXPECT_THROW(check_convergence(robot(), p, {}, {1, 0}), InputError);
  RolloutOptions o;
  o.physics.substeps = PhysicsOptions::kMaxSubsteps;  // x4 is past the limit
  EXPECT_THROW(check_convergence(robot(), p, o), InputError);
}
