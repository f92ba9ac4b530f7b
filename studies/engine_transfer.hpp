#pragma once
// A walk's transfer to the other physics engine: the same walk parameters run on Bullet and on
// MuJoCo (core/physics_mujoco.hpp). A gait tuned in one simulator can win by that simulator's
// quirks; a figure that holds in an independent engine does not. The table runs every row's
// walk this way (its cross-engine columns, ⚠ engine-specific).
#include <string>
#include <vector>

#include "core/physics.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab {

// Over this |transfer - 1| (speed in the other engine / speed in its own), a walk is flagged
// engine-specific, as it is when a constraint it met in its own engine breaks in the other.
inline constexpr double kTransferTolerance = 0.25;

struct EngineTransfer {
  std::string engine;  // the other engine, as engine_description() ("mujoco 2.2.2")
  steve::RolloutResult own, other;
  double transfer = 0;  // other.speed_mps / own.speed_mps (NaN when own speed is 0)
  // Constraints ("NAME<=VALUE", on the gait problem's objectives and metrics) met in the own
  // engine and broken in the other, each as "slip_ratio 0.23 > 0.2"; a walk that fails in the
  // other engine (falls, blows up) lists its reason.
  std::vector<std::string> broken;
  bool engine_specific = false;
};

// The engine a cross-check runs on: the other one of the two.
PhysicsOptions::Engine other_engine(PhysicsOptions::Engine engine);

// Runs `params` with `own` (own.physics.engine) and with `other` (normally `own` on the other
// engine; a test may change more) and compares. InputError for a constraint that does not parse.
EngineTransfer check_transfer(const steve::Robot& robot, const steve::WalkParams& params,
                              const steve::RolloutOptions& own, const steve::RolloutOptions& other,
                              const std::vector<std::string>& constraints);

}  // namespace gaitlab
