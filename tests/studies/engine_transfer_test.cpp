// A walk's cross-engine check: computed from a rollout in the other engine, so it moves when that
// engine's physics changes, and it names the constraints that break there.
#include "studies/engine_transfer.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/physics_mujoco.hpp"

using namespace gaitlab;

namespace {
std::shared_ptr<const steve::Robot> robot() {
  static auto r = steve::Robot::load();
  return r;
}
}  // namespace

TEST(EngineTransfer, TheSameEngineTransfersExactly) {
  const auto p = steve::gait_preset("basic", robot()->kinematics());
  steve::RolloutOptions o;
  o.seconds = 2.0;
  const auto t = check_transfer(*robot(), p, o, o, {"slip_ratio<=0.2"});
  EXPECT_EQ(t.transfer, 1.0);
  EXPECT_TRUE(t.broken.empty());
  EXPECT_FALSE(t.engine_specific);
  EXPECT_EQ(other_engine(PhysicsOptions::Engine::bullet), PhysicsOptions::Engine::mujoco);
  EXPECT_EQ(other_engine(PhysicsOptions::Engine::mujoco), PhysicsOptions::Engine::bullet);
}

TEST(EngineTransfer, TheOtherEnginesFrictionMovesTheTransferRatio) {
  if (!mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo (libmujoco-dev)";
  const auto p = steve::gait_preset("tripod", robot()->kinematics());
  steve::RolloutOptions own, there;
  there.physics.engine = PhysicsOptions::Engine::mujoco;
  const auto a = check_transfer(*robot(), p, own, there, {});
  EXPECT_EQ(a.engine, "mujoco " + mujoco_version());
  EXPECT_EQ(a.other.speed_mps / a.own.speed_mps, a.transfer);
  EXPECT_NE(a.other.speed_mps, a.own.speed_mps);  // a rollout in the other engine, not a copy
  there.physics.ground_friction = 0.2;            // ice, in MuJoCo only
  const auto b = check_transfer(*robot(), p, own, there, {});
  EXPECT_EQ(b.own.speed_mps, a.own.speed_mps);  // the own engine untouched
  EXPECT_GT(std::abs(b.transfer - a.transfer), 0.01) << a.transfer << " " << b.transfer;
  EXPECT_GT(b.other.slip_ratio, a.other.slip_ratio);
}

TEST(EngineTransfer, NamesTheConstraintsThatBreakThere) {
  if (!mujoco_available()) GTEST_SKIP() << "this build has no MuJoCo (libmujoco-dev)";
  const auto p = steve::gait_preset("basic", robot()->kinematics());
  steve::RolloutOptions own, there;
  there.physics.engine = PhysicsOptions::Engine::mujoco;
  const auto probe = check_transfer(*robot(), p, own, there, {});
  // A bound between the two engines' slip: met here, broken there (MuJoCo's feet creep more).
  ASSERT_LT(probe.own.slip_ratio, probe.other.slip_ratio);
  const double mid = 0.5 * (probe.own.slip_ratio + probe.other.slip_ratio);
  const auto t = check_transfer(*robot(), p, own, there,
                                {"slip_ratio<=" + std::to_string(mid), "leg_contact_steps<=0"});
  ASSERT_EQ(t.broken.size(), 1u);
  EXPECT_NE(t.broken[0].find("slip_ratio"), std::string::npos) << t.broken[0];
  EXPECT_TRUE(t.engine_specific);
  EXPECT_THROW(check_transfer(*robot(), p, own, there, {"nope<=1"}), InputError);
}
