#include "robots/steve/walk_record.hpp"

#include "core/error.hpp"

namespace gaitlab::steve {

WalkParams requested_walk(const Robot& robot, const std::string& gait, bool gait_given,
                          const std::string& params, const std::string& flag) {
  WalkParams p = gait_preset(gait, robot.kinematics());
  if (params.empty()) return p;
  p = load_walk_params(params, &p);
  if (p.gait != gait && (p.gait == "basic" || p.gait == "tripod")) {
    // A file of another preset would silently walk over the wrong preset's fields.
    if (gait_given)
      throw InputError(flag + " '" + params + "' is a " + p.gait + " walk but --gait is " + gait +
                       "; give --gait " + p.gait + " or leave --gait out");
    const WalkParams base = gait_preset(p.gait, robot.kinematics());
    p = load_walk_params(params, &base);
  }
  return p;
}

RolloutResult run_request(const Robot& robot, const WalkRequest& request, WalkParams* used) {
  WalkParams p = requested_walk(robot, request.gait, request.gait_given, request.params);
  constexpr double deg = M_PI / 180.0;
  if (!std::isnan(request.direction_deg)) p.direction = request.direction_deg * deg;
  if (!std::isnan(request.speed_mps)) p.speed = request.speed_mps;
  if (!std::isnan(request.turn_degps)) p.turn_rate = request.turn_degps * deg;
  RolloutOptions opt;
  opt.seconds = request.seconds;
  opt.physics = request.physics;
  opt.trace = request.trace;
  opt.rotation_path = request.rotation_path;
  if (used) *used = p;
  return run_walk(robot, p, opt);
}

nlohmann::ordered_json walk_record(const RolloutResult& r) {
  const double fitness = thesis_fitness(r.forward_m, r.lateral_m, r.rotation_deg, r.gyro_deg);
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
          {"overlap_steps", r.overlap_steps},
          {"torque_reversals", r.torque_reversals},
          {"feasible", r.feasible},
          {"reason", r.reason}};
}

}  // namespace gaitlab::steve
