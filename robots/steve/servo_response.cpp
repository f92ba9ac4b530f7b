#include "robots/steve/servo_response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"

namespace gaitlab::steve {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

bool positive(double v) {
  return v > 0 && std::isfinite(v);
}

// STEVE set down in its standing pose (as run_stand does), servos holding it.
std::unique_ptr<World> standing_world(const Robot& robot, const PhysicsOptions& physics,
                                      std::vector<double>& target) {
  auto world = std::make_unique<World>(robot.body(), physics, robot.feet());
  target = robot.standing_pose();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = robot.standing_height() + 1e-3;
  world->reset(base, target);
  world->set_targets(target);
  return world;
}

void hold(World& world, double seconds, double control_period) {
  const long steps = std::lround(seconds / control_period);
  for (long k = 0; k < steps; ++k) {
    world.step();
    if (world.blown_up()) throw std::runtime_error("servo response: the physics blew up");
  }
}

// Commands `joint` to `to` and records every physics step for `window` seconds.
ServoStep record_step(World& world, std::vector<double>& target, int joint, double to,
                      const ServoResponseOptions& o, double velocity) {
  ServoStep r;
  r.from_rad = target[joint];
  r.to_rad = to;
  r.slew_s = std::abs(to - r.from_rad) / velocity;
  target[joint] = to;
  world.set_targets(target);
  const double dt = o.physics.control_period / o.physics.substeps;
  const long steps = std::lround(o.window_s / dt);
  const double sign = to >= r.from_rad ? 1.0 : -1.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.reach_s = nan;
  r.settle_s = nan;
  for (long k = 0; k < steps; ++k) {
    world.step_physics();
    if (world.blown_up()) throw std::runtime_error("servo response: the physics blew up");
    const Sensors s = world.sensors();
    const ServoSample x{(k + 1) * dt, s.q[joint], s.tau[joint]};
    r.samples.push_back(x);
    const double error = x.q - to;
    const bool inside = std::abs(error) <= o.band;
    if (inside && std::isnan(r.reach_s)) r.reach_s = x.t;
    if (inside && std::isnan(r.settle_s)) r.settle_s = x.t;
    if (!inside) r.settle_s = nan;
    r.overshoot_deg = std::max(r.overshoot_deg, sign * error * kRadToDeg);
    r.peak_torque_nm = std::max(r.peak_torque_nm, std::abs(x.tau));
  }
  r.final_error_deg = (r.samples.back().q - to) * kRadToDeg;
  return r;
}

}  // namespace

bool ServoResponseOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (leg < 0 || leg >= kLegCount) return fail("leg must be 0..7, got " + std::to_string(leg));
  // The step starts at hip pitch 0 (leg straight out) and must stay inside the joint's +-90 deg.
  if (!positive(step) || step > 3.14159265358979323846 / 2)
    return fail("step must be in (0, 90] deg, got " + std::to_string(step * kRadToDeg));
  if (!positive(band)) return fail("band must be > 0, got " + std::to_string(band));
  if (std::isinf(knee)) return fail("knee must be finite (or NaN for its lower limit)");
  if (!positive(stall_command))
    return fail("stall_command must be > 0, got " + std::to_string(stall_command));
  if (!positive(settle_s)) return fail("settle_s must be > 0, got " + std::to_string(settle_s));
  if (!positive(window_s)) return fail("window_s must be > 0, got " + std::to_string(window_s));
  return physics.valid(why);
}

ServoResponse measure_servo_response(const Robot& robot, const ServoResponseOptions& o) {
  std::string why;
  if (!o.valid(&why)) throw InputError("servo response options: " + why);
  const int pitch = robot.joint(o.leg, kHipPitch), knee = robot.joint(o.leg, kKnee);
  const auto& link = robot.body().links[robot.body().joints[pitch]];
  const int foot = robot.body().link_index(robot.feet()[o.leg]);
  const double period = o.physics.control_period;
  ServoResponse out;
  out.kp = o.physics.kp;
  out.kd = o.physics.kd;
  out.effort_nm = link.effort;
  out.velocity_radps = link.velocity;
  out.sample_s = period / o.physics.substeps;

  const auto& knee_link = robot.body().links[robot.body().joints[knee]];
  out.knee_rad = std::isnan(o.knee) ? knee_link.lower : o.knee;
  if (out.knee_rad < knee_link.lower || out.knee_rad > knee_link.upper)
    throw InputError("servo response: knee " + std::to_string(out.knee_rad * kRadToDeg) +
                     " deg is outside the joint's limits [" +
                     std::to_string(knee_link.lower * kRadToDeg) + ", " +
                     std::to_string(knee_link.upper * kRadToDeg) + "] deg");

  {  // Step: the other seven legs stand; the tested leg folds its knee, then levels its hip.
    std::vector<double> target;
    auto world = standing_world(robot, o.physics, target);
    hold(*world, o.settle_s, period);
    // Knee first, at the standing hip pitch (folding or opening it there lifts the foot), then
    // the hip pitch to 0.
    target[knee] = out.knee_rad;
    world->set_targets(target);
    hold(*world, o.settle_s, period);
    target[pitch] = 0;
    world->set_targets(target);
    hold(*world, o.settle_s, period);
    const bool in_air_before = !world->touches_ground(foot);  // hold() refreshed the contacts
    // The servos' torque over the last 0.25 s of the hold: still, or chattering.
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    const long span_steps = std::lround(0.25 / out.sample_s);
    for (long k = 0; k < span_steps; ++k) {
      world->step_physics();
      const Sensors s = world->sensors();
      for (int i = 0; i < 2; ++i) {
        const double tau = s.tau[i == 0 ? pitch : knee];
        lo[i] = std::min(lo[i], tau);
        hi[i] = std::max(hi[i], tau);
      }
    }
    const double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
    out.up = record_step(*world, target, pitch, o.step, o, link.velocity);
    out.up.hold_torque_span_nm = span;
    hold(*world, period, period);  // one control step refreshes the contact flags
    out.up.foot_in_air = in_air_before && !world->touches_ground(foot);
    out.down = record_step(*world, target, pitch, 0.0, o, link.velocity);
    out.down.foot_in_air = out.up.foot_in_air;
    out.down.hold_torque_span_nm = span;
  }
  {  // Stall: the foot pressed into the ground.
    std::vector<double> target;
    auto world = standing_world(robot, o.physics, target);
    hold(*world, o.settle_s, period);
    out.stall.target_rad = target[pitch] - o.stall_command;
    target[pitch] = out.stall.target_rad;
    world->set_targets(target);
    hold(*world, o.window_s, period);
    const Sensors s = world->sensors();
    out.stall.error_deg = (s.q[pitch] - out.stall.target_rad) * kRadToDeg;
    out.stall.torque_nm = s.tau[pitch];
    out.stall.speed_degps = s.qd[pitch] * kRadToDeg;
    out.stall.foot_on_ground = world->touches_ground(foot);
  }
  {  // Standing: a fresh world, every servo holding the standing pose.
    std::vector<double> target;
    auto world = standing_world(robot, o.physics, target);
    hold(*world, 2 * o.settle_s, period);
    const Sensors s = world->sensors();
    for (std::size_t k = 0; k < target.size(); ++k)
      out.standing.push_back({robot.body().links[robot.body().joints[k]].joint,
                              (s.q[k] - target[k]) * kRadToDeg, s.tau[k]});
  }
  return out;
}

WalkChatter count_torque_reversals(const Robot& robot, const WalkParams& params,
                                   const PhysicsOptions& physics, double seconds,
                                   double threshold) {
  std::string why;
  if (!physics.valid(&why)) throw InputError("physics options: " + why);
  if (!positive(seconds)) throw InputError("seconds must be > 0, got " + std::to_string(seconds));
  if (!positive(threshold))
    throw InputError("threshold must be > 0 N m, got " + std::to_string(threshold));
  // As run_walk sets up and steps its rollout (rollout.cpp).
  const double dt = physics.control_period;
  WalkController controller(robot.kinematics(), params, dt);
  std::array<Eigen::Vector3d, kLegCount> target = controller.initial_angles();
  World world(robot.body(), physics, robot.feet());
  std::vector<double> q(robot.body().joints.size(), 0.0);
  robot.to_physics(target, q);
  world.reset(robot.walk_start_pose(params.walk_height), q);
  Sensors s = world.sensors();
  const Eigen::Vector3d start = s.base_position;
  // Joint index -> (leg, joint kind), for the per-kind and swing counts.
  std::vector<std::pair<int, int>> owner(q.size());
  for (int l = 0; l < kLegCount; ++l)
    for (int j = 0; j < 3; ++j) owner[robot.joint(l, j)] = {l, j};
  WalkChatter out;
  std::vector<double> prev(q.size(), 0.0);
  std::array<Eigen::Vector3d, kLegCount> measured;
  const long steps = std::lround(seconds / dt);
  for (long k = 0; k < steps; ++k) {
    robot.from_physics(s.q, measured);
    controller.step(measured, target);
    robot.to_physics(target, q);
    world.set_targets(q);
    for (int sub = 0; sub < physics.substeps; ++sub) {
      world.step_physics();
      if (world.blown_up()) throw std::runtime_error("servo chatter: the physics blew up");
      const Sensors x = world.sensors();
      for (std::size_t i = 0; i < q.size(); ++i) {
        const double tau = x.tau[i];
        if ((tau > threshold && prev[i] < -threshold) ||
            (tau < -threshold && prev[i] > threshold)) {
          ++out.reversals;
          ++out.by_joint[owner[i].second];
          if (!controller.stance()[owner[i].first]) ++out.swing_reversals;
        }
        prev[i] = tau;
      }
      out.joint_steps += static_cast<long>(q.size());
      if (sub + 1 == physics.substeps) s = x;
    }
  }
  const Eigen::Vector2d d = (s.base_position - start).head<2>();
  out.forward_m = d.dot(Eigen::Vector2d(std::cos(params.direction), std::sin(params.direction)));
  return out;
}

}  // namespace gaitlab::steve
