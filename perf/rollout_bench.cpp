// Cost of one 5 s walk rollout (default basic and tripod presets, default physics) and of the
// bare STEVE model: World construction, one World::step (one control period: controller-free,
// constant standing targets) and one World::step_physics. `gaitlab bench` prints the same
// figures as throughputs; this is the Google Benchmark view for profiling runs. The sim_seconds
// rate counter is the real-time factor: simulated seconds per CPU second.
#include <benchmark/benchmark.h>

#include <memory>

#include "core/physics.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"

namespace {

const gaitlab::steve::Robot& robot() {
  static const auto r = gaitlab::steve::Robot::load();
  return *r;
}

void rollout(benchmark::State& state, const char* gait, bool leg_contact = true,
             gaitlab::PhysicsOptions::Engine engine = gaitlab::PhysicsOptions::Engine::bullet) {
  if (!gaitlab::engine_available(engine)) return state.SkipWithError("engine not in this build");
  const auto params = gaitlab::steve::gait_preset(gait, robot().kinematics());
  gaitlab::steve::RolloutOptions options;
  options.measure_leg_contact = leg_contact;
  options.physics.engine = engine;
  bool feasible = true;
  for (auto _ : state) {
    auto r = gaitlab::steve::run_walk(robot(), params, options);
    feasible = feasible && r.feasible;
    benchmark::DoNotOptimize(r);
  }
  state.counters["sim_seconds"] = benchmark::Counter(
      options.seconds * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["feasible"] = feasible ? 1 : 0;
}
void BM_RolloutBasic(benchmark::State& state) {
  rollout(state, "basic");
}
void BM_RolloutTripod(benchmark::State& state) {
  rollout(state, "tripod");
}
// The same rollouts without the leg-leg contact measure: the difference is its cost.
void BM_RolloutBasicNoLegContact(benchmark::State& state) {
  rollout(state, "basic", false);
}
void BM_RolloutTripodNoLegContact(benchmark::State& state) {
  rollout(state, "tripod", false);
}
// The same rollouts on MuJoCo (core/physics_mujoco.hpp).
void BM_RolloutBasicMujoco(benchmark::State& state) {
  rollout(state, "basic", true, gaitlab::PhysicsOptions::Engine::mujoco);
}
void BM_RolloutTripodMujoco(benchmark::State& state) {
  rollout(state, "tripod", true, gaitlab::PhysicsOptions::Engine::mujoco);
}

std::unique_ptr<gaitlab::World> standing_world(
    const gaitlab::PhysicsOptions& physics = gaitlab::PhysicsOptions{}) {
  auto w = std::make_unique<gaitlab::World>(robot().body(), physics, robot().feet());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = robot().standing_height() + 1e-3;
  const auto q = robot().standing_pose();
  w->reset(base, q);
  w->set_targets(q);
  return w;
}

void BM_WorldBuild(benchmark::State& state) {
  for (auto _ : state) {
    gaitlab::World w(robot().body(), gaitlab::PhysicsOptions{}, robot().feet());
    benchmark::DoNotOptimize(&w);
  }
}

// One control period (PhysicsOptions::substeps physics steps). The world is rebuilt every 720
// steps (one 5 s rollout), untimed, so the timing covers the settling phase as a rollout does.
template <bool kPhysicsOnly>
void world_step(benchmark::State& state, gaitlab::PhysicsOptions physics = {}) {
  const long per_world =
      std::lround(5.0 / physics.control_period) * (kPhysicsOnly ? physics.substeps : 1);
  auto w = standing_world(physics);
  long n = 0;
  for (auto _ : state) {
    if (n++ == per_world) {
      state.PauseTiming();
      w = standing_world(physics);
      n = 1;
      state.ResumeTiming();
    }
    if constexpr (kPhysicsOnly)
      w->step_physics();
    else
      w->step();
  }
  state.counters["blown_up"] = w->blown_up() ? 1 : 0;
}
void BM_WorldStep(benchmark::State& state) {
  world_step<false>(state);
}
void BM_WorldStepPhysics(benchmark::State& state) {
  world_step<true>(state);
}
// The same with one Bullet link per URDF link (34 instead of the default's 24, see
// PhysicsOptions::merge_fixed_links): the difference is what merging saves.
void BM_WorldStepPhysicsUnmerged(benchmark::State& state) {
  gaitlab::PhysicsOptions physics;
  physics.merge_fixed_links = false;
  world_step<true>(state, physics);
}
// What the solved servo and the converged solve cost (core/physics.hpp): the step with the
// explicit PD of before 2026-12-21 (kp 8, kd 0.08, 10 fixed solver iterations), and with the
// solved servo on 10 fixed iterations.
void BM_WorldStepPhysicsExplicitPd(benchmark::State& state) {
  gaitlab::PhysicsOptions physics;
  physics.servo = gaitlab::PhysicsOptions::Servo::explicit_pd;
  physics.kp = 8;
  physics.kd = 0.08;
  physics.solver_iterations = 10;
  physics.solver_residual = 0;
  world_step<true>(state, physics);
}
// MuJoCo's bare step, standing on eight feet: against the anchor's `mujoco_bench --hz 288
// --bench-pose stand` (the same time step, 1/288 s).
void BM_WorldStepPhysicsMujoco(benchmark::State& state) {
  gaitlab::PhysicsOptions physics;
  physics.engine = gaitlab::PhysicsOptions::Engine::mujoco;
  if (!gaitlab::engine_available(physics.engine))
    return state.SkipWithError("engine not in this build");
  world_step<true>(state, physics);
}
void BM_WorldStepPhysicsTenIterations(benchmark::State& state) {
  gaitlab::PhysicsOptions physics;
  physics.solver_iterations = 10;
  physics.solver_residual = 0;
  world_step<true>(state, physics);
}

// One leg-leg contact query as run_walk makes it every control step: the 32 leg links of the
// standing robot, grouped by leg.
void BM_LegContactQuery(benchmark::State& state) {
  auto w = standing_world();
  std::vector<int> links, group;
  for (int l = 0; l < gaitlab::steve::kLegCount; ++l)
    for (auto* part : {"_coxa", "_femur", "_tibia", "_foot"}) {
      links.push_back(robot().body().link_index(gaitlab::steve::kLegNames[l] + part));
      group.push_back(l);
    }
  for (auto _ : state) benchmark::DoNotOptimize(w->touching(links, group));
}

// The planner's leg-overlap check (overlapping_legs), run once per rollout, on the basic plans.
void BM_PlanOverlapCheck(benchmark::State& state) {
  const auto p = gaitlab::steve::gait_preset("basic", robot().kinematics());
  const double unit = gaitlab::PhysicsOptions{}.control_period;
  std::array<gaitlab::steve::LegPlan, gaitlab::steve::kLegCount> plans;
  for (int i = 0; i < gaitlab::steve::kLegCount; ++i)
    plans[i] = gaitlab::steve::plan_leg(robot().kinematics().leg(i), p, i, unit);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        gaitlab::steve::overlapping_legs(robot().kinematics(), p, plans, unit));
}

}  // namespace

BENCHMARK(BM_RolloutBasic)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutTripod)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutBasicNoLegContact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutTripodNoLegContact)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutBasicMujoco)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RolloutTripodMujoco)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LegContactQuery)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PlanOverlapCheck)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WorldStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldStepPhysics)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldStepPhysicsUnmerged)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldStepPhysicsExplicitPd)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldStepPhysicsTenIterations)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldStepPhysicsMujoco)->Unit(benchmark::kMicrosecond);
