#include "objectives/gait_problem.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/paths.hpp"

using namespace gaitlab;
using namespace gaitlab::steve;

namespace {
std::shared_ptr<const Robot> robot() {
  static auto r = Robot::load();
  return r;
}
}  // namespace

// The spaces follow the thesis's protocol (thesis.md lines 542-571 for the basic walk, 655-667
// for the tripod): every hyperparameter it trained is free, direction fixed; the tripod keeps
// its start coordinates, looking distance and walk height at their defaults, which
// spaces/tripod_free.toml frees (gaitlab past the thesis, for the honest rows).
TEST(GaitProblem, SpacesFreeTheThesisHyperparametersAndFixDirection) {
  {
    GaitProblem p(robot(), "tripod", "", {"fitness"});
    const auto names = p.variable_names();
    EXPECT_EQ(names.size(), 11u);  // speed, 8 swing starts, the return-path ratio, the cycle
    EXPECT_NE(std::find(names.begin(), names.end(), "cycle_steps"), names.end());
    for (auto n : {"start.L1.x", "looking_distance", "walk_height", "swing_duration"})
      EXPECT_EQ(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  for (auto [gait, space] : {std::pair{"basic", ""}, std::pair{"tripod", "tripod_free"}}) {
    GaitProblem p(robot(), gait,
                  *space ? source_path(std::string("robots/steve/spaces/") + space + ".toml") : "",
                  {"fitness"});
    const auto names = p.variable_names();
    auto has = [&](const std::string& n) {
      return std::find(names.begin(), names.end(), n) != names.end();
    };
    for (auto n : {"speed", "swing_start.L1", "swing_start.R4", "start.L1.x", "start.R4.y",
                   "looking_distance", "walk_height", "ellipse_ratio"})
      EXPECT_TRUE(has(n)) << gait << " " << n;
    EXPECT_FALSE(has("direction"));
    // The tripod keeps swing = stance; the basic gait trains its swing time.
    EXPECT_EQ(has("swing_duration"), std::string(gait) == "basic");
  }
}

// The thesis's tripod protocol (thesis.md line 661): the swing trains, as a cycle length with
// swing = stance.
TEST(GaitProblem, TheTripodProtocolSpaceTrainsTheSwingDuration) {
  GaitProblem p(robot(), "tripod", source_path("robots/steve/spaces/tripod.toml"), {"fitness"});
  const auto names = p.variable_names();
  auto index = [&](const std::string& n) {
    return std::find(names.begin(), names.end(), n) - names.begin();
  };
  const auto k = index("cycle_steps");
  ASSERT_LT(k, static_cast<long>(names.size()));
  auto x = p.default_point();
  EXPECT_EQ(p.decode(x).cycle_steps, 360);
  x[k] = 480;
  const auto w = p.decode(x);
  // 240 control steps of swing, 240 of stance: 1.67 s each at 5/720 s a step.
  EXPECT_EQ(w.cycle_steps, 480);
  EXPECT_DOUBLE_EQ(w.swing_duration[0], 180);
  EXPECT_DOUBLE_EQ(w.cycle_unit_time(5.0 / 720.0) * w.swing_duration[0], 240 * 5.0 / 720.0);
  EXPECT_NE(p.evaluate(x).objectives[0], p.evaluate(p.default_point()).objectives[0]);
}

TEST(GaitProblem, DefaultPointDecodesToThePresetAndWalks) {
  GaitProblem p(robot(), "basic", "", {"speed", "lateral", "rotation", "gyro"});
  const auto x = p.default_point();
  const auto w = p.decode(x);
  for (auto& n : WalkParams::names()) EXPECT_EQ(w.get(n), p.preset().get(n)) << n;
  EXPECT_EQ(p.encode(w), x);
  const auto e = p.evaluate(x);
  ASSERT_TRUE(e.feasible) << e.reason;
  ASSERT_EQ(e.objectives.size(), 4u);
  EXPECT_GT(e.objectives[0], 0.03);
  EXPECT_EQ(e.metrics.size(), p.metric_names().size());
}

TEST(GaitProblem, AFallingWalkIsInfeasibleNotACrash) {
  GaitProblem p(robot(), "basic", "", {"fitness"});
  auto x = p.default_point();
  const auto names = p.variable_names();
  // The lowest walk height with the widest swing: a stance this low drags the body.
  for (std::size_t i = 0; i < x.size(); ++i)
    if (names[i] == "walk_height") x[i] = p.lower()[i];
  Evaluator ev(2);
  const auto out = ev.evaluate(p, {x, p.default_point()});
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[1].feasible);
  if (!out[0].feasible) {
    EXPECT_FALSE(out[0].reason.empty());
    EXPECT_GT(out[0].violation, 0.0);
  }
}

TEST(GaitProblem, UnknownNamesAreInputErrors) {
  EXPECT_THROW(GaitProblem(robot(), "basic", "", {"sped"}), InputError);
  EXPECT_THROW(GaitProblem(robot(), "hexapod", "", {"speed"}), InputError);
  EXPECT_THROW(GaitProblem(robot(), "basic", "/nonexistent.toml", {"speed"}), InputError);
}

// Robust over engines: each objective and each honesty metric is the worse engine's, and the
// point is feasible only where every engine walks it.
TEST(GaitProblem, RobustOverEnginesScoresTheWorstOfEach) {
  if (!engine_available(PhysicsOptions::Engine::mujoco)) GTEST_SKIP() << "no MuJoCo in this build";
  const std::vector<std::string> objectives{"speed", "lateral", "rotation", "gyro"};
  RolloutOptions mj;
  mj.physics.engine = PhysicsOptions::Engine::mujoco;
  GaitProblem bullet(robot(), "tripod", "", objectives),
      mujoco(robot(), "tripod", "", objectives, mj);
  GaitProblem both(robot(), "tripod", "", objectives, {},
                   {PhysicsOptions::Engine::bullet, PhysicsOptions::Engine::mujoco});
  const auto x = both.default_point();
  const auto a = bullet.evaluate(x), b = mujoco.evaluate(x), w = both.evaluate(x);
  ASSERT_TRUE(a.feasible && b.feasible && w.feasible);
  EXPECT_EQ(w.objectives[0], std::min(a.objectives[0], b.objectives[0]));  // speed, maximised
  for (int i : {1, 2, 3}) EXPECT_EQ(w.objectives[i], std::max(a.objectives[i], b.objectives[i]));
  const auto names = both.metric_names();
  auto at = [&](const Evaluation& e, const char* n) {
    return e.metrics[std::find(names.begin(), names.end(), n) - names.begin()];
  };
  EXPECT_EQ(at(w, "slip_ratio"), std::max(at(a, "slip_ratio"), at(b, "slip_ratio")));
  EXPECT_EQ(at(w, "support_ratio"), std::min(at(a, "support_ratio"), at(b, "support_ratio")));
  EXPECT_EQ(at(w, "fitness"), std::min(at(a, "fitness"), at(b, "fitness")));
  EXPECT_EQ(at(w, "max_sector_deg"), std::max(at(a, "max_sector_deg"), at(b, "max_sector_deg")));
  // One failing engine fails the point, with that engine's name in the reason.
  Evaluation bad = b;
  bad.feasible = false;
  bad.reason = "fell";
  const auto r = robust_worst({a, bad}, both.objectives(), names, {"bullet", "mujoco"});
  EXPECT_FALSE(r.feasible);
  EXPECT_EQ(r.reason, "mujoco: fell");
  bool stored = false;
  for (auto& [key, value] : both.settings())
    if (key == "physics_engine") stored = value.rfind("worst of bullet", 0) == 0;
  EXPECT_TRUE(stored);
  EXPECT_THROW(GaitProblem(robot(), "basic", "", objectives, {},
                           {PhysicsOptions::Engine::mujoco, PhysicsOptions::Engine::mujoco}),
               InputError);
}
