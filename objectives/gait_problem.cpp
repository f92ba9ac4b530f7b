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
                         const RolloutOptions& rollout,
                         const std::vector<PhysicsOptions::Engine>& engines)
    : robot_(std::move(robot)), gait_(gait), rollout_(rollout), engines_(engines) {
  for (std::size_t i = 0; i < engines_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (engines_[i] == engines_[j])
        throw InputError(std::string("engines: ") + engine_name(engines_[i]) + " given twice");
  if (engines_.size() == 1) {
    rollout_.physics.engine = engines_[0];
    engines_.clear();
  }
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
  std::vector<std::pair<std::string, std::string>> out{
      {"space", space_.describe()},
      {"rollout_seconds", format_double(rollout_.seconds)},
      {"physics_substeps", std::to_string(rollout_.physics.substeps)},
      // A run made with one Bullet link per URDF link (before 2026-12-16) lacks this line, so
      // its --resume is refused rather than continued on other physics.
      {"physics_merge_fixed_links", rollout_.physics.merge_fixed_links ? "true" : "false"},
      // Added with the solved servo (2026-12-21): a run on the explicit PD lacks them, so
      // its --resume is refused, as is a change of servo, stiffness or solver.
      {"physics_servo", rollout_.physics.servo_description()}};
  // The engine (and its version) when it is not Bullet alone, so a Bullet run of before the
  // second engine still resumes and a run on MuJoCo, or robust over both, does not resume on
  // another (the line appears or goes, or its text differs). Debian 12 fixes Bullet at 3.24.
  if (!engines_.empty() || rollout_.physics.engine != PhysicsOptions::Engine::bullet)
    out.emplace_back("physics_engine", engine_setting());
  out.emplace_back("physics_solver", rollout_.physics.solver_description());
  out.emplace_back("preset", to_toml(preset_));
  return out;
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
  if (engines_.empty()) return evaluate_on(p, rollout_);
  std::vector<Evaluation> each;
  std::vector<std::string> names;
  for (auto engine : engines_) {
    RolloutOptions on = rollout_;
    on.physics.engine = engine;
    each.push_back(evaluate_on(p, on));
    names.push_back(engine_name(engine));
  }
  return robust_worst(each, objectives(), metric_names(), names);
}

Evaluation GaitProblem::evaluate_on(const WalkParams& p, const RolloutOptions& rollout) const {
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
    r = run_walk(*robot_, p, rollout);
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
  e.violation = r.feasible ? 0.0 : 1.0 - r.seconds / rollout.seconds + 1e-9;
  if (!r.feasible)
    for (auto& v : e.objectives)
      if (!std::isfinite(v)) v = 0.0;
  return e;
}

std::string GaitProblem::engine_setting() const {
  if (engines_.empty()) return rollout_.physics.engine_description();
  std::string out = "worst of";
  for (std::size_t k = 0; k < engines_.size(); ++k) {
    PhysicsOptions o;
    o.engine = engines_[k];
    out.append(k ? ", " : " ").append(o.engine_description());
  }
  return out;
}

Evaluation robust_worst(const std::vector<Evaluation>& per_engine,
                        const std::vector<ObjectiveInfo>& objectives,
                        const std::vector<std::string>& metric_names,
                        const std::vector<std::string>& names) {
  Evaluation e = per_engine.front();
  // Metrics where more is better; lateral_m is worst at its largest magnitude; the rest worst
  // at their largest.
  static const std::vector<std::string> more_is_better{"forward_m", "speed_mps", "fitness",
                                                       "support_ratio", "seconds_s"};
  for (std::size_t k = 0; k < per_engine.size(); ++k) {
    const Evaluation& o = per_engine[k];
    for (std::size_t i = 0; i < e.objectives.size(); ++i)
      e.objectives[i] = objectives[i].sense == Sense::maximise
                            ? std::min(e.objectives[i], o.objectives[i])
                            : std::max(e.objectives[i], o.objectives[i]);
    for (std::size_t j = 0; j < e.metrics.size(); ++j) {
      const std::string& name = metric_names[j];
      if (name == "lateral_m") {
        if (std::abs(o.metrics[j]) > std::abs(e.metrics[j])) e.metrics[j] = o.metrics[j];
      } else if (std::find(more_is_better.begin(), more_is_better.end(), name) !=
                 more_is_better.end()) {
        e.metrics[j] = std::min(e.metrics[j], o.metrics[j]);
      } else {
        e.metrics[j] = std::max(e.metrics[j], o.metrics[j]);
      }
    }
    e.violation = std::max(e.violation, o.violation);
  }
  e.feasible = true;
  e.reason.clear();
  for (std::size_t k = 0; k < per_engine.size() && e.feasible; ++k)
    if (!per_engine[k].feasible) {
      e.feasible = false;
      e.reason = names[k] + ": " + per_engine[k].reason;
    }
  return e;
}

}  // namespace gaitlab::steve
