#pragma once
// The servo state and law both engines of World share (core/physics.cpp, core/physics_mujoco.cpp),
// so a servo means the same on each: per revolute joint the target, the set point slewing towards
// it at the URDF velocity limit, the torque applied in the last physics step, and the count of
// torque reversals (PhysicsOptions, World::torque_reversals).
#include <algorithm>
#include <vector>

#include "core/physics.hpp"

namespace gaitlab {

struct ServoState {
  std::vector<double> targets;        // rad, as World::set_targets gave them
  std::vector<double> setpoint;       // rad, slew-limited
  std::vector<double> torque;         // N m applied by each servo in the last physics step
  std::vector<double> torque_before;  // the step before's, for the reversal count
  long reversals = 0;

  // At rest at `q`: targets and set points there, no torque, no reversals.
  void reset(const std::vector<double>& q) {
    targets = q;
    setpoint = q;
    torque.assign(q.size(), 0.0);
    reversals = 0;
  }
  // Moves joint k's set point one step of dt towards its target (clamped to the joint's limits)
  // at the joint's velocity limit; returns the new set point.
  double slew(std::size_t k, const MultiBodyModel::Link& joint, double dt) {
    const double target = std::clamp(targets[k], joint.lower, joint.upper);
    const double step = joint.velocity * dt;
    setpoint[k] += std::clamp(target - setpoint[k], -step, step);
    return setpoint[k];
  }
  // The pd law from the state at the step's start: kp (set point - q) - kd qd, clamped at the
  // joint's effort.
  double pd(std::size_t k, const MultiBodyModel::Link& joint, double q, double qd,
            const PhysicsOptions& o) const {
    return std::clamp(o.kp * (setpoint[k] - q) - o.kd * qd, -joint.effort, joint.effort);
  }
  // Before a physics step: keep the torques it replaces (no allocation after the first step).
  void begin_step() { torque_before = torque; }
  // After it, with `torque` set: counts the joints whose torque jumped from beyond +half their
  // effort to beyond -half, or back.
  void count_reversals(const MultiBodyModel& model) {
    for (std::size_t k = 0; k < torque.size(); ++k) {
      const double half = 0.5 * model.links[model.joints[k]].effort, was = torque_before[k];
      if ((torque[k] > half && was < -half) || (torque[k] < -half && was > half)) ++reversals;
    }
  }
};

}  // namespace gaitlab
