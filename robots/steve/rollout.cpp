#include "robots/steve/rollout.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace gaitlab::steve {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Inside (or on) the convex hull of the points (Andrew's monotone chain).
bool inside_hull(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  if (pts.size() < 3) return false;
  std::sort(pts.begin(), pts.end(),
            [](auto& a, auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  if (hull.size() < 3) return false;
  for (std::size_t i = 0; i < hull.size(); ++i)
    if (cross(hull[i], hull[(i + 1) % hull.size()], p) < 0) return false;
  return true;
}

Eigen::Vector3d rpy_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)),
          std::atan2(r(1, 0), r(0, 0))};
}
}  // namespace

bool RolloutOptions::valid(std::string* why) const {
  if (!(seconds > 0) || !std::isfinite(seconds)) {
    if (why) *why = "seconds must be > 0, got " + std::to_string(seconds);
    return false;
  }
  return physics.valid(why);
}

double thesis_fitness(double forward_m, double lateral_m, double rotation_deg, double gyro_deg) {
  return 1000.0 * forward_m - std::pow(10.0 * lateral_m, 2) - rotation_deg - gyro_deg / 2.0;
}

RolloutResult run_walk(const Robot& robot, const WalkParams& params,
                       const RolloutOptions& options) {
  std::string why;
  if (!options.valid(&why)) throw InputError("rollout options: " + why);
  const auto& kin = robot.kinematics();
  const double dt = options.physics.control_period;
  WalkController controller(kin, params, dt, options.plans ? &*options.plans : nullptr,
                            options.rotation_path);
  std::array<Eigen::Vector3d, kLegCount> leg_q = controller.initial_angles();
  RolloutResult r;
  auto pair_name = [](int a, int b) { return kLegNames[a] + "-" + kLegNames[b]; };
  for (auto [a, b] : controller.overlaps()) {
    ++r.planned_overlaps;
    r.overlap_legs += (r.overlap_legs.empty() ? "" : " ") + pair_name(a, b);
  }
  if (r.planned_overlaps > 0 && options.reject_overlapping_plans) {
    r.feasible = false;
    r.reason = "planned leg footprints overlap: " + r.overlap_legs;
    r.unreachable_updates = controller.unreachable_updates();
    return r;
  }

  World world(robot.body(), options.physics, robot.feet());
  std::vector<double> q(robot.body().joints.size(), 0.0);
  robot.to_physics(leg_q, q);
  world.reset(robot.walk_start_pose(params.walk_height), q);

  std::vector<int> foot_link, body_links;
  for (auto& f : robot.feet()) foot_link.push_back(robot.body().link_index(f));
  body_links.push_back(0);
  for (std::size_t i = 0; i < robot.body().links.size(); ++i)
    if (robot.body().links[i].name == "others_link") body_links.push_back(static_cast<int>(i));

  // Every link of every leg, grouped by leg, for the leg-leg contact measure.
  std::vector<int> leg_links, leg_of_link;
  for (int l = 0; l < kLegCount; ++l)
    for (auto* part : {"_coxa", "_femur", "_tibia", "_foot"}) {
      leg_links.push_back(robot.body().link_index(kLegNames[l] + part));
      leg_of_link.push_back(l);
    }
  std::array<std::array<bool, kLegCount>, kLegCount> touched{};

  const long steps = std::lround(options.seconds / dt);
  Sensors s = world.sensors();
  const Eigen::Vector3d start = s.base_position;
  double yaw = rpy_of(s.base_orientation).z(), yaw0 = yaw;
  double airborne = 0, slip_sum = 0;
  long slip_count = 0, supported = 0;
  std::array<Eigen::Vector3d, kLegCount> foot_prev;
  std::array<bool, kLegCount> contact_prev{};
  for (int l = 0; l < kLegCount; ++l) foot_prev[l] = world.link_pose(foot_link[l]).translation();
  double body_travel = 0;  // summed travel of the body points under the slip-counted feet
  Eigen::Isometry3d base_prev = world.link_pose(0);
  r.min_body_height_m = s.base_position.z();
  std::array<Eigen::Vector3d, kLegCount> measured, target = leg_q;
  long k = 0;
  for (; k < steps; ++k) {
    robot.from_physics(s.q, measured);
    controller.step(measured, target);
    robot.to_physics(target, q);
    world.set_targets(q);
    world.step();
    if (world.blown_up()) {
      r.feasible = false;
      r.reason = "physics blew up (NaN or runaway speed)";
      break;
    }
    s = world.sensors();
    const Eigen::Isometry3d base_now = world.link_pose(0);
    // Where the body's rigid motion over this step carried a point fixed to the body.
    const Eigen::Isometry3d body_motion = base_now * base_prev.inverse();
    base_prev = base_now;
    for (int l = 0; l < kLegCount; ++l)
      r.max_sector_deg =
          std::max(r.max_sector_deg, std::abs(s.q[robot.joint(l, kHipYaw)]) * kRadToDeg);
    if (options.measure_leg_contact) {
      const auto pairs = world.touching(leg_links, leg_of_link);
      for (auto [a, b] : pairs) touched[leg_of_link[a]][leg_of_link[b]] = true;
      r.leg_contact_steps += !pairs.empty();
    }
    // Rotation and gyro logs, integrated at the control rate.
    const Eigen::Vector3d rpy = rpy_of(s.base_orientation);
    const double dyaw = std::remainder(rpy.z() - std::remainder(yaw, 2 * M_PI), 2 * M_PI);
    yaw += dyaw;
    r.rotation_deg += std::abs(dyaw) * kRadToDeg;
    r.gyro_deg += s.gyro.cwiseAbs().sum() * dt * kRadToDeg;
    for (double t : s.tau) r.max_torque_nm = std::max(r.max_torque_nm, std::abs(t));
    r.min_body_height_m = std::min(r.min_body_height_m, s.base_position.z());
    // Support polygon of the feet in contact, slip of the feet in stance contact.
    std::vector<Eigen::Vector2d> support;
    bool any = false;
    for (int l = 0; l < kLegCount; ++l) {
      const Eigen::Vector3d f = world.link_pose(foot_link[l]).translation();
      if (s.contact[l]) {
        any = true;
        support.push_back(f.head<2>());
        if (contact_prev[l] && controller.stance()[l]) {
          slip_sum += (f - foot_prev[l]).head<2>().norm();
          body_travel += (body_motion * foot_prev[l] - foot_prev[l]).head<2>().norm();
          ++slip_count;
        }
      }
      foot_prev[l] = f;
      contact_prev[l] = s.contact[l];
    }
    if (inside_hull(support, world.centre_of_mass().head<2>())) ++supported;
    airborne = any ? 0 : airborne + dt;
    if (options.trace) {
      TraceRow row{(k + 1) * dt,
                   s.base_position,
                   Eigen::Vector3d(rpy.x(), rpy.y(), yaw),
                   s.gyro,
                   {},
                   {},
                   {}};
      for (int l = 0; l < kLegCount; ++l) {
        row.contact[l] = s.contact[l];
        row.stance[l] = controller.stance()[l];
        for (int j = 0; j < 3; ++j) {
          row.q.push_back(s.q[robot.joint(l, j)]);
          row.tau.push_back(s.tau[robot.joint(l, j)]);
        }
      }
      r.trace.push_back(std::move(row));
    }
    bool body_down = false;
    for (int b : body_links) body_down = body_down || world.touches_ground(b);
    if (body_down) {
      r.feasible = false;
      r.reason = "body touched the ground";
      ++k;
      break;
    }
    if (airborne > options.airborne_limit) {
      r.feasible = false;
      r.reason =
          "no foot in contact for more than " + std::to_string(options.airborne_limit) + " s";
      ++k;
      break;
    }
  }
  r.seconds = k * dt;
  r.torque_reversals = world.torque_reversals();
  const Eigen::Vector2d d = (s.base_position - start).head<2>();
  const Eigen::Vector2d u(std::cos(params.direction), std::sin(params.direction));
  r.forward_m = d.dot(u);
  r.lateral_m = u.x() * d.y() - u.y() * d.x();
  r.heading_deg = std::atan2(d.y(), d.x()) * kRadToDeg;
  r.yaw_change_deg = (yaw - yaw0) * kRadToDeg;
  r.yaw_commanded_deg = params.turn_rate * r.seconds * kRadToDeg;
  if (const auto centre = turning_centre(params)) {
    const Eigen::Vector2d c = start.head<2>() + Eigen::Rotation2Dd(yaw0) * *centre;
    r.path_radius_error_m = (s.base_position.head<2>() - c).norm() - centre->norm();
  } else {
    r.path_radius_error_m = std::numeric_limits<double>::quiet_NaN();
  }
  r.speed_mps = r.seconds > 0 ? r.forward_m / r.seconds : 0;
  r.unreachable_updates = controller.unreachable_updates();
  r.overlap_steps = controller.overlap_steps();
  r.support_ratio = k > 0 ? static_cast<double>(supported) / k : 0;
  // Slip relative to the body points' travel (rollout.hpp); their mean speed is floored at
  // 1 mm/s so a standing robot reports its foot creep, not a division by ~0.
  r.slip_ratio = slip_count ? slip_sum / std::max(body_travel, 1e-3 * dt * slip_count) : 0;
  r.left_sector = r.max_sector_deg > kSectorHalfWidthDeg;
  for (int a = 0; a < kLegCount; ++a)
    for (int b = a + 1; b < kLegCount; ++b)
      if (touched[a][b] || touched[b][a])
        r.contact_legs += (r.contact_legs.empty() ? "" : " ") + pair_name(a, b);
  if (!std::isfinite(r.forward_m) || !std::isfinite(r.gyro_deg)) {
    r.feasible = false;
    r.reason = "physics went NaN";
  }
  return r;
}

}  // namespace gaitlab::steve
