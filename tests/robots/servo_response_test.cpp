// The servo model's step response, stall torque and standing errors (robots/steve/README.md,
// "Servo response beside the MG996R"), and `gaitlab servo`.
#include "robots/steve/servo_response.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "robots/steve/rollout.hpp"
#include "tests/cli_fixture.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

const Robot& robot() {
  static auto r = Robot::load();
  return *r;
}
const ServoResponse& response() {
  static const ServoResponse r = measure_servo_response(robot());
  return r;
}
}  // namespace

// The set point slews at the velocity limit and the joint lags it, so no 60 deg step reaches
// within 2 deg sooner than (60 - 2) deg / 6 rad/s. The PD's tracking lag, (kd / kp) x 6 rad/s =
// 2.0 deg, closes at its time constant kd / kp = 5.8 ms, so settling within 2 deg by the
// datasheet's 0.17 s/60 deg plus 50 ms (the slew's 174.5 ms and over 8 time constants) is a
// generous bound. The peak torque stays under the clamp: in the air
// the slew limit, not the torque limit, sets the speed.
TEST(ServoResponse, SixtyDegreeStepIsSlewLimitedAndSettles) {
  const auto& r = response();
  const ServoResponseOptions o;
  EXPECT_DOUBLE_EQ(r.velocity_radps, 6.0);
  EXPECT_DOUBLE_EQ(r.effort_nm, 1.0);
  for (const ServoStep* s : {&r.up, &r.down}) {
    SCOPED_TRACE(s == &r.up ? "up" : "down");
    EXPECT_TRUE(s->foot_in_air);
    EXPECT_LT(s->hold_torque_span_nm, 0.01);  // the folded leg holds still before the command
    EXPECT_NEAR(std::abs(s->to_rad - s->from_rad), o.step, 1e-12);
    EXPECT_NEAR(s->slew_s, o.step / r.velocity_radps, 1e-12);
    ASSERT_TRUE(std::isfinite(s->reach_s));
    ASSERT_TRUE(std::isfinite(s->settle_s));
    EXPECT_GE(s->reach_s, (o.step - o.band) / r.velocity_radps);
    EXPECT_GE(s->settle_s, s->reach_s);
    EXPECT_LE(s->settle_s, 0.17 + 0.05);
    EXPECT_LT(s->overshoot_deg, o.band / kDeg);
    EXPECT_LT(std::abs(s->final_error_deg), 1.0);  // gravity on the folded leg over kp
    EXPECT_GT(s->peak_torque_nm, 0.0);
    EXPECT_LT(s->peak_torque_nm, r.effort_nm);
    EXPECT_EQ(s->samples.size(), static_cast<std::size_t>(std::lround(o.window_s / r.sample_s)));
  }
}

// A leg held straight in the air (the tibia's small inertia about the knee) holds still at the
// default step with the default servo, and its 60 deg step settles as the folded leg's does. The
// explicit PD at the same stiffness chatters there (knee and hip pitch bang between the torque
// limits): the reason the damping is solved with the contacts.
TEST(ServoResponse, StraightLegInTheAirHoldsStill) {
  ServoResponseOptions o;
  o.knee = 0;
  const auto r = measure_servo_response(robot(), o);
  EXPECT_TRUE(r.up.foot_in_air);
  EXPECT_LT(r.up.hold_torque_span_nm, 0.01);
  for (const ServoStep* s : {&r.up, &r.down}) {
    ASSERT_TRUE(std::isfinite(s->settle_s));
    EXPECT_LE(s->settle_s, 0.17 + 0.05);
    EXPECT_LT(s->overshoot_deg, o.band / kDeg);
  }
  o.physics.servo = PhysicsOptions::Servo::explicit_pd;
  EXPECT_GT(measure_servo_response(robot(), o).up.hold_torque_span_nm, 1.0);
}

// A foot pressed into the ground blocks the hip pitch: the servo applies exactly its clamp, the
// error stays past effort / kp (7.2 deg) and the joint does not move.
TEST(ServoResponse, StallTorqueIsTheClamp) {
  const auto& r = response();
  EXPECT_TRUE(r.stall.foot_on_ground);
  EXPECT_DOUBLE_EQ(std::abs(r.stall.torque_nm), r.effort_nm);
  EXPECT_LT(r.stall.torque_nm, 0.0);  // pushing the foot down, against the ground
  EXPECT_GT(r.stall.error_deg, r.effort_nm / r.kp / kDeg);
  EXPECT_LT(std::abs(r.stall.speed_degps), 1.0);
}

// Standing on eight feet, at rest: each servo's torque is kp times its error (the damping term
// vanishes with the joint speed), no servo is at its clamp (|error| < effort / kp = 2 deg), and
// every error stays within 0.5 deg: the stance's load over kp (measured: 0.36 deg at a hip pitch,
// 0.18 N m / 28.6 N m/rad; 1.30 deg on the explicit PD's kp 8). The body sags, so each femur
// pitches up relative to the body and each hip pitch error is positive; mirrored legs (L_i, R_i)
// hold the same errors, hip yaw mirrored. (With Bullet's 10 fixed solver iterations the hip yaws
// held up to 0.4 deg, unmirrored: the eight feet close loops through the ground and the
// unconverged solve left internal torques; PhysicsOptions::solver_iterations.)
TEST(ServoResponse, StandingErrorsAreTheLoadOverKp) {
  const auto& r = response();
  ASSERT_EQ(r.standing.size(), 24u);
  for (const auto& h : r.standing) {
    SCOPED_TRACE(h.joint);
    EXPECT_NEAR(h.torque_nm, -r.kp * h.error_deg * kDeg, 2e-3);
    EXPECT_LT(std::abs(h.error_deg), r.effort_nm / r.kp / kDeg);
    EXPECT_LT(std::abs(h.error_deg), 0.5);
  }
  for (int leg = 0; leg < 4; ++leg) {
    const auto joint = [&](int l, int j) { return r.standing[robot().joint(l, j)]; };
    SCOPED_TRACE(kLegNames[leg]);
    EXPECT_GT(joint(leg, kHipPitch).error_deg, 0.2);
    EXPECT_NEAR(joint(leg, kHipPitch).error_deg, joint(leg + 4, kHipPitch).error_deg, 0.02);
    EXPECT_NEAR(joint(leg, kKnee).error_deg, joint(leg + 4, kKnee).error_deg, 0.02);
    EXPECT_NEAR(joint(leg, kHipYaw).error_deg, -joint(leg + 4, kHipYaw).error_deg, 0.02);
  }
}

TEST(ServoResponse, IsDeterministic) {
  const auto a = measure_servo_response(robot());
  const auto& b = response();
  EXPECT_EQ(a.up.reach_s, b.up.reach_s);
  EXPECT_EQ(a.up.final_error_deg, b.up.final_error_deg);
  EXPECT_EQ(a.down.overshoot_deg, b.down.overshoot_deg);
  EXPECT_EQ(a.stall.error_deg, b.stall.error_deg);
  for (std::size_t k = 0; k < a.standing.size(); ++k)
    EXPECT_EQ(a.standing[k].error_deg, b.standing[k].error_deg);
}

TEST(ServoResponse, RefusesBadOptions) {
  ServoResponseOptions o;
  o.leg = 8;
  EXPECT_THROW(measure_servo_response(robot(), o), InputError);
  o = {};
  o.step = 0;
  EXPECT_THROW(measure_servo_response(robot(), o), InputError);
  o.step = 100 * kDeg;  // past the hip pitch's +90 deg from 0
  EXPECT_THROW(measure_servo_response(robot(), o), InputError);
  o = {};
  o.knee = -3.0;  // past the knee's -2.6 rad limit
  EXPECT_THROW(measure_servo_response(robot(), o), InputError);
  o = {};
  o.physics.substeps = 0;
  EXPECT_THROW(measure_servo_response(robot(), o), InputError);
}

// The chatter count steps the walk exactly as run_walk does: the same final displacement, bit
// for bit, on a calm walk and on a chattering one.
TEST(WalkChatter, StepsTheWalkAsRunWalkDoes) {
  auto fast = gait_preset("tripod", robot().kinematics());
  fast.speed = 0.15;
  for (const auto& p : {gait_preset("basic", robot().kinematics()), fast}) {
    SCOPED_TRACE(p.gait + " at " + std::to_string(p.speed));
    const auto c = count_torque_reversals(robot(), p);
    EXPECT_EQ(c.forward_m, run_walk(robot(), p).forward_m);
    EXPECT_EQ(c.joint_steps, 24L * 720 * PhysicsOptions{}.substeps);
  }
}

// The presets' servos never bang between their limits, nor does the tripod pushed to 0.15 m/s,
// which swings with its knees opened; the explicit PD at the same stiffness chatters there.
TEST(WalkChatter, NoWalkChattersOnTheDefaultServo) {
  for (const char* gait : {"basic", "tripod"})
    EXPECT_EQ(count_torque_reversals(robot(), gait_preset(gait, robot().kinematics())).reversals, 0)
        << gait;
  auto fast = gait_preset("tripod", robot().kinematics());
  fast.speed = 0.15;
  EXPECT_EQ(count_torque_reversals(robot(), fast).reversals, 0);
  PhysicsOptions explicit_pd;
  explicit_pd.servo = PhysicsOptions::Servo::explicit_pd;
  const auto two = count_torque_reversals(robot(), fast, explicit_pd);
  EXPECT_GT(two.reversals, 100);
  EXPECT_EQ(two.reversals, two.by_joint[0] + two.by_joint[1] + two.by_joint[2]);
  EXPECT_LE(two.swing_reversals, two.reversals);
}

TEST(WalkChatter, RefusesBadOptions) {
  const auto p = gait_preset("basic", robot().kinematics());
  EXPECT_THROW(count_torque_reversals(robot(), p, {}, 0.0), InputError);
  EXPECT_THROW(count_torque_reversals(robot(), p, {}, 5.0, 0.0), InputError);
  PhysicsOptions bad;
  bad.substeps = 0;
  EXPECT_THROW(count_torque_reversals(robot(), p, bad), InputError);
}

namespace {
class ServoCli : public gaitlab::testing::CliTest {};
}  // namespace

TEST_F(ServoCli, JsonCarriesTheFiguresAndTheDatasheet) {
  const auto j = run_json("servo");
  ASSERT_TRUE(j.contains("step_up"));
  EXPECT_GE(j["step_up"]["reach_s"].get<double>(), (60.0 - 2.0) * kDeg / 6.0);
  EXPECT_DOUBLE_EQ(std::abs(j["stall"]["torque_nm"].get<double>()), 1.0);
  EXPECT_EQ(j["standing"].size(), 24u);
  EXPECT_EQ(j["datasheet"]["source"], "TowerPro MG996R datasheet");
}

TEST_F(ServoCli, BadInputIsOneLineExitTwo) {
  expect_input_error("servo --leg X1", "--leg");
  expect_input_error("servo --knee-deg nan", "--knee-deg");
  expect_input_error("servo --knee-deg -170", "--knee-deg");
  expect_input_error("servo --urdf /dev/zero", "--urdf");
  expect_input_error("servo --bogus", "--bogus");
  expect_input_error("servo --substeps 0", "--substeps");
  expect_input_error("servo --substeps 65", "--substeps");
  expect_input_error("servo --walk hexapod", "--walk");
  expect_input_error("servo --params /dev/zero", "--params");
  write("basic.toml", "name = \"basic\"\nspeed = 0.06\n");
  expect_input_error("servo --walk tripod --params " + path("basic.toml"), "--walk");
}

TEST_F(ServoCli, WalkCountsReversalsOverTheFilesGait) {
  write("fast.toml", "name = \"tripod\"\nspeed = 0.15\n");
  const auto j = run_json("servo --params " + path("fast.toml"));
  ASSERT_TRUE(j.contains("walk"));
  EXPECT_EQ(j["walk"]["gait"], "tripod");
  EXPECT_DOUBLE_EQ(j["walk"]["speed_mps"].get<double>(), 0.15);
  EXPECT_EQ(j["walk"]["torque_reversals"].get<long>(), 0);
  EXPECT_EQ(j["walk"]["joint_steps"].get<long>(), 24L * 720 * 2);
}
