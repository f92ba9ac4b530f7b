#include "objectives/gait_problem.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"

namespace gaitlab::steve {

std::string space_path(const std::string& gait) {
  return source_path("robots/steve/spaces/" + gait + ".toml");
}

GaitProblem::GaitProblem(std::shared_ptr<const Robot> robot, const std::string& gait,
                         const std::string& path, const std::vector<std::string>& objectives,
                         const RolloutOptions& rollout)
    : robot_(std::move(robot)), gait_(gait), rollout_(rollout) {
  preset_ = gait_preset(gait, robot_->kinematics());
  const std::string file = path.empty() ? space_path(gait) : path;
  if (!std::filesystem::exists(file)) throw InputError("no parameter space file '" + file + "'");
  std::vector<std::string> legs(kLegNames.begin(), kLegNames.end());
  space_ = ParamSpace::load(
      file, [this](const std::string& n) { return preset_.get(n); }, WalkParams::names(), legs);
  if (!space_.base.empty() && space_.base != gait)
    throw InputError("parameter space '" + file + "' is for gait '" + space_.base + "', not '" +
                     gait + "'");
  for (auto& name : objectives) objectives_.push_back(rollout_objective(name));
  if (objectives_.empty()) throw InputError("no objectives given");
  std::string why;
  if (!rollout_.valid(&why)) throw InputError("rollout options: " + why);
}

std::vector<ObjectiveInfo> GaitProblem::objectives() const {
  std::vector<ObjectiveInfo> out;
  for (auto& o : objectives_) out.push_back(o.info);
  return out;
}

std::vector<std::string> GaitProblem::metric_names() const {
  return {"forward_m", "lateral_m", "rotation_deg", "gyro_deg", "speed_mps", "fitness",
          "slip_ratio", "support_ratio", "unreachable_updates", "seconds_s",
          // Leg honesty (issue 12): steps with leg-leg contact, the measured hip-yaw excursion
          // from the sector centre (deg), planned leg pairs whose footprints overlap, and steps
          // with two footprints overlapping (eq. 12, every step).
          "leg_contact_steps", "max_sector_deg", "planned_overlaps", "overlap_steps"};
}

std::vector<IndicatorAxis> GaitProblem::indicator_space() const {
  const auto names = metric_names();
  auto metric = [&](const char* name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  return {{"neg_speed", true, metric("speed_mps"), true, false},
          {"lateral", true, metric("lateral_m"), false, true},
          {"rotation", true, metric("rotation_deg"), false, false},
          {"gyro", true, metric("gyro_deg"), false, false}};
}

Vector GaitProblem::metrics(const RolloutResult& r) {
  return {r.forward_m,
          r.lateral_m,
          r.rotation_deg,
          r.gyro_deg,
          r.speed_mps,
          thesis_fitness(r.forward_m, r.lateral_m, r.rotation_deg, r.gyro_deg),
          r.slip_ratio,
          r.support_ratio,
          static_cast<double>(r.unreachable_updates),
          r.seconds,
          static_cast<double>(r.leg_contact_steps),
          r.max_sector_deg,
          static_cast<double>(r.planned_overlaps),
          static_cast<double>(r.overlap_steps)};
}

std::vector<std::pair<std::string, std::string>> GaitProblem::settings() const {
  return {{"space", space_.describe()},
          {"rollout_seconds", format_double(rollout_.seconds)},
          {"physics_substeps", std::to_string(rollout_.physics.substeps)},
          // A run made with one Bullet link per URDF link (before 2026-12-16) lacks this line, so
          // its --resume is refused rather than continued on other physics.
          {"physics_merge_fixed_links", rollout_.physics.merge_fixed_links ? "true" : "false"},
          // Added with the solved servo (2026-12-21): a run on the explicit PD lacks them, so
          // its --resume is refused, as is a change of servo, stiffness or solver.
          {"physics_servo", rollout_.physics.servo_description()},
          // Added with the MuJoCo engine (2026-12-21): a run from before lacks it, so its
          // --resume is refused, as is a change of engine (or of its version).
          {"physics_engine", rollout_.physics.engine_description()},
          {"physics_solver", rollout_.physics.solver_description()},
          {"preset", to_toml(preset_)}};
}

std::string GaitProblem::point_file(const Vector& x, const std::string& comment) const {
  std::string out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  return out + to_toml(decode(x));
}

Vector GaitProblem::read_point_file(const std::string& path) const {
  const WalkParams p = load_walk_params(path, &preset_);
  if (p.gait != gait_)
    throw InputError("walk parameters '" + path + "' are of gait '" + p.gait + "', not '" + gait_ +
                     "'");
  return encode(p);
}

WalkParams GaitProblem::decode(const Vector& x) const {
  WalkParams p = preset_;
  for (auto& [name, value] : space_.decode(x)) p.set(name, value);
  return p;
}

Vector GaitProblem::encode(const WalkParams& p) const {
  std::map<std::string, double> values;
  for (auto& g : space_.genes) values[g.name] = p.get(g.name);
  return space_.encode(values);
}

Evaluation GaitProblem::evaluate(const Vector& x) const {
  const WalkParams p = decode(x);
  Evaluation e;
  std::string why;
  if (!p.valid(&why)) {
    e.objectives.assign(objectives_.size(), 0.0);
    e.metrics.assign(metric_names().size(), 0.0);
    e.feasible = false;
    e.reason = why;
    e.violation = 1.0;
    return e;
  }
  RolloutResult r;
  try {
    r = run_walk(*robot_, p, rollout_);
  } catch (const InputError& err) {  // e.g. start coordinates out of reach
    e.objectives.assign(objectives_.size(), 0.0);
    e.metrics.assign(metric_names().size(), 0.0);
    e.feasible = false;
    e.reason = err.what();
    e.violation = 1.0;
    return e;
  }
  for (auto& o : objectives_) e.objectives.push_back(o.value(r));
  e.metrics = metrics(r);
  for (double v : e.objectives)
    if (!std::isfinite(v)) r.feasible = false, r.reason = "objective is not finite";
  e.feasible = r.feasible;
  e.reason = r.reason;
  // Constraint-domination: a rollout that fails later violates less.
  e.violation = r.feasible ? 0.0 : 1.0 - r.seconds / rollout_.seconds + 1e-9;
  if (!r.feasible)
    for (auto& v : e.objectives)
      if (!std::isfinite(v)) v = 0.0;
  return e;
}

}  // namespace gaitlab::steve
