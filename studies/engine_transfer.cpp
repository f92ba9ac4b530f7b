#include "studies/engine_transfer.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/constrained_problem.hpp"
#include "core/error.hpp"
#include "objectives/gait_problem.hpp"
#include "objectives/objectives.hpp"

namespace gaitlab {

PhysicsOptions::Engine other_engine(PhysicsOptions::Engine engine) {
  return engine == PhysicsOptions::Engine::bullet ? PhysicsOptions::Engine::mujoco
                                                  : PhysicsOptions::Engine::bullet;
}

namespace {

// The objectives the constraints may name, in the name problem's order.
const std::vector<std::string> kObjectives{"speed", "lateral", "rotation", "gyro"};

// A rollout as the gait problem's evaluation of it, so constraints read it by their names.
Evaluation as_evaluation(const steve::RolloutResult& r) {
  Evaluation e;
  for (const auto& name : kObjectives) e.objectives.push_back(rollout_objective(name).value(r));
  e.metrics = steve::GaitProblem::metrics(r);
  e.feasible = r.feasible;
  e.reason = r.reason;
  return e;
}

}  // namespace

EngineTransfer check_transfer(const steve::Robot& robot, const steve::WalkParams& params,
                              const steve::RolloutOptions& own, const steve::RolloutOptions& other,
                              const std::vector<std::string>& constraints) {
  // The objectives' names (speed, lateral, rotation, gyro) and the metrics' for the constraints;
  // the problem itself runs nothing here.
  const auto robot_ptr = std::shared_ptr<const steve::Robot>(&robot, [](const steve::Robot*) {});
  const steve::GaitProblem names(robot_ptr, params.gait == "tripod" ? "tripod" : "basic", "",
                                 kObjectives);
  std::vector<Constraint> parsed;
  for (const auto& c : constraints) parsed.push_back(parse_constraint(names, c, "constraint"));
  EngineTransfer t;
  t.engine = other.physics.engine_description();
  t.own = steve::run_walk(robot, params, own);
  t.other = steve::run_walk(robot, params, other);
  t.transfer = t.own.speed_mps != 0 ? t.other.speed_mps / t.own.speed_mps
                                    : std::numeric_limits<double>::quiet_NaN();
  if (!t.other.feasible) t.broken.push_back("fails: " + t.other.reason);
  const Evaluation a = as_evaluation(t.own), b = as_evaluation(t.other);
  for (const auto& c : parsed) {
    const double ga = constraint_gap(c, a), gb = constraint_gap(c, b);
    if (ga <= 0 && !(gb <= 0)) {
      const double value = c.on_metric ? b.metrics[c.index] : b.objectives[c.index];
      char text[96];
      std::snprintf(text, sizeof text, " %.4g %s %.6g", value, c.upper ? ">" : "<", c.bound);
      t.broken.push_back(c.name + text);
    }
  }
  t.engine_specific = !(std::abs(t.transfer - 1.0) <= kTransferTolerance) || !t.broken.empty();
  return t;
}

}  // namespace gaitlab
