#include "apps/walk_options.hpp"

#include "apps/options.hpp"
#include "core/error.hpp"

namespace gaitlab::cli {

void add_walk_options(CLI::App& app, WalkOptions& o) {
  o.gait_option = app.add_option("--gait", o.gait,
                                 "Gait preset: basic or tripod (robots/steve/gaits/); default: the "
                                 "--params file's gait, else basic");
  app.add_option("--direction", o.direction, "Walk direction, degrees CCW from forward")
      ->check(real_in(-360, 360, "deg"));
  app.add_option("--speed", o.speed, "Commanded speed, m/s")
      ->check(real_in(0, kMaxWalkSpeed, "m/s"));
  app.add_option("--turn", o.turn, "Turn rate, deg/s CCW")->check(real_in(-360, 360, "deg/s"));
  app.add_option("--rotation-path", o.rotation_path,
                 "Stance planning of a turning walk: circle (the thesis's eqs. (15)-(18)) or "
                 "twist (gaitlab's earlier planner, for comparison); no effect when straight")
      ->capture_default_str();
  add_sim_seconds(app, o.seconds);
  add_urdf(app, o.urdf);
}

void check_walk_options(const WalkOptions& o) {
  if (o.rotation_path != "circle" && o.rotation_path != "twist")
    throw InputError("--rotation-path must be circle or twist, got '" + o.rotation_path + "'");
}

steve::WalkParams walk_params(const WalkOptions& o, const steve::Robot& robot,
                              const std::string& params_file, const std::string& flag) {
  steve::WalkParams p = steve::gait_preset(o.gait, robot.kinematics());
  if (!params_file.empty()) {
    p = steve::load_walk_params(params_file, &p);
    if (p.gait != o.gait && (p.gait == "basic" || p.gait == "tripod")) {
      // A file of another preset would silently walk over the wrong preset's fields.
      if (o.gait_option && o.gait_option->count() > 0)
        throw InputError(flag + " '" + params_file + "' is a " + p.gait + " walk but --gait is " +
                         o.gait + "; give --gait " + p.gait + " or leave --gait out");
      const steve::WalkParams base = steve::gait_preset(p.gait, robot.kinematics());
      p = steve::load_walk_params(params_file, &base);
    }
  }
  constexpr double deg = M_PI / 180.0;
  if (!std::isnan(o.direction)) p.direction = o.direction * deg;
  if (!std::isnan(o.speed)) p.speed = o.speed;
  if (!std::isnan(o.turn)) p.turn_rate = o.turn * deg;
  return p;
}

steve::RolloutOptions rollout_options(const WalkOptions& o) {
  steve::RolloutOptions opt;
  opt.seconds = o.seconds;
  opt.rotation_path =
      o.rotation_path == "twist" ? steve::RotationPath::twist : steve::RotationPath::circle;
  return opt;
}

nlohmann::ordered_json walk_report(const steve::RolloutResult& r) {
  const double fitness =
      steve::thesis_fitness(r.forward_m, r.lateral_m, r.rotation_deg, r.gyro_deg);
  return {{"forward_m", r.forward_m},
          {"lateral_m", r.lateral_m},
          {"heading_deg", r.heading_deg},
          {"yaw_change_deg", r.yaw_change_deg},
          {"yaw_commanded_deg", r.yaw_commanded_deg},
          {"path_radius_error_m", r.path_radius_error_m},
          {"rotation_deg", r.rotation_deg},
          {"gyro_deg", r.gyro_deg},
          {"speed_mps", r.speed_mps},
          {"fitness", fitness},
          {"unreachable_updates", r.unreachable_updates},
          {"support_ratio", r.support_ratio},
          {"slip_ratio", r.slip_ratio},
          {"leg_contact_steps", r.leg_contact_steps},
          {"contact_legs", r.contact_legs},
          {"max_sector_deg", r.max_sector_deg},
          {"left_sector", r.left_sector},
          {"planned_overlaps", r.planned_overlaps},
          {"overlap_legs", r.overlap_legs},
          {"feasible", r.feasible},
          {"reason", r.reason}};
}

}  // namespace gaitlab::cli
