#pragma once
// A gait as an optimisation problem: decision vector -> walk parameters (decoded here and
// nowhere else) -> one rollout (Bullet or MuJoCo) -> the chosen objectives, plus every rollout
// metric.
#include <memory>
#include <string>
#include <vector>

#include "core/param_space.hpp"
#include "core/problem.hpp"
#include "objectives/objectives.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab::steve {

class GaitProblem : public Problem {
 public:
  // `space_path` empty: robots/steve/spaces/<gait>.toml.
  // `engines` of two or more: every point runs on each (rollout's physics, that engine) and is
  // scored by the worst of them (robust_worst); empty or one: rollout.physics.engine alone.
  GaitProblem(std::shared_ptr<const Robot> robot, const std::string& gait,
              const std::string& space_path, const std::vector<std::string>& objectives,
              const RolloutOptions& rollout = {},
              const std::vector<PhysicsOptions::Engine>& engines = {});

  std::string name() const override { return "gait-" + gait_; }
  std::size_t dimension() const override { return space_.dimension(); }
  Vector lower() const override { return space_.lower(); }
  Vector upper() const override { return space_.upper(); }
  std::vector<bool> integer() const override { return space_.integer(); }
  std::vector<std::string> variable_names() const override { return space_.names(); }
  std::vector<ObjectiveInfo> objectives() const override;
  std::vector<std::string> metric_names() const override;
  // neg_speed, lateral (|lateral_m|), rotation, gyro from the metrics: the thesis's four figures,
  // whatever objectives this problem optimises (its fitness alone, or the four).
  std::vector<IndicatorAxis> indicator_space() const override;
  Vector default_point() const override { return space_.default_point(); }
  Evaluation evaluate(const Vector& x) const override;
  // space, rollout_seconds, physics_substeps, physics_merge_fixed_links, physics_servo,
  // physics_engine, physics_solver and the preset walk.
  std::vector<std::pair<std::string, std::string>> settings() const override;
  // Walk parameters (robots/steve/walk.hpp to_toml) of x, loadable by `gaitlab walk --params`.
  std::string point_file(const Vector& x, const std::string& comment) const override;
  // Walk parameters over this gait's preset; InputError when the file names another gait.
  Vector read_point_file(const std::string& path) const override;

  // The one place a decision vector becomes walk parameters.
  WalkParams decode(const Vector& x) const;
  Vector encode(const WalkParams& p) const;
  const ParamSpace& space() const { return space_; }
  const WalkParams& preset() const { return preset_; }
  const RolloutOptions& rollout() const { return rollout_; }
  const std::string& gait() const { return gait_; }
  // Metrics of a rollout in metric_names() order.
  static Vector metrics(const RolloutResult& r);
  const std::vector<PhysicsOptions::Engine>& engines() const { return engines_; }

 private:
  std::shared_ptr<const Robot> robot_;
  std::string gait_;
  WalkParams preset_;
  ParamSpace space_;
  std::vector<RolloutObjective> objectives_;
  RolloutOptions rollout_;
  std::vector<PhysicsOptions::Engine> engines_;  // robust over these when two or more
  Evaluation evaluate_on(const WalkParams& p, const RolloutOptions& rollout) const;
  std::string engine_setting() const;  // physics_engine: "mujoco 2.2.2", "worst of bullet ..."
};

// The worst of one point's evaluations on several engines: each objective at its worst for its
// sense; each metric at its worst for what it measures (speed, distance, fitness, support and
// time the least; drift, rotation, gyro, slip, contacts, sector and overlaps the most; lateral
// the largest |value|); feasible only when every one is, with the first failure's reason after
// `names[k]: `, the largest violation.
Evaluation robust_worst(const std::vector<Evaluation>& per_engine,
                        const std::vector<ObjectiveInfo>& objectives,
                        const std::vector<std::string>& metric_names,
                        const std::vector<std::string>& names);

std::string space_path(const std::string& gait);

}  // namespace gaitlab::steve
