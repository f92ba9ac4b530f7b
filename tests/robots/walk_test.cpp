// The walk controller: presets, phase structure, the start/stop point search, rollouts.
#include "robots/steve/walk.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/rng.hpp"
#include "robots/steve/rollout.hpp"
#include "tests/temp_path.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

namespace {
const Robot& robot() {
  static auto r = Robot::load();
  return *r;
}
constexpr double kUnit = 5.0 / 720.0;

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = gaitlab::testing::temp_path(name);
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST(Walk, PresetsMatchTheThesisPhaseStructure) {
  const auto basic = gait_preset("basic", robot().kinematics());
  const auto tripod = gait_preset("tripod", robot().kinematics());
  // Basic: swing 40, swings 45 units apart -> never more than one leg in the air, and for 40 of
  // every 45 units exactly one.
  int one = 0;
  for (int u = 0; u < 360; ++u) {
    int swinging = 0;
    for (int i = 0; i < kLegCount; ++i) {
      const double phase = std::fmod(u - basic.swing_start[i] + 360.0, 360.0);
      swinging += phase < basic.swing_duration[i];
    }
    EXPECT_LE(swinging, 1) << "unit " << u;
    one += swinging == 1;
  }
  EXPECT_EQ(one, 8 * 40);
  // Tripod: swing = stance = 180; {L1,R2,L3,R4} and {R1,L2,R3,L4} alternate.
  for (int i = 0; i < kLegCount; ++i) EXPECT_EQ(tripod.swing_duration[i], 180.0);
  for (int i : {0, 5, 2, 7}) EXPECT_EQ(tripod.swing_start[i], 0.0);
  for (int i : {4, 1, 6, 3}) EXPECT_EQ(tripod.swing_start[i], 180.0);
}

TEST(Walk, ControllerKeepsFourFeetInStanceInTheTripod) {
  const auto p = gait_preset("tripod", robot().kinematics());
  WalkController c(robot().kinematics(), p, kUnit);
  auto q = c.initial_angles();
  for (int k = 0; k < 720; ++k) {
    c.step(q, q);
    int stance = 0;
    for (bool s : c.stance()) stance += s;
    EXPECT_EQ(stance, 4) << "unit " << k;
  }
}

// The thesis's tripod trains its swing while swing and stance stay equal (thesis.md line 661):
// a longer cycle lengthens both halves, the phase pattern stays, and the walk still walks.
TEST(Walk, ALongerCycleLengthensSwingAndStanceAlike) {
  for (double steps : {240.0, 360.0, 480.0}) {
    auto p = gait_preset("tripod", robot().kinematics());
    p.cycle_steps = steps;
    WalkController c(robot().kinematics(), p, kUnit);
    auto q = c.initial_angles();
    int swing_steps = 0, stance_steps = 0;
    for (int k = 0; k < static_cast<int>(steps); ++k) {
      c.step(q, q);
      int stance = 0;
      for (bool s : c.stance()) stance += s;
      ASSERT_EQ(stance, 4) << steps << " steps, step " << k;
      (c.stance()[0] ? stance_steps : swing_steps) += 1;
    }
    EXPECT_EQ(swing_steps, steps / 2) << steps;
    EXPECT_EQ(stance_steps, steps / 2) << steps;
    const auto r = run_walk(robot(), p);
    EXPECT_TRUE(r.feasible) << steps << ": " << r.reason;
    // The commanded 0.05 m/s needs a longer stride in a longer stance, not a faster walk.
    EXPECT_NEAR(r.speed_mps, p.speed, 0.3 * p.speed) << steps;
  }
  auto bad = gait_preset("tripod", robot().kinematics());
  bad.cycle_steps = 1;
  std::string why;
  EXPECT_FALSE(bad.valid(&why));
  EXPECT_NE(why.find("cycle_steps"), std::string::npos) << why;
}

TEST(Walk, StartStopPointsAreValidAndInsideTheirSectors) {
  for (auto gait : {"basic", "tripod"}) {
    const auto p = gait_preset(gait, robot().kinematics());
    for (int i = 0; i < kLegCount; ++i) {
      const auto& leg = robot().kinematics().leg(i);
      const auto plan = plan_leg(leg, p, i, kUnit);
      ASSERT_TRUE(plan.valid) << gait << " " << leg.name;
      EXPECT_TRUE(in_sector(leg, plan.start));
      EXPECT_TRUE(in_sector(leg, plan.stop));
      EXPECT_TRUE(leg_ik(leg, body_to_leg(leg, plan.start)).has_value());
      EXPECT_TRUE(leg_ik(leg, body_to_leg(leg, plan.stop)).has_value());
      // Stance runs against the walk direction (+x): the start point is ahead of the stop point.
      EXPECT_GT(plan.start.x(), plan.stop.x());
    }
  }
}

TEST(Walk, SearchMovesAnOutOfSectorPointOntoTheBoundary) {
  auto p = gait_preset("basic", robot().kinematics());
  p.looking_distance = 0.15;  // looks far ahead: the start point leaves the sector
  const auto& leg = robot().kinematics().leg(2);
  const auto plan = plan_leg(leg, p, 2, kUnit);
  EXPECT_GT(plan.moves, 0);
  ASSERT_TRUE(plan.valid);
  const Eigen::Vector3d d = plan.start - leg.mount;
  const double off = std::remainder(std::atan2(d.y(), d.x()) - leg.psi, 2 * M_PI);
  EXPECT_NEAR(std::abs(off), kSectorHalfWidth, 1e-9);
}

TEST(Walk, TooLongAStanceShiftsWholeSoEveryFootKeepsItsStride) {
  // Tripod at 0.13 m/s: a 0.163 m stride. The middle legs' sectors are too narrow for it at
  // their start coordinates; the planner translates their whole stance outward instead of
  // shortening it (the thesis's point moves), so no leg needs an end correction.
  auto p = gait_preset("tripod", robot().kinematics());
  p.speed = 0.13;
  const double stride = p.speed * 180 * kUnit;
  int shifted = 0;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& leg = robot().kinematics().leg(i);
    const auto plan = plan_leg(leg, p, i, kUnit);
    ASSERT_TRUE(plan.valid) << leg.name;
    EXPECT_EQ(plan.moves, 0) << leg.name;
    EXPECT_EQ(plan.stance_units, 180.0) << leg.name;
    EXPECT_NEAR((plan.start - plan.stop).norm(), stride, 1e-12) << leg.name;
    EXPECT_TRUE(plan.correction.isZero()) << leg.name;
    EXPECT_LE(plan.shift.norm(), 0.04 + 1e-12) << leg.name;
    shifted += plan.shift.norm() > 0.01;
  }
  EXPECT_GE(shifted, 4);  // at least the four middle legs moved outward
}

TEST(Walk, EveryStanceFootMovesAtTheCommandedRate) {
  // No foot in stance moves slower than the others (which would make it slide): at speeds past
  // the legs' reach, a leg lifts off early instead. Dry run: the sensors read the targets.
  for (auto gait : {"basic", "tripod"})
    for (double speed : {0.05, 0.1, 0.15, 0.2, 0.25}) {
      auto p = gait_preset(gait, robot().kinematics());
      p.speed = speed;
      WalkController c(robot().kinematics(), p, kUnit);
      auto q = c.initial_angles();
      auto before = c.foot_targets();
      auto was_stance = c.stance();
      int early = 0;
      for (int i = 0; i < kLegCount; ++i)
        early += c.plans()[i].stance_units < 360 - p.swing_duration[i];
      for (int k = 0; k < 720; ++k) {
        c.step(q, q);
        for (int i = 0; i < kLegCount; ++i)
          if (was_stance[i] && c.stance()[i]) {
            ASSERT_NEAR((c.foot_targets()[i] - before[i]).norm(), speed * kUnit, 1e-12)
                << gait << " " << speed << " leg " << i << " unit " << k;
          }
        before = c.foot_targets();
        was_stance = c.stance();
      }
      if (speed >= 0.2) {
        EXPECT_GT(early, 0) << gait << " " << speed;
      }
      if (speed <= 0.05) {
        EXPECT_EQ(early, 0) << gait << " " << speed;
      }
      // Swings that cannot lift their full height lift less: no frozen legs.
      EXPECT_EQ(c.unreachable_updates(), 0) << gait << " " << speed;
    }
}

TEST(Walk, BasicAndTripodWalkForwardSteadily) {
  for (auto gait : {"basic", "tripod"}) {
    const auto p = gait_preset(gait, robot().kinematics());
    const auto r = run_walk(robot(), p);
    EXPECT_TRUE(r.feasible) << gait << ": " << r.reason;
    // "Slow but steady": most of the commanded speed, little drift or turning.
    EXPECT_GT(r.speed_mps, 0.7 * p.speed) << gait;
    EXPECT_LT(std::abs(r.lateral_m), 0.05 * r.forward_m) << gait;
    EXPECT_LT(std::abs(r.yaw_change_deg), 5.0) << gait;
    EXPECT_GT(r.support_ratio, 0.9) << gait;
    EXPECT_LT(r.slip_ratio, 0.2) << gait;
  }
}

TEST(Walk, WalksInAnyDirection) {
  for (auto gait : {"basic", "tripod"})
    for (double deg : {0.0, 45.0, 90.0, 180.0, 270.0}) {
      auto p = gait_preset(gait, robot().kinematics());
      p.direction = deg * M_PI / 180;
      const auto r = run_walk(robot(), p);
      ASSERT_TRUE(r.feasible) << gait << " " << deg << ": " << r.reason;
      EXPECT_GT(r.forward_m, 0.1) << gait << " " << deg;
      EXPECT_NEAR(std::remainder(r.heading_deg - deg, 360.0), 0.0, 10.0) << gait << " " << deg;
    }
}

TEST(Walk, TurnsOnTheSpotAndWhileWalking) {
  // As `gaitlab walk --speed 0 --turn 10` for 5 s: 50 degrees of yaw, within 10.
  for (auto gait : {"basic", "tripod"}) {
    auto p = gait_preset(gait, robot().kinematics());
    p.speed = 0;
    p.turn_rate = 10 * M_PI / 180;
    const auto spin = run_walk(robot(), p);
    ASSERT_TRUE(spin.feasible) << spin.reason;
    EXPECT_NEAR(spin.yaw_change_deg, 50.0, 10.0) << gait;
    EXPECT_LT(std::hypot(spin.forward_m, spin.lateral_m), 0.05) << gait;
  }
  auto p = gait_preset("tripod", robot().kinematics());
  p.turn_rate = -10 * M_PI / 180;
  const auto arc = run_walk(robot(), p);
  ASSERT_TRUE(arc.feasible) << arc.reason;
  EXPECT_LT(arc.yaw_change_deg, -25.0);
  EXPECT_GT(arc.forward_m, 0.1);
}

TEST(Walk, SwingFollowsTheEllipseOfEquation13) {
  // Ideal tracking (measured = commanded): the swing of leg L1 rises from and returns to walk
  // height, peaking at ratio x half the chord from lift-off to the start point (eq. 13).
  auto p = gait_preset("basic", robot().kinematics());
  p.ellipse_ratio = 0.8;
  WalkController c(robot().kinematics(), p, kUnit);
  auto q = c.initial_angles();
  const int leg = 0;  // L1 swings at units 270..309
  double peak = -1, liftoff_z = 0, land_z = 0;
  Eigen::Vector3d liftoff = Eigen::Vector3d::Zero();
  for (int k = 0; k < 720; ++k) {
    const bool was_stance = c.stance()[leg];
    const Eigen::Vector3d before = foot_body(robot().kinematics().leg(leg), q[leg]);
    c.step(q, q);
    if (was_stance && !c.stance()[leg]) liftoff = before, liftoff_z = before.z();
    if (!c.stance()[leg]) peak = std::max(peak, c.foot_targets()[leg].z() + p.walk_height);
    if (!was_stance && c.stance()[leg]) land_z = c.foot_targets()[leg].z();
    if (k > 360 && c.stance()[leg] && peak > 0) break;
  }
  const double half_chord = 0.5 * (c.plans()[leg].start - liftoff).head<2>().norm();
  EXPECT_NEAR(liftoff_z, -p.walk_height, 1e-9);
  EXPECT_NEAR(land_z, -p.walk_height, 1e-9);
  EXPECT_NEAR(peak, std::max(0.01, p.ellipse_ratio * half_chord), 2e-3);
  EXPECT_GT(peak, 0.02);
}

TEST(Walk, RolloutIsDeterministic) {
  const auto p = gait_preset("basic", robot().kinematics());
  const auto a = run_walk(robot(), p), b = run_walk(robot(), p);
  EXPECT_EQ(a.forward_m, b.forward_m);
  EXPECT_EQ(a.gyro_deg, b.gyro_deg);
  EXPECT_EQ(a.rotation_deg, b.rotation_deg);
}

TEST(Walk, ThesisFitnessReproducesTheThesisColumn) {
  // eq. (19) on the thesis's own rows. The table prints Y to 0.1 mm, so 1000 Y carries +-0.05.
  const auto t = read_csv(source_path("data/reference/thesis_table.csv"));
  ASSERT_EQ(t.rows.size(), 4u);
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    EXPECT_NEAR(
        thesis_fitness(t.number(i, t.column("forward_m")), t.number(i, t.column("lateral_m")),
                       t.number(i, t.column("rotation_deg")), t.number(i, t.column("gyro_deg"))),
        t.number(i, t.column("fitness")), 0.05)
        << t.rows[i][0];
}

TEST(Walk, ParamsTextParsesLikeTheFileAndRejectsWhatTomlppCannotParseSafely) {
  const auto p = gait_preset("basic", robot().kinematics());
  const auto q = parse_walk_params(to_toml(p), "text");
  for (auto& n : WalkParams::names()) EXPECT_EQ(p.get(n), q.get(n)) << n;
  EXPECT_EQ(parse_walk_params("description = \"caf\xc3\xa9\"\nspeed = 0.07\n", "t", &p).speed,
            0.07);
  // Found by tests/fuzz/params_fuzz: toml++ 3.3 reached __builtin_unreachable on these and, in
  // the release build, accepted the first one as valid.
  for (const char* text : {"description = \"\"\"\\\n\xc2\xa7\"\"\"\n", "speed = 0.05\xc3\xa9\n"}) {
    try {
      parse_walk_params(text, "fuzz.toml", &p);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("walk parameters 'fuzz.toml': line "), std::string::npos)
          << e.what();
    }
  }
}

TEST(Walk, ToTomlEscapesTheName) {
  // Found by tests/fuzz/params_fuzz's read-back property: the name was written unescaped.
  auto p = gait_preset("basic", robot().kinematics());
  for (const std::string name : {"a\"b", "two\nlines", "back\\slash", "caf\xc3\xa9"}) {
    p.gait = name;
    EXPECT_EQ(parse_walk_params(to_toml(p), "to_toml").gait, name);
  }
}

TEST(Walk, ToTomlWritesWholeNumbersPastInt64AsFloats) {
  // Found by params_fuzz: a whole-number double past int64 was written as integer digits, which
  // TOML cannot read back.
  auto p = gait_preset("basic", robot().kinematics());
  for (double v : {-9223372036854775808.0, 9.2233720368547758e19, 1e300, 40.0, -0.5}) {
    p.looking_distance = v;
    EXPECT_EQ(parse_walk_params(to_toml(p), "to_toml").looking_distance, v) << v;
  }
}

TEST(Walk, ParamsFileRoundTripsAndRejectsBadInput) {
  const auto p = gait_preset("basic", robot().kinematics());
  const auto path = temp_file("round.toml", to_toml(p));
  const auto q = load_walk_params(path);
  for (auto& n : WalkParams::names()) EXPECT_EQ(p.get(n), q.get(n)) << n;
  EXPECT_THROW(load_walk_params(temp_file("bad1.toml", "speed = \"fast\"\n"), &p), InputError);
  EXPECT_THROW(load_walk_params(temp_file("bad2.toml", "sped = 0.1\n"), &p), InputError);
  EXPECT_THROW(load_walk_params(temp_file("bad3.toml", "speed = nan\n"), &p), InputError);
  EXPECT_THROW(load_walk_params(temp_file("bad4.toml", "[swing_start]\nL9 = 3\n"), &p), InputError);
  EXPECT_THROW(load_walk_params(temp_file("bad5.toml", "speed = [\n"), &p), InputError);
  EXPECT_THROW(load_walk_params("/nonexistent/walk.toml", &p), InputError);
  EXPECT_THROW(gait_preset("hexapod", robot().kinematics()), InputError);
  try {
    // Every bad field in one error: an unknown name, a wrong type, NaN and an out-of-range value.
    load_walk_params(temp_file("bad6.toml",
                               "swing_duration = 400\nsped = 1\nwalk_height = "
                               "\"low\"\nellipse_ratio = nan\n"),
                     &p);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (auto field : {"swing_duration.L1", "'sped'", "'walk_height'", "ellipse_ratio"})
      EXPECT_NE(m.find(field), std::string::npos) << field << " in: " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);  // one line
  }
}

namespace {
// Basic walk standing in place (speed 0) with L1's and L2's feet planned across each other: L1
// at +40 deg from its sector centre (towards L2), L2 at -40 deg (towards L1), both 0.15 m out.
// The params cannot produce this (plan_leg moves points into their sectors), so the plans are
// given.
std::pair<WalkParams, std::array<LegPlan, kLegCount>> crossed_l1_l2() {
  auto p = gait_preset("basic", robot().kinematics());
  p.speed = 0;
  std::array<LegPlan, kLegCount> plans;
  for (int i = 0; i < kLegCount; ++i) plans[i] = plan_leg(robot().kinematics().leg(i), p, i, kUnit);
  for (auto [leg, yaw] : {std::pair{0, 40.0}, std::pair{1, -40.0}}) {
    const auto& g = robot().kinematics().leg(leg);
    const double a = yaw * M_PI / 180;
    plans[leg].start = plans[leg].stop =
        leg_to_body(g, Eigen::Vector3d(0.15 * std::cos(a), 0.15 * std::sin(a), -p.walk_height));
  }
  return {p, plans};
}
}  // namespace

TEST(Walk, PlannerFlagsOverlappingLegFootprints) {
  const auto& m = robot().kinematics();
  // The presets' own plans, straight and turning, keep clear of each other.
  for (auto gait : {"basic", "tripod"})
    for (double turn : {0.0, 10.0}) {
      auto p = gait_preset(gait, m);
      p.turn_rate = turn * M_PI / 180;
      WalkController c(m, p, kUnit);
      EXPECT_TRUE(c.overlaps().empty()) << gait << " " << turn;
    }
  // Crossed plans: L1-L2 and only that pair; both plans become invalid.
  const auto [p, plans] = crossed_l1_l2();
  const auto o = overlapping_legs(m, p, plans, kUnit);
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0], std::make_pair(0, 1));
  WalkController c(m, p, kUnit, &plans);
  EXPECT_EQ(c.overlaps(), o);
  EXPECT_FALSE(c.plans()[0].valid);
  EXPECT_FALSE(c.plans()[1].valid);
  EXPECT_TRUE(c.plans()[2].valid);
  // Start coordinates put into the neighbour's sector are moved back by the sector search, so
  // from params alone the planner produces no overlap (the check is a second guard).
  auto bad = gait_preset("basic", m);
  bad.start[0] = bad.start[1];
  EXPECT_TRUE(WalkController(m, bad, kUnit).overlaps().empty());
}

// Eq. (12), checked at every movement step (thesis.md lines 278-300): the presets' walks never
// bring two footprints together; L1 planned to start its stance across L2's footprint, and to
// swing back there, is caught overlapping L2 both in stance and in swing, and only near there.
TEST(Walk, EquationTwelveCatchesLegsCrossingInSwingAndInStance) {
  const auto& m = robot().kinematics();
  for (auto gait : {"basic", "tripod"}) {
    WalkController c(m, gait_preset(gait, m), kUnit);
    auto q = c.initial_angles();
    for (int k = 0; k < 720; ++k) c.step(q, q);
    EXPECT_EQ(c.overlap_steps(), 0) << gait;
  }
  auto p = gait_preset("basic", m);
  p.speed = 0;
  std::array<LegPlan, kLegCount> plans;
  for (int i = 0; i < kLegCount; ++i) plans[i] = plan_leg(m.leg(i), p, i, kUnit);
  // L2 stands 20 deg towards L1. L1's stance starts 40 deg towards L2 (as crossed_l1_l2 has it)
  // and runs back to its own standing point as a moved stop point; its swing then returns from
  // there across to its start.
  const auto [crossed_p, crossed] = crossed_l1_l2();
  const double towards = -20 * M_PI / 180;  // L2 a little towards L1, clear of L1's own point
  plans[1].start = plans[1].stop = leg_to_body(
      m.leg(1),
      Eigen::Vector3d(0.15 * std::cos(towards), 0.15 * std::sin(towards), -p.walk_height));
  plans[0].start = crossed[0].start;
  plans[0].stop = leg_to_body(m.leg(0), kStandingFootLeg);
  plans[0].correction = plans[0].stop - plans[0].start;
  plans[0].moves = 1;
  WalkController c(m, p, kUnit, &plans);
  ASSERT_TRUE(c.overlaps().empty() || c.overlaps().front() == std::make_pair(0, 1));
  auto q = c.initial_angles();
  int in_stance = 0, in_swing = 0, others = 0;
  for (int k = 0; k < 720; ++k) {
    c.step(q, q);
    for (auto pair : c.overlaps_now()) {
      if (pair != std::make_pair(0, 1)) {
        ++others;
        continue;
      }
      (c.stance()[0] ? in_stance : in_swing)++;
    }
  }
  EXPECT_GT(in_stance, 10);
  EXPECT_GT(in_swing, 0);
  EXPECT_EQ(others, 0);
  EXPECT_EQ(c.overlap_steps(), in_stance + in_swing);
  EXPECT_LT(c.overlap_steps(), 600) << "L1 at its own point should clear L2";
  // The pure check on hand-placed feet: crossed L1 and L2 overlap, the standing pose does not.
  std::array<Eigen::Vector3d, kLegCount> feet;
  for (int i = 0; i < kLegCount; ++i) feet[i] = leg_to_body(m.leg(i), kStandingFootLeg);
  EXPECT_TRUE(overlapping_now(m, feet).empty());
  feet[0] = crossed[0].start;
  feet[1] = crossed[1].start;
  EXPECT_EQ(overlapping_now(m, feet), (std::vector<std::pair<int, int>>{{0, 1}}));
}

TEST(Walk, RolloutMeasuresLegContactAndSectorExcursion) {
  const auto [p, plans] = crossed_l1_l2();
  RolloutOptions o;
  o.plans = plans;
  // Rejected before the physics runs, by default.
  const auto rejected = run_walk(robot(), p, o);
  EXPECT_FALSE(rejected.feasible);
  EXPECT_EQ(rejected.seconds, 0.0);
  EXPECT_EQ(rejected.planned_overlaps, 1);
  EXPECT_EQ(rejected.overlap_legs, "L1-L2");
  EXPECT_NE(rejected.reason.find("L1-L2"), std::string::npos);
  // Run anyway: the links pass through each other (self-collision off) and the measure sees it.
  o.reject_overlapping_plans = false;
  const auto r = run_walk(robot(), p, o);
  EXPECT_GT(r.leg_contact_steps, 100) << r.reason;
  EXPECT_EQ(r.contact_legs, "L1-L2");
  EXPECT_GT(r.max_sector_deg, 35.0);
  EXPECT_TRUE(r.left_sector);
  // The presets' walks: no leg contact, hip yaw within a degree of the sector edge.
  for (auto gait : {"basic", "tripod"}) {
    const auto w = run_walk(robot(), gait_preset(gait, robot().kinematics()));
    EXPECT_EQ(w.leg_contact_steps, 0) << gait;
    EXPECT_EQ(w.contact_legs, "") << gait;
    EXPECT_LT(w.max_sector_deg, 23.5) << gait;
    EXPECT_GT(w.max_sector_deg, 10.0) << gait;  // measured, not zero
  }
}

TEST(Walk, SlipRatioOfAnOnTheSpotTurnIsSane) {
  // The feet of a turn on the spot stay put while the body turns over them: slip well under 1
  // (it read 1.3 when divided by the body centre's ~0 speed). Icy ground (friction 0.02) makes
  // the same turn's feet slide: slip at least 5 times larger. (At friction 0.05 the converged
  // friction solve lets the tripod's feet hold: slip 0.21, the turn 46 of its 50 deg.)
  for (auto gait : {"basic", "tripod"}) {
    auto p = gait_preset(gait, robot().kinematics());
    p.speed = 0;
    p.turn_rate = 10 * M_PI / 180;
    const auto turn = run_walk(robot(), p);
    ASSERT_TRUE(turn.feasible) << turn.reason;
    EXPECT_LT(turn.slip_ratio, 0.2) << gait;
    EXPECT_GT(turn.slip_ratio, 0.0) << gait;
    RolloutOptions ice;
    ice.physics.ground_friction = 0.02;
    const auto slide = run_walk(robot(), p, ice);
    EXPECT_GT(slide.slip_ratio, 0.3) << gait;
    EXPECT_GT(slide.slip_ratio, 5 * turn.slip_ratio) << gait;
  }
}

// ---- Rotation along a circular path, the procedure of thesis.md lines 434-438 (walk.hpp,
// robots/steve/README.md "Rotation path") ----

TEST(RotationPath, ArcAngleIsTurnRateTimesTime) {
  // theta = omega t. The basic gait's stance, 320 units x 5/720 s = 2.2222 s, at 20 deg/s turns
  // 20 x 2.2222 = 44.444 deg; -10 deg/s for 1.5 s turns -15 deg; no turn, no arc.
  EXPECT_NEAR(arc_angle(20 * M_PI / 180, 320 * kUnit), 44.4444444444 * M_PI / 180, 1e-10);
  EXPECT_NEAR(arc_angle(-10 * M_PI / 180, 1.5), -15 * M_PI / 180, 1e-15);
  EXPECT_EQ(arc_angle(0.0, 2.0), 0.0);
}

TEST(RotationPath, TurningCentreAndTheFootsCircle) {
  WalkParams p;
  // 0.05 m/s forward turning at 0.5 rad/s CCW: the body point left of the centre at
  // v / omega = 0.1 m stands still: C = (-v_y, v_x) / omega = (0, 0.1).
  p.speed = 0.05;
  p.turn_rate = 0.5;
  auto c = turning_centre(p);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->x(), 0.0, 1e-15);
  EXPECT_NEAR(c->y(), 0.1, 1e-15);
  // Walking left (90 deg), v = (0, 0.05): C = (-0.05, 0) / 0.5 = (-0.1, 0), behind the centre.
  p.direction = M_PI / 2;
  c = turning_centre(p);
  EXPECT_NEAR(c->x(), -0.1, 1e-15);
  EXPECT_NEAR(c->y(), 0.0, 1e-15);
  // Clockwise (omega < 0) puts it on the other side: (0.1, 0).
  p.turn_rate = -0.5;
  EXPECT_NEAR(turning_centre(p)->x(), 0.1, 1e-15);
  // On the spot the centre is the body centre; straight walks have none.
  p.speed = 0;
  EXPECT_NEAR(turning_centre(p)->norm(), 0.0, 1e-15);
  p.turn_rate = 0;
  p.speed = 0.05;
  EXPECT_FALSE(turning_centre(p).has_value());
  // A foot 0.2 m ahead of C = (0, 0.1), turned 90 deg CCW about it: 0.2 m left of C, at
  // (0, 0.3); z is kept. Turned -90 deg: (0, -0.1).
  const Eigen::Vector3d q = arc_point({0, 0.1}, {0.2, 0.1, -0.1}, M_PI / 2);
  EXPECT_NEAR((q - Eigen::Vector3d(0, 0.3, -0.1)).norm(), 0.0, 1e-15);
  const Eigen::Vector3d r = arc_point({0, 0.1}, {0.2, 0.1, -0.1}, -M_PI / 2);
  EXPECT_NEAR((r - Eigen::Vector3d(0, -0.1, -0.1)).norm(), 0.0, 1e-15);
}

TEST(RotationPath, LineCircleIntersectionInParametricForm) {
  const Eigen::Vector2d origin(0, 0), x_axis(1, 0);
  // The x axis and the circle about (3, 4) of radius 5: s^2 - 6 s + (9 + 16 - 25) = 0, so
  // s = 0 (the origin lies on the circle) and s = 6, the point (6, 0): (6-3)^2 + 4^2 = 25.
  auto s = line_circle(origin, x_axis, {3, 4}, 5);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], 0.0, 1e-12);
  EXPECT_NEAR(s[1], 6.0, 1e-12);
  // About (2, 1), radius 1: s^2 - 4 s + (5 - 1) = (s - 2)^2, tangent at (2, 0).
  s = line_circle(origin, x_axis, {2, 1}, 1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0], 2.0, 1e-12);
  // Radius 0.5: discriminant 4 - 4.75 < 0, no intersection.
  EXPECT_TRUE(line_circle(origin, x_axis, {2, 1}, 0.5).empty());
  // A slanted line: from (1, 0) along (0.6, 0.8) and the unit circle about (1, 0): s = -1, +1,
  // the points (0.4, -0.8) and (1.6, 0.8).
  s = line_circle({1, 0}, {0.6, 0.8}, {1, 0}, 1);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], -1.0, 1e-12);
  EXPECT_NEAR(s[1], 1.0, 1e-12);
}

TEST(RotationPath, RadiusSearchStopsAtTheFirstValidRadius) {
  // Valid from 0.1055 m on, from 0.100 m in 2 mm steps: 0.100, 0.102, 0.104 fail, 0.106 is the
  // first valid radius (k = 3), and the search stops there: four tries.
  std::vector<double> tried;
  auto from_01055 = [&](double r) {
    tried.push_back(r);
    return r >= 0.1055;
  };
  const auto r = grow_radius(0.100, 0.002, 20, from_01055);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(*r, 0.106, 1e-15);
  EXPECT_EQ(tried.size(), 4u);
  // Valid at once: r0 itself, one try. Never valid: r0 .. r0 + 20 steps, 21 tries, none.
  EXPECT_EQ(*grow_radius(0.3, 0.002, 20, [](double) { return true; }), 0.3);
  tried.clear();
  EXPECT_FALSE(grow_radius(0.100, 0.002, 20, [&](double x) {
                 tried.push_back(x);
                 return false;
               }).has_value());
  ASSERT_EQ(tried.size(), 21u);
  EXPECT_NEAR(tried.back(), 0.140, 1e-15);
}

namespace {
// The tripod preset turning on the spot at `deg_per_s`.
WalkParams turning_tripod(double deg_per_s) {
  auto p = gait_preset("tripod", robot().kinematics());
  p.speed = 0;
  p.turn_rate = deg_per_s * M_PI / 180;
  return p;
}
}  // namespace

// The planner on a hand-worked case: tripod on the spot at 10 deg/s, leg L1. The stance, 180
// units x 5/720 s = 1.25 s, turns theta = 12.5 deg (eq. 15) about C = (0, 0) (eq. 16). L1's start
// coordinate is mount + 0.15 m along psi = 22.5 deg: (0.1125 + 0.138582, 0.1 + 0.057403) =
// (0.251082, 0.157403), radius r0 = 0.296341 m; the search line through it along psi meets that
// circle at the start coordinate itself (eq. 17). The arc straddles it: start = R(+6.25 deg) c =
// (0.232454, 0.183802), stop = R(-6.25 deg) c = (0.266726, 0.129132), both 12.4 and -11.8 deg
// from psi seen from the mount, inside the +-22.5 deg sector and reachable: no radius growth
// (eq. 18, k = 0).
TEST(RotationPath, PlannerCentresTheArcOnTheStartCoordinate) {
  const auto p = turning_tripod(10);
  const auto plan = plan_leg(robot().kinematics().leg(0), p, 0, kUnit);
  EXPECT_TRUE(plan.valid);
  EXPECT_EQ(plan.radius_steps, 0);
  EXPECT_EQ(plan.stance_units, 180);
  EXPECT_NEAR(plan.path_radius, 0.296341, 1e-6);
  EXPECT_NEAR(plan.start.x(), 0.232454, 1e-6);
  EXPECT_NEAR(plan.start.y(), 0.183802, 1e-6);
  EXPECT_NEAR(plan.stop.x(), 0.266726, 1e-6);
  EXPECT_NEAR(plan.stop.y(), 0.129132, 1e-6);
  EXPECT_EQ(plan.start.z(), -p.walk_height);
  // The earlier twist planner started on the tangent instead, half the arc length ahead:
  // c + 0.5 x omega r0 t x tangent, off the circle (radius sqrt(r0^2 + (0.0323)^2) = 0.298 m).
  const auto twist = plan_leg(robot().kinematics().leg(0), p, 0, kUnit, RotationPath::twist);
  EXPECT_NEAR(twist.start.head<2>().norm(),
              std::hypot(0.296341, 0.5 * 12.5 * M_PI / 180 * 0.296341), 1e-6);
  EXPECT_EQ(twist.path_radius, 0.0);
}

// The radius search in the planner (line 438): where the arc at the start coordinate's radius
// leaves the sector or the reach, the radius grows in kRadiusStep steps, and the plan takes the
// first radius whose start, middle and stop are all valid (checked here with the public in_sector
// and leg_ik).
TEST(RotationPath, PlannerGrowsTheRadiusToTheFirstValidArc) {
  const auto p = turning_tripod(20);
  const double theta = arc_angle(p.turn_rate, 180 * kUnit);
  int grown = 0;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& leg = robot().kinematics().leg(i);
    const auto plan = plan_leg(leg, p, i, kUnit);
    ASSERT_GE(plan.radius_steps, 0) << kLegNames[i];
    grown += plan.radius_steps > 0;
    const Eigen::Vector3d c(p.start[i].x(), p.start[i].y(), -p.walk_height);
    const Eigen::Vector2d line(std::cos(leg.psi), std::sin(leg.psi));
    auto valid = [&](const Eigen::Vector3d& q) {
      return in_sector(leg, q) && leg_ik(leg, body_to_leg(leg, q)).has_value();
    };
    for (int k = 0; k <= plan.radius_steps; ++k) {
      const double r = c.head<2>().norm() + k * kRadiusStep;
      const auto s = line_circle(c.head<2>(), line, {0, 0}, r);
      ASSERT_FALSE(s.empty());
      const double at = std::abs(s.front()) <= std::abs(s.back()) ? s.front() : s.back();
      const Eigen::Vector3d mid = c + at * Eigen::Vector3d(line.x(), line.y(), 0);
      const Eigen::Vector3d start = arc_point({0, 0}, mid, 0.5 * theta);
      const bool ok = valid(start) && valid(arc_point({0, 0}, start, -0.5 * theta)) &&
                      valid(arc_point({0, 0}, start, -theta));
      EXPECT_EQ(ok, k == plan.radius_steps) << kLegNames[i] << " k " << k;
      if (k == plan.radius_steps) {
        EXPECT_NEAR((plan.start - start).norm(), 0.0, 1e-12) << kLegNames[i];
        EXPECT_NEAR(plan.path_radius, r, 1e-12) << kLegNames[i];
        EXPECT_NEAR((plan.stop - arc_point({0, 0}, start, -theta)).norm(), 0.0, 1e-12);
      }
    }
  }
  EXPECT_GT(grown, 0) << "no leg needed the radius search here; pick a case that does";
}

// Eq. (14) as printed (thesis.md line 414), hand-worked: bearings from +y, positive clockwise.
TEST(ThesisRotation, EquationFourteenTurnsClockwiseAboutTheOrigin) {
  const auto b = thesis_rotate({0, 1}, M_PI / 2);  // north, a quarter turn clockwise: east
  EXPECT_NEAR(b.x(), 1, 1e-15);
  EXPECT_NEAR(b.y(), 0, 1e-15);
  const auto n = thesis_rotate({3, 4}, -std::atan2(3.0, 4.0));  // back onto +y, radius kept
  EXPECT_NEAR(n.x(), 0, 1e-15);
  EXPECT_NEAR(n.y(), 5, 1e-15);
  // gaitlab's arc_point turns counter-clockwise: the same turn is a negative angle there.
  const Eigen::Vector3d q = arc_point({0, 0}, {3, 4, 0}, -0.3);
  const auto t = thesis_rotate({3, 4}, 0.3);
  EXPECT_NEAR(q.x(), t.x(), 1e-15);
  EXPECT_NEAR(q.y(), t.y(), 1e-15);
}

// Eqs. (15)-(18) (lines 421-431), corrected, on hand-worked cases; the roots as printed (with
// -m^2 for 1 + m^2 and no m in y) give no point on the circle.
TEST(ThesisRotation, EquationsFifteenToEighteenMeetTheCircle) {
  const double h = std::sqrt(0.5);
  auto near = [](const Eigen::Vector2d& a, double x, double y) {
    return std::abs(a.x() - x) < 1e-15 && std::abs(a.y() - y) < 1e-15;
  };
  auto diag = thesis_line_circle({0, 0}, M_PI / 4, 1);  // bearing 45 deg through the origin
  ASSERT_EQ(diag.size(), 2u);
  EXPECT_TRUE(near(diag[0], h, h)) << diag[0].transpose();
  EXPECT_TRUE(near(diag[1], -h, -h)) << diag[1].transpose();
  auto east = thesis_line_circle({0, 1}, M_PI / 2, 2);  // y = 1, heading east: m = 0, c = 1
  ASSERT_EQ(east.size(), 2u);
  EXPECT_NEAR(east[0].x(), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(east[0].y(), 1, 1e-15);
  EXPECT_NEAR(east[1].x(), -std::sqrt(3.0), 1e-15);
  auto north = thesis_line_circle({1, 0}, 0, 2);  // x = 1, no slope
  ASSERT_EQ(north.size(), 2u);
  EXPECT_NEAR(north[0].y(), std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(north[1].y(), -std::sqrt(3.0), 1e-15);
  EXPECT_TRUE(thesis_line_circle({3, 0}, 0, 2).empty());   // misses
  EXPECT_EQ(thesis_line_circle({2, 0}, 0, 2).size(), 1u);  // touches
  // The printed roots on the first case: x = (-m c +- sqrt(r^2 (-m^2) - c^2)) / (-m^2) with
  // m = 1, c = 0 takes the root of -1.
  EXPECT_TRUE(std::isnan(std::sqrt(1.0 * (-1.0) - 0.0)));
  // Random lines: both points on the circle and on the line, and the parametric form's points.
  Rng rng(15);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d a(rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2));
    const double bearing = rng.uniform(-M_PI, M_PI), r = rng.uniform(0.05, 0.4);
    const Eigen::Vector2d d(std::sin(bearing), std::cos(bearing));
    const auto pts = thesis_line_circle(a, bearing, r);
    const auto s = line_circle(a, d, {0, 0}, r);
    ASSERT_EQ(pts.size(), s.size());
    for (const auto& q : pts) {
      EXPECT_NEAR(q.norm(), r, 1e-12);
      EXPECT_NEAR(d.x() * (q.y() - a.y()) - d.y() * (q.x() - a.x()), 0, 1e-12);  // on the line
      const double at = (q - a).dot(d);
      EXPECT_TRUE(std::abs(at - s.front()) < 1e-9 || std::abs(at - s.back()) < 1e-9);
    }
  }
}

// The thesis's procedure (RotationPath::thesis): the arc's middle lies on the leg's sector middle
// line through its mount, on the leg's side, on the circle about the turning centre.
TEST(RotationPath, ThesisPathCentresTheArcOnTheSectorMiddleLine) {
  const auto p = turning_tripod(10);
  const double theta = arc_angle(p.turn_rate, 180 * kUnit);
  int on_line = 0;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& leg = robot().kinematics().leg(i);
    const auto plan = plan_leg(leg, p, i, kUnit, RotationPath::thesis);
    EXPECT_TRUE(plan.valid) << kLegNames[i];
    if (plan.radius_steps < 0) continue;  // no radius worked: the circle's fallback
    // Back from the start by half the arc (and the looking distance) to the middle.
    const double ahead = std::copysign(p.looking_distance / plan.path_radius, p.turn_rate);
    const Eigen::Vector3d mid = arc_point({0, 0}, plan.start, -(0.5 * theta + ahead));
    const Eigen::Vector2d rel = mid.head<2>() - leg.mount.head<2>();
    const Eigen::Vector2d line(std::cos(leg.psi), std::sin(leg.psi));
    EXPECT_NEAR(line.x() * rel.y() - line.y() * rel.x(), 0, 1e-12) << kLegNames[i];
    EXPECT_GT(rel.dot(line), 0) << kLegNames[i];
    EXPECT_NEAR(mid.head<2>().norm(), plan.path_radius, 1e-12) << kLegNames[i];
    ++on_line;
  }
  EXPECT_GT(on_line, 4);
  EXPECT_EQ(parse_rotation_path("thesis", "--rotation-path"), RotationPath::thesis);
  EXPECT_THROW(parse_rotation_path("spiral", "--rotation-path"), InputError);
}

TEST(RotationPath, StraightWalksDoNotDependOnTheRotationPath) {
  for (auto gait : {"basic", "tripod"}) {
    const auto p = gait_preset(gait, robot().kinematics());
    for (int i = 0; i < kLegCount; ++i) {
      const auto& leg = robot().kinematics().leg(i);
      const auto a = plan_leg(leg, p, i, kUnit, RotationPath::circle);
      const auto b = plan_leg(leg, p, i, kUnit, RotationPath::twist);
      const auto t = plan_leg(leg, p, i, kUnit, RotationPath::thesis);
      EXPECT_EQ(a.start, b.start);
      EXPECT_EQ(a.stop, b.stop);
      EXPECT_EQ(a.start, t.start);
      EXPECT_EQ(a.stop, t.stop);
      EXPECT_EQ(a.path_radius, 0.0);
      EXPECT_EQ(a.radius_steps, 0);
    }
  }
}

namespace {
// The mirror image (y -> -y) of a command: direction and turn negate, and each leg's phase goes
// to its mirror leg (L_k <-> R_k). The tripod's sets {L1, R2, L3, R4} and {R1, L2, R3, L4} are
// each other's mirror images, so the mirrored tripod is the tripod with its sets swapped.
WalkParams mirrored(WalkParams p) {
  p.direction = -p.direction;
  p.turn_rate = -p.turn_rate;
  for (int k = 0; k < 4; ++k) {
    std::swap(p.swing_start[k], p.swing_start[k + 4]);
    std::swap(p.swing_duration[k], p.swing_duration[k + 4]);
    std::swap(p.start[k], p.start[k + 4]);
    p.start[k].y() = -p.start[k].y();
    p.start[k + 4].y() = -p.start[k + 4].y();
  }
  return p;
}
Eigen::Vector3d flip(const Eigen::Vector3d& v) {
  return {v.x(), -v.y(), v.z()};
}
}  // namespace

// Planner, controller and IK are mirror-symmetric to rounding: a dry run (targets fed back as
// measurements) of a command and of its mirror image commands mirrored foot points at every
// step, on both rotation paths.
TEST(RotationPath, MirroredCommandPlansAndStepsMirrored) {
  auto p = gait_preset("tripod", robot().kinematics());
  p.direction = 30 * M_PI / 180;
  p.turn_rate = 20 * M_PI / 180;
  const WalkParams m = mirrored(p);
  for (auto path : {RotationPath::circle, RotationPath::twist, RotationPath::thesis}) {
    WalkController a(robot().kinematics(), p, kUnit, nullptr, path);
    WalkController b(robot().kinematics(), m, kUnit, nullptr, path);
    for (int k = 0; k < 4; ++k)
      for (auto [i, j] : {std::pair{k, k + 4}, std::pair{k + 4, k}}) {
        EXPECT_NEAR((a.plans()[i].start - flip(b.plans()[j].start)).norm(), 0, 1e-12);
        EXPECT_NEAR((a.plans()[i].stop - flip(b.plans()[j].stop)).norm(), 0, 1e-12);
        EXPECT_EQ(a.plans()[i].stance_units, b.plans()[j].stance_units);
        EXPECT_EQ(a.plans()[i].radius_steps, b.plans()[j].radius_steps);
      }
    auto qa = a.initial_angles(), qb = b.initial_angles();
    double worst = 0;
    for (int step = 0; step < 720; ++step) {
      a.step(qa, qa);
      b.step(qb, qb);
      for (int k = 0; k < 4; ++k)
        worst = std::max({worst, (a.foot_targets()[k] - flip(b.foot_targets()[k + 4])).norm(),
                          (a.foot_targets()[k + 4] - flip(b.foot_targets()[k])).norm()});
    }
    EXPECT_LT(worst, 1e-9);
  }
}

// The physics is mirror-symmetric only up to Bullet's solver order (links and contacts are
// solved L1..R4, not mirrored), so a mirrored tripod walk is mirrored within a tolerance, not
// exactly. Measured residuals (yaw sum, lateral sum, heading sum, forward difference) over
// turns of +-10/20/40 deg/s at 0 and 0.069 m/s, directions +-30/90 deg with and without a turn,
// both rotation paths: at most 0.013 deg of yaw, 0.13 mm lateral and forward, 0.033 deg of
// heading (walks that move). The tolerances are about 4x those. The preset's own -omega walk (its
// sets not swapped) is the mirror walk half a cycle later, which differs by up to 1.7 deg of yaw,
// 12.6 deg of heading and 13 mm (robots/steve/README.md): that is the gait's phase, not the
// physics.
TEST(RotationPath, MirroredTripodWalkIsMirroredWithinTolerance) {
  constexpr double kYawTolDeg = 0.05, kLateralTolM = 5e-4, kHeadingTolDeg = 0.1;
  struct Case {
    double direction_deg, turn_deg;
  };
  for (const Case c : {Case{0, 20}, Case{30, 0}, Case{30, 20}}) {
    auto p = gait_preset("tripod", robot().kinematics());
    p.direction = c.direction_deg * M_PI / 180;
    p.turn_rate = c.turn_deg * M_PI / 180;
    const auto a = run_walk(robot(), p);
    const auto b = run_walk(robot(), mirrored(p));
    ASSERT_TRUE(a.feasible && b.feasible) << a.reason << b.reason;
    const std::string what =
        "direction " + std::to_string(c.direction_deg) + " turn " + std::to_string(c.turn_deg);
    EXPECT_GT(a.forward_m, 0.1) << what;  // a real walk, so the heading means something
    EXPECT_NEAR(a.yaw_change_deg, -b.yaw_change_deg, kYawTolDeg) << what;
    EXPECT_NEAR(a.lateral_m, -b.lateral_m, kLateralTolM) << what;
    EXPECT_NEAR(a.forward_m, b.forward_m, kLateralTolM) << what;
    EXPECT_NEAR(a.heading_deg, -b.heading_deg, kHeadingTolDeg) << what;
    if (c.turn_deg != 0) {
      EXPECT_NEAR(a.path_radius_error_m, b.path_radius_error_m, kLateralTolM) << what;
    }
  }
}

// Turning walks are reported by yaw commanded against achieved and by the path-radius error.
TEST(RotationPath, RolloutReportsYawCommandedAndPathRadiusError) {
  auto p = gait_preset("tripod", robot().kinematics());
  const auto straight = run_walk(robot(), p);
  EXPECT_EQ(straight.yaw_commanded_deg, 0.0);
  EXPECT_TRUE(std::isnan(straight.path_radius_error_m));
  // On the spot the commanded path is the start point: the error is the distance moved.
  p.speed = 0;
  p.turn_rate = 10 * M_PI / 180;
  const auto spin = run_walk(robot(), p);
  ASSERT_TRUE(spin.feasible) << spin.reason;
  EXPECT_NEAR(spin.yaw_commanded_deg, 50.0, 1e-9);  // 10 deg/s x 5 s
  EXPECT_NEAR(spin.path_radius_error_m, std::hypot(spin.forward_m, spin.lateral_m), 1e-12);
  // Forward at 0.069 m/s turning 20 deg/s: the commanded circle has radius
  // 0.069 / 0.349066 = 0.197670 m about (0, 0.197670) (the body starts at yaw 0, heading +x,
  // and the displacement is (forward, lateral) in that frame).
  p.speed = 0.069;
  p.turn_rate = 20 * M_PI / 180;
  const auto arc = run_walk(robot(), p);
  ASSERT_TRUE(arc.feasible) << arc.reason;
  EXPECT_NEAR(arc.yaw_commanded_deg, 100.0, 1e-9);
  const double radius = 0.069 / (20 * M_PI / 180);
  EXPECT_NEAR(radius, 0.197670, 1e-6);
  EXPECT_NEAR(arc.path_radius_error_m, std::hypot(arc.forward_m, arc.lateral_m - radius) - radius,
              1e-9);
  EXPECT_LT(std::abs(arc.path_radius_error_m), 0.02);  // measured -0.006 m
}
