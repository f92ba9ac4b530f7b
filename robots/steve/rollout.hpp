#pragma once
// One walk rollout in a fresh Bullet world: the controller runs once per control period (one
// cycle unit, 5/720 s) on the sensors, and the record keeps what every objective needs.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/physics.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab::steve {

struct RolloutOptions {
  double seconds = 5.0;          // simulated time; the thesis's rollouts were 5 s
  PhysicsOptions physics;        // control period, sub-steps, friction, servos
  double airborne_limit = 0.25;  // s with no foot in contact before the rollout fails
  bool trace = false;            // keep one TraceRow per control step
  // A plan whose legs' footprints overlap (overlapping_legs, walk.hpp) is rejected before the
  // physics runs: infeasible at 0 s. false runs it anyway, to measure what it does.
  bool reject_overlapping_plans = true;
  // Leg-leg contact measure: Bullet narrowphase between links of different legs, every
  // control step (World::links_touch; no effect on the physics).
  bool measure_leg_contact = true;
  // How a turning walk's stance is planned (walk.hpp): the rotation procedure, or the earlier twist
  // planner, for comparison. No effect on straight walks.
  RotationPath rotation_path = RotationPath::thesis;
  // Stance plans to run instead of plan_leg's (what-if runs, tests); empty: plan_leg's.
  std::optional<std::array<LegPlan, kLegCount>> plans;
  bool valid(std::string* why) const;
};

struct TraceRow {
  double t;              // s
  Eigen::Vector3d base;  // m, world
  Eigen::Vector3d rpy;   // rad, roll pitch yaw (yaw unwrapped)
  Eigen::Vector3d gyro;  // rad/s, body frame
  std::array<bool, kLegCount> contact;
  std::vector<double> q, tau;  // 24 each, leg order L1..R4 x (hip yaw, hip pitch, knee)
  // The controller's phase of each leg in this step (true: stance), as slip_ratio counts it: a
  // foot counts towards slip while in contact and in stance, not while dragged in swing.
  std::array<bool, kLegCount> stance{};
};

struct RolloutResult {
  bool feasible = true;
  std::string reason;  // why infeasible
  double seconds = 0;  // simulated time actually run
  // Straight walks are judged by forward_m, lateral_m and heading_deg; for a turning walk these
  // (along and across the initial heading) mean little: judge it by yaw_change_deg against
  // yaw_commanded_deg and by path_radius_error_m.
  double forward_m = 0;          // displacement along the commanded direction (thesis's Y)
  double lateral_m = 0;          // across it, positive to the left (thesis's X)
  double heading_deg = 0;        // direction of the displacement, CCW from body +x at t = 0
  double yaw_change_deg = 0;     // final minus initial yaw: the yaw achieved
  double yaw_commanded_deg = 0;  // turn_rate x seconds run
  // Turning walks: the commanded body path is the circle of radius speed / |turn_rate| about
  // the turning centre at t = 0 (turning_centre, walk.hpp, placed in the world at the start
  // pose); this is the body centre's final distance from that centre minus that radius
  // (> 0 outside, < 0 inside; |error| = the drift from the commanded path). Turning on the spot
  // (radius 0) it is the distance moved. NaN for a straight walk (lateral_m is its drift).
  double path_radius_error_m = 0;
  double rotation_deg = 0;      // rotation log: integral of |yaw rate| dt
  double gyro_deg = 0;          // gyro log: integral of (|wx|+|wy|+|wz|) dt
  double speed_mps = 0;         // forward_m / seconds
  int unreachable_updates = 0;  // leg updates skipped because IK had no solution
  double support_ratio = 0;     // share of steps with the COM over the support polygon
  // Foot slip: over the control steps in which a stance foot stays in contact, the summed
  // horizontal travel of the foot divided by the summed horizontal travel of the body point it
  // stood under at the step's start (the body's rigid motion, translation and rotation, carried
  // to that foot). So it means the same walking straight and turning on the spot: 0 = feet
  // fixed to the ground, 1 = feet dragged along with the body. A body point travel below 1 mm/s
  // on average counts as 1 mm/s, so a standing robot reports its foot creep.
  double slip_ratio = 0;
  int planned_overlaps = 0;  // leg pairs whose planned footprints overlap (overlapping_legs)
  std::string overlap_legs;  // those pairs, e.g. "L1-L2 L3-L4"; empty if none
  // Control steps in which the commanded footprints of two legs overlap, thesis eq. (12) checked
  // at every movement step, swing and stance (overlapping_now, walk.hpp)
  int overlap_steps = 0;
  int leg_contact_steps = 0;  // control steps in which links of two different legs touch
  std::string contact_legs;   // leg pairs seen touching, e.g. "L1-L2"; empty if none
  // Largest |hip yaw - psi| seen, measured joint angles (the hip-yaw joint angle is relative to
  // psi), degrees; and whether it left the kSectorHalfWidth sector (22.5 deg).
  double max_sector_deg = 0;
  bool left_sector = false;
  double max_torque_nm = 0;      // largest servo torque seen
  long torque_reversals = 0;     // World::torque_reversals over the rollout (servo chatter)
  double min_body_height_m = 0;  // lowest base height seen
  std::vector<TraceRow> trace;
};

RolloutResult run_walk(const Robot& robot, const WalkParams& params,
                       const RolloutOptions& options = {});

// Thesis eq. (19): 1000 Y - (10 X)^2 - rotation - gyro / 2 (metres and degrees).
double thesis_fitness(double forward_m, double lateral_m, double rotation_deg, double gyro_deg);

}  // namespace gaitlab::steve
