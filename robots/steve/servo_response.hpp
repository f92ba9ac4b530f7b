#pragma once
// The servo model's step response, stall torque and standing errors, measured in Bullet on the
// real STEVE model (core/physics World, robots/steve/steve.urdf), to set beside the MG996R
// datasheet (robots/steve/README.md, "Servo response beside the MG996R"). `gaitlab servo` prints
// these figures. The servo is core/physics's explicit PD: the set point slews towards the target
// at the URDF velocity limit, tau = clamp(kp (set - q) - kd qd, +-effort).
//
// Set-ups (all on the ground plane, default PhysicsOptions unless given):
// - step: the robot stands on its other seven legs in the standing pose; the tested leg's knee
//   is folded (by default to its limit, -2.6 rad, which lifts the foot clear at hip pitch 0) and
//   its hip pitch is commanded from 0 to +step (up, against gravity) and back to 0 (down).
//   Not the straight leg: held in the air with its knee opened past about -60 deg, the explicit
//   PD at the default 2 sub-steps chatters (knee and hip pitch bang between +-effort), which
//   `hold_torque_span_nm` shows (robots/steve/README.md gives the figures).
// - stall: the robot stands on eight feet and the tested leg's hip pitch is commanded
//   stall_command below its standing angle, pressing the foot into the ground, which blocks it.
// - standing: the robot stands on eight feet, every servo holding the standing pose.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/physics.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab::steve {

struct ServoResponseOptions {
  int leg = 0;                                          // tested leg, 0..7 (L1..R4)
  double step = 3.14159265358979323846 / 3.0;           // rad, hip-pitch step (60 deg)
  double band = 2.0 * 3.14159265358979323846 / 180.0;   // rad, "within" the target (2 deg)
  double stall_command = 3.14159265358979323846 / 6.0;  // rad below standing, pressing down
  double knee = NAN;      // rad, the tested leg's knee during the step; NaN: its lower limit
  double settle_s = 1.0;  // s of standing (and of each pose change) before a measurement
  double window_s = 1.0;  // s recorded after each step command and held against the stall
  PhysicsOptions physics;
  bool valid(std::string* why) const;
};

// One physics step of a recorded step response.
struct ServoSample {
  double t;    // s since the command
  double q;    // rad, measured joint angle
  double tau;  // N m, applied by the servo in that step
};

struct ServoStep {
  double from_rad = 0, to_rad = 0;  // commanded start and target
  // |step| / velocity limit: the set point alone takes this long, so no response is faster.
  double slew_s = 0;
  double reach_s = 0;          // first sample within `band` of the target (NaN: never)
  double settle_s = 0;         // from then on within `band` to the window's end (NaN: never)
  double overshoot_deg = 0;    // largest excursion past the target, >= 0
  double final_error_deg = 0;  // q - target at the window's end
  double peak_torque_nm = 0;   // largest |tau| during the window
  bool foot_in_air = false;    // the tested foot touched nothing before and after the up step
  // Largest span (max - min) of the tested leg's hip-pitch or knee torque over the last 0.25 s
  // before the command, N m: ~0 when the servos hold still, ~2 x effort when they chatter.
  double hold_torque_span_nm = 0;
  std::vector<ServoSample> samples;  // every physics step of the window
};

struct ServoStall {
  double target_rad = 0;   // commanded hip pitch
  double error_deg = 0;    // q - target after window_s of pushing
  double torque_nm = 0;    // tau applied then (signed)
  double speed_degps = 0;  // joint speed then: ~0 when blocked
  bool foot_on_ground = false;
};

struct JointHold {
  std::string joint;     // URDF joint name
  double error_deg = 0;  // q - target after settle_s of standing
  double torque_nm = 0;  // tau the servo applies to hold it
};

struct ServoResponse {
  double kp = 0, kd = 0;      // the servo model's gains (PhysicsOptions)
  double effort_nm = 0;       // the tested hip pitch's torque limit (URDF)
  double velocity_radps = 0;  // its velocity limit (URDF)
  double sample_s = 0;        // physics step: the time resolution of the step figures
  double knee_rad = 0;        // the tested leg's knee during the step
  ServoStep up, down;         // the step out (against gravity) and back
  ServoStall stall;
  std::vector<JointHold> standing;  // every revolute joint, physics order
};

// Runs the three set-ups. InputError for invalid options; std::runtime_error if the physics
// blows up.
ServoResponse measure_servo_response(const Robot& robot, const ServoResponseOptions& options = {});

// Servo chatter in a walk: run_walk's loop (same start, controller, targets and physics; no
// metrics, and it runs the whole time even where run_walk would stop a failed walk), reading
// every servo's torque at every physics step, which World::step does not show. A reversal is
// one joint's torque going from beyond +threshold to beyond -threshold, or back, between two
// consecutive physics steps: the explicit PD banging between its limits.
struct WalkChatter {
  long reversals = 0;              // over every joint and physics step
  long swing_reversals = 0;        // of those, on legs the controller had in swing
  std::array<long, 3> by_joint{};  // hip yaw, hip pitch, knee (summed over legs)
  long joint_steps = 0;            // joints x physics steps observed
  double forward_m = 0;            // displacement along the commanded direction
};
WalkChatter count_torque_reversals(const Robot& robot, const WalkParams& params,
                                   const PhysicsOptions& physics = {}, double seconds = 5.0,
                                   double threshold = 0.5);

}  // namespace gaitlab::steve
