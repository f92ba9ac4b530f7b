// gaitlab bench: throughput figures of the simulation stack (a benchmark that prints figures, not
// a test). Every timed case runs once untimed (warm-up: page faults, caches, lazy Bullet set-up),
// then repeats until --seconds-per-case of wall time and at least kMinRepeats repeats have passed;
// the figure is the median repeat, which a briefly busy machine disturbs less than the mean.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "benchmarks/problems.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/mpi.hpp"
#include "core/physics.hpp"
#include "core/progress.hpp"
#include "driver/optimise_job.hpp"
#include "objectives/gait_problem.hpp"
#include "optimisers/nsga2.hpp"
#include "optimisers/registry.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"

namespace {
using Clock = std::chrono::steady_clock;
constexpr int kMinRepeats = 5;
constexpr int kMaxRepeats = 100000;

struct Args {
  double seconds_per_case = 3.0;
  std::size_t rollouts = 8;
  std::size_t evaluations = 0;
  std::string optimiser = "random";
  unsigned job_threads = 2;
  bool json = false;
  bool quiet = false;
  bool mpi = false;
  std::vector<std::string> engines{"bullet"};
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Wall seconds of each repeat of `cases` (several cases interleaved, so a change of machine load
// hits them alike: the 1- and 2-thread batches are compared this way). One warm-up round first.
std::vector<std::vector<double>> time_interleaved(const std::vector<std::function<void()>>& cases,
                                                  double budget_s) {
  for (auto& c : cases) c();
  std::vector<std::vector<double>> out(cases.size());
  const auto start = Clock::now();
  for (int r = 0; r < kMaxRepeats; ++r) {
    if (r >= kMinRepeats && seconds_since(start) >= budget_s) break;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const auto t0 = Clock::now();
      cases[i]();
      out[i].push_back(seconds_since(t0));
    }
  }
  return out;
}

double median_seconds(const std::function<void()>& f, double budget_s) {
  return median(time_interleaved({f}, budget_s)[0]);
}

// Like time_interleaved, for a case that needs untimed set-up and tear-down: `one` returns the
// seconds of its own timed part.
std::vector<double> time_own(const std::function<double()>& one, double budget_s) {
  (void)one();
  std::vector<double> out;
  const auto start = Clock::now();
  while (out.size() < static_cast<std::size_t>(kMaxRepeats) &&
         (out.size() < static_cast<std::size_t>(kMinRepeats) || seconds_since(start) < budget_s))
    out.push_back(one());
  return out;
}

// Wall times of whole runs of `optimiser` on `problem` through the run driver (one thread, into
// DIR/run under the temporary folder `dir`), checkpointing by `checkpoint_seconds`
// (RunOptions: 0 every generation).
std::vector<double> time_run(const gaitlab::Optimiser& optimiser, const gaitlab::Problem& problem,
                             const std::string& dir, std::size_t generations,
                             double checkpoint_seconds, double budget_s) {
  using namespace gaitlab;
  namespace fs = std::filesystem;
  return time_own(
      [&] {
        fs::remove_all(fs::path(dir) / "run");
        Evaluator evaluator(1);
        RunOptions ro;
        ro.generations = generations;
        ro.out_dir = (fs::path(dir) / "run").string();
        ro.quiet = true;
        ro.checkpoint_seconds = checkpoint_seconds;
        const auto t0 = Clock::now();
        (void)run_optimisation(optimiser, problem, evaluator, ro);
        return seconds_since(t0);
      },
      budget_s);
}

// Process CPU time (user + system), s: per-rollout CPU cost shows whether two threads slow each
// other down, apart from whether the machine had two free cores for them.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return s(u.ru_utime) + s(u.ru_stime);
}

double max_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports kilobytes
}

// Bare model: STEVE's World set down in its standing pose with constant servo targets, so only
// Bullet and the PD servo run (no controller, no IK, no sensors read back, no metrics).
struct BareWorld {
  std::unique_ptr<gaitlab::World> world;
  BareWorld(const gaitlab::steve::Robot& robot, const gaitlab::PhysicsOptions& physics) {
    world = std::make_unique<gaitlab::World>(robot.body(), physics, robot.feet());
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = robot.standing_height() + 1e-3;
    const auto q = robot.standing_pose();
    world->reset(base, q);
    world->set_targets(q);
  }
};

// NSGA-II's cost per generation beside the rollouts (issue 14): ZDT1, population 100, 1,000
// generations, one thread, through the run driver (evaluation, variation, sorting, history and
// checkpoints) into a temporary folder, checkpointed every generation and every 100.
nlohmann::ordered_json nsga2_overhead(double budget_s) {
  using namespace gaitlab;
  namespace fs = std::filesystem;
  constexpr std::size_t kGenerations = 1000;
  const auto zdt1 = make_benchmark("zdt1");
  Nsga2Options o;
  o.population = 100;
  const Nsga2 nsga2(o);
  std::string tmpl = (fs::temp_directory_path() / "gaitlab-bench-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw InputError("cannot create a temporary folder in /tmp");
  nlohmann::ordered_json j{{"problem", "zdt1"}, {"population", 100}, {"generations", kGenerations}};
  // 1: every generation; 0: RunOptions' default cadence (one checkpoint per second).
  for (std::size_t every : {1u, 0u}) {
    const auto t = time_run(nsga2, *zdt1, tmpl, kGenerations,
                            every == 1 ? 0.0 : RunOptions{}.checkpoint_seconds, budget_s);
    j[every == 1 ? "ms_per_generation_checkpoint_every_generation"
                 : "ms_per_generation_checkpoint_default"] = 1e3 * median(t) / double(kGenerations);
  }
  fs::remove_all(tmpl);
  return j;
}

// The master's own work per generation against population size: NSGA-II on ZDT1 (evaluations
// of microseconds) through the run driver, one thread, checkpoints at the default cadence (one
// per second; a gait run's generations take seconds, so it checkpoints every one): sorting,
// crowding, variation, history and checkpoint writes, what rank 0 does while workers wait.
nlohmann::ordered_json master_scaling(double budget_s) {
  using namespace gaitlab;
  namespace fs = std::filesystem;
  constexpr std::size_t kGenerations = 20;
  const auto zdt1 = make_benchmark("zdt1");
  std::string tmpl = (fs::temp_directory_path() / "gaitlab-bench-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw InputError("cannot create a temporary folder in /tmp");
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (std::size_t population : {40u, 100u, 400u, 1000u, 2000u}) {
    Nsga2Options o;
    o.population = population;
    const Nsga2 nsga2(o);
    const auto t =
        time_run(nsga2, *zdt1, tmpl, kGenerations, RunOptions{}.checkpoint_seconds, budget_s);
    rows.push_back({{"population", population},
                    {"ms_per_generation", 1e3 * median(t) / double(kGenerations + 1)}});
  }
  fs::remove_all(tmpl);
  return {{"problem", "zdt1"}, {"generations", kGenerations}, {"rows", rows}};
}

// Under mpirun -np N (N >= 2): rollouts/s of one rank (1 thread) against N ranks (N - 1 workers
// of 1 thread each), interleaved; and the layer's own cost per point, from ZDT1 batches (whose
// evaluations take microseconds), remote against local: message, polling and scheduling time.
nlohmann::ordered_json mpi_figures(const Args& a, double budget_s) {
  using namespace gaitlab;
  nlohmann::ordered_json j{{"ranks", mpi::size()}};
  auto timed = [&](const std::string& name, const std::vector<Vector>& batch, double budget) {
    OptimiseJob job;
    job.problem = name;
    const auto problem = job_problem(job);
    Evaluator local(1), remote(1);
    remote.set_remote(problem.get(), job_descriptor(job, *problem));
    const auto s0 = mpi::stats();
    const auto t = time_interleaved({[&] { (void)local.evaluate(*problem, batch); },
                                     [&] { (void)remote.evaluate(*problem, batch); }},
                                    budget);
    const auto s1 = mpi::stats();
    const double master = (s1.message_s - s0.message_s) / double(s1.points - s0.points);
    return std::array<double, 3>{median(t[0]) / double(batch.size()),
                                 median(t[1]) / double(batch.size()), master};
  };
  OptimiseJob gait;
  gait.problem = "gait-basic";
  const auto gp = job_problem(gait);
  const auto g =
      timed("gait-basic", std::vector<Vector>(a.rollouts, gp->default_point()), 2 * budget_s);
  std::vector<Vector> points;
  for (int k = 0; k < 2000; ++k) points.push_back(Vector(30, (k % 97) / 96.0));
  const auto z = timed("zdt1", points, budget_s);
  const double per_point = z[1] - z[0];  // remote minus local: what the layer adds per point
  j["rollout_ms_1_rank"] = 1e3 * g[0];
  j["rollouts_per_s_1_rank"] = 1.0 / g[0];
  j["rollouts_per_s_all_ranks"] = 1.0 / g[1];
  j["speedup"] = g[0] / g[1];
  j["layer_ms_per_point"] = 1e3 * per_point;
  j["master_message_ms_per_point"] = 1e3 * z[2];
  j["layer_percent_of_rollout"] = 100.0 * per_point / g[0];
  j["gait_batch_overhead_percent"] = 100.0 * (g[1] * (mpi::size() - 1) - g[0]) / g[0];
  return j;
}

// The figures that depend on the engine: World build, rollouts/s, closed loop against bare.
nlohmann::ordered_json engine_figures(const Args& a,
                                      const std::shared_ptr<const gaitlab::steve::Robot>& robot,
                                      gaitlab::PhysicsOptions::Engine engine, double budget,
                                      const std::function<void(const std::string&)>& stage_done) {
  using namespace gaitlab;
  const std::string engine_tag = std::string(engine_name(engine)) + ": ";
  nlohmann::ordered_json j;
  steve::RolloutOptions rollout;
  rollout.physics.engine = engine;
  const PhysicsOptions& physics = rollout.physics;
  const long control_steps = std::lround(rollout.seconds / physics.control_period);
  j["engine"] = physics.engine_description();

  // World construction only (Bullet world, multibody, colliders); destruction is untimed.
  j["world_build_ms"] =
      1e3 * median(time_own(
                [&] {
                  const auto t0 = Clock::now();
                  auto w = std::make_unique<World>(robot->body(), physics, robot->feet());
                  const double s = seconds_since(t0);
                  w.reset();
                  return s;
                },
                std::min(budget, 1.0)));
  stage_done(engine_tag + "world build");

  // Rollouts per second through the Evaluator: a batch of identical default points, so every
  // rollout does the same work and the 2-thread figure measures parallel efficiency alone.
  for (const std::string gait : {"basic", "tripod"}) {
    steve::GaitProblem problem(robot, gait, "", {"speed", "lateral", "rotation", "gyro"}, rollout);
    const std::vector<Vector> batch(a.rollouts, problem.default_point());
    Evaluator one(1), two(2);
    bool feasible = true;
    double cpu[2] = {0, 0};
    auto run = [&](const Evaluator& e) {
      const double c0 = cpu_seconds();
      for (auto& r : e.evaluate(problem, batch)) feasible = feasible && r.feasible;
      cpu[e.threads() - 1] += cpu_seconds() - c0;
    };
    const auto t = time_interleaved({[&] { run(one); }, [&] { run(two); }}, 2 * budget);
    const double r1 = a.rollouts / median(t[0]), r2 = a.rollouts / median(t[1]);
    // CPU per rollout over every timed repeat and the warm-up (which time_interleaved runs too).
    const double n = static_cast<double>(a.rollouts * (t[0].size() + 1));
    j[gait] = {{"rollouts_per_s_1_thread", r1},
               {"rollouts_per_s_2_threads", r2},
               {"speedup_2_vs_1", r2 / r1},
               {"cpu_ms_per_rollout_1_thread", 1e3 * cpu[0] / n},
               {"cpu_ms_per_rollout_2_threads", 1e3 * cpu[1] / n},
               {"repeats", t[0].size()},
               {"default_point_feasible", feasible}};
    stage_done(engine_tag + gait + " rollouts per second");
  }

  // One closed-loop rollout (run_walk, World build included) against the bare model stepped for
  // the same number of control steps (World built outside the timed region).
  {
    const auto walk = steve::gait_preset("basic", robot->kinematics());
    const double closed =
        median_seconds([&] { (void)steve::run_walk(*robot, walk, rollout); }, budget);
    // Each repeat steps a fresh world, built untimed, so no repeat starts from a settled one.
    auto bare_case = [&](long steps, bool physics_only) {
      return time_own(
          [&] {
            BareWorld bw(*robot, physics);
            const auto t0 = Clock::now();
            for (long k = 0; k < steps; ++k)
              physics_only ? bw.world->step_physics() : bw.world->step();
            return seconds_since(t0);
          },
          budget);
    };
    const double bare = median(bare_case(control_steps, false));
    const long raw_steps = control_steps * physics.substeps;
    const double raw = median(bare_case(raw_steps, true)) / static_cast<double>(raw_steps);
    const double sim = control_steps * physics.control_period;
    j["closed_loop"] = {{"rollout_ms", closed * 1e3}, {"real_time_factor", sim / closed}};
    j["bare"] = {{"step_ms", bare * 1e3},
                 {"real_time_factor", sim / bare},
                 {"control_steps_per_s", control_steps / bare},
                 {"physics_steps_per_s", 1.0 / raw},
                 {"physics_step_us", raw * 1e6}};
    j["closed_loop_over_bare"] = (sim / closed) / (sim / bare);
  }
  stage_done(engine_tag + "closed loop and bare model");
  return j;
}

nlohmann::ordered_json run_bench(const Args& a) {
  using namespace gaitlab;
  nlohmann::ordered_json j;
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 1) load[0] = -1;
  j["load_average_1min"] = load[0];
  j["seconds_per_case"] = a.seconds_per_case;
  j["rollouts_per_batch"] = a.rollouts;
  const double budget = a.seconds_per_case;
  if (a.mpi) {
    j["mpi_compiled"] = mpi::compiled();
    if (mpi::active()) j["mpi"] = mpi_figures(a, budget);
    j["master"] = master_scaling(budget);
    return j;
  }
  if (a.evaluations > 0) make_optimiser(a.optimiser, {});  // an unknown name fails before timing
  ProgressOptions po;
  po.label = "stage";
  std::vector<PhysicsOptions::Engine> engines;
  for (auto& name : a.engines) engines.push_back(engine_from_name(name, "--engine"));
  // Per engine: world build, basic, tripod, closed loop; then the run and NSGA-II.
  po.total = 4 * engines.size() + (a.evaluations > 0 ? 2 : 1);
  po.quiet = a.quiet;
  po.show_evaluations = false;
  Progress progress(po);
  std::size_t stage = 0;
  std::function<void(const std::string&)> stage_done = [&](const std::string& what) {
    ++stage;
    progress.report(stage, 0, what, stage == po.total);
  };

  const auto t_load = Clock::now();
  const auto robot = steve::Robot::load();
  j["robot_load_ms"] = seconds_since(t_load) * 1e3;  // once, cold: URDF parse + model build
  {
    const steve::RolloutOptions rollout;
    j["rollout_seconds"] = rollout.seconds;
    j["control_steps"] = std::lround(rollout.seconds / rollout.physics.control_period);
    j["substeps"] = rollout.physics.substeps;
  }
  // One engine: its figures at the top level; several: one object each under "engines".
  for (auto engine : engines) {
    auto e = engine_figures(a, robot, engine, budget, stage_done);
    if (engines.size() == 1)
      j.update(e);
    else
      j["engines"].push_back(e);
  }

  if (a.evaluations > 0) {
    namespace fs = std::filesystem;
    std::string tmpl = (fs::temp_directory_path() / "gaitlab-bench-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw InputError("cannot create a temporary folder in /tmp");
    const fs::path dir = tmpl;
    OptimiseJob job;
    job.optimiser = a.optimiser;
    job.problem = "gait-basic";
    job.evaluations = a.evaluations;
    job.generations = a.evaluations;  // the evaluation budget stops the run, not generations
    job.threads = a.job_threads;
    job.out = (dir / "run").string();
    job.quiet = true;
    job.on_generation = [&](std::size_t g, std::size_t e, const Population&) {
      progress.report_partial(stage, double(e) / double(a.evaluations), 0,
                              "in " + a.optimiser + " run: generation " + std::to_string(g) + ", " +
                                  std::to_string(e) + "/" + std::to_string(a.evaluations) +
                                  " evaluations");
    };
    const double rss_before = max_rss_mb();
    const auto t0 = Clock::now();
    OptimiseOutcome out;
    try {
      out = run_job(job);
    } catch (const InputError& e) {  // e.g. a budget below the optimiser's first batch
      fs::remove_all(dir);
      throw InputError("--evaluations " + std::to_string(a.evaluations) + " with --optimiser " +
                       a.optimiser + ": " + e.what());
    } catch (...) {
      fs::remove_all(dir);
      throw;
    }
    const double wall = seconds_since(t0);
    j["optimise"] = {{"optimiser", a.optimiser},
                     {"problem", job.problem},
                     {"threads", job.threads},
                     {"evaluations", out.run.evaluations},
                     {"generations", out.run.generations},
                     {"wall_s", wall},
                     {"evaluations_per_s", out.run.evaluations / wall},
                     {"max_rss_before_mb", rss_before},
                     {"max_rss_mb", max_rss_mb()}};
    fs::remove_all(dir);
    stage_done(a.optimiser + " run of " + std::to_string(a.evaluations) + " evaluations");
  }
  j["nsga2"] = nsga2_overhead(budget);
  stage_done("NSGA-II overhead per generation");
  j["max_rss_mb"] = max_rss_mb();
  return j;
}

void print_text(const nlohmann::ordered_json& j) {
  auto d = [&](const nlohmann::ordered_json& o, const char* k) { return o.at(k).get<double>(); };
  std::printf("gaitlab bench (median of >= %d repeats after a warm-up; load average %.2f)\n",
              kMinRepeats, d(j, "load_average_1min"));
  if (j.contains("master")) {
    if (j.contains("mpi")) {
      const auto& m = j.at("mpi");
      const int ranks = m.at("ranks").get<int>();
      std::printf(
          "  basic rollouts/s    %8.2f (1 rank, 1 thread) %8.2f (%d ranks: %d workers of "
          "1 thread)  speed-up %.2fx\n",
          d(m, "rollouts_per_s_1_rank"), d(m, "rollouts_per_s_all_ranks"), ranks, ranks - 1,
          d(m, "speedup"));
      std::printf(
          "  MPI layer           %8.4f ms per point (message + scheduling, ZDT1 remote - "
          "local), %.2f%% of a %.1f ms rollout; rank 0 packing/sending %.4f ms\n",
          d(m, "layer_ms_per_point"), d(m, "layer_percent_of_rollout"), d(m, "rollout_ms_1_rank"),
          d(m, "master_message_ms_per_point"));
      std::printf("  gait batch          %+8.2f%% wall per rollout-worker against 1 rank\n",
                  d(m, "gait_batch_overhead_percent"));
    } else {
      std::printf(
          "  MPI                 %s; run `mpirun -np 2 gaitlab bench --mpi` for the rank "
          "figures\n",
          j.at("mpi_compiled").get<bool>() ? "not under mpirun" : "not in this build");
    }
    for (const auto& r : j.at("master").at("rows"))
      std::printf(
          "  master, population %5zu: %8.3f ms per generation (NSGA-II on ZDT1, "
          "checkpoint every generation)\n",
          r.at("population").get<std::size_t>(), d(r, "ms_per_generation"));
    return;
  }
  std::printf("  robot load          %8.1f ms (once, cold)\n", d(j, "robot_load_ms"));
  auto print_engine = [&](const nlohmann::ordered_json& e) {
    std::printf("  engine              %s\n", e.at("engine").get<std::string>().c_str());
    std::printf("  world build         %8.3f ms\n", d(e, "world_build_ms"));
    for (const char* gait : {"basic", "tripod"}) {
      const auto& g = e.at(gait);
      std::printf("  %-6s rollouts/s   %8.2f (1 thread) %8.2f (2 threads)  speed-up %.2fx%s\n",
                  gait, d(g, "rollouts_per_s_1_thread"), d(g, "rollouts_per_s_2_threads"),
                  d(g, "speedup_2_vs_1"),
                  g.at("default_point_feasible").get<bool>() ? "" : "  (default point INFEASIBLE)");
      std::printf("         CPU per rollout %6.1f ms (1 thread) %6.1f ms (2 threads)\n",
                  d(g, "cpu_ms_per_rollout_1_thread"), d(g, "cpu_ms_per_rollout_2_threads"));
    }
    const auto &c = e.at("closed_loop"), &b = e.at("bare");
    std::printf("  closed loop         %8.2f ms per %.0f s rollout, real-time factor %.1f\n",
                d(c, "rollout_ms"), d(j, "rollout_seconds"), d(c, "real_time_factor"));
    std::printf("  bare World::step    %8.2f ms for %ld control steps, real-time factor %.1f\n",
                d(b, "step_ms"), j.at("control_steps").get<long>(), d(b, "real_time_factor"));
    std::printf("  bare step_physics   %8.2f us per step, %.0f steps/s\n", d(b, "physics_step_us"),
                d(b, "physics_steps_per_s"));
    std::printf("  closed loop / bare  %8.3f (real-time factors)\n", d(e, "closed_loop_over_bare"));
  };
  if (j.contains("engines"))
    for (const auto& e : j.at("engines")) print_engine(e);
  else
    print_engine(j);
  if (j.contains("optimise")) {
    const auto& o = j.at("optimise");
    std::printf(
        "  %s on %s: %zu evaluations, %zu generations, %d threads, %.1f s wall "
        "(%.1f eval/s), max RSS %.1f MB (%.1f MB before)\n",
        o.at("optimiser").get<std::string>().c_str(), o.at("problem").get<std::string>().c_str(),
        o.at("evaluations").get<std::size_t>(), o.at("generations").get<std::size_t>(),
        o.at("threads").get<int>(), d(o, "wall_s"), d(o, "evaluations_per_s"), d(o, "max_rss_mb"),
        d(o, "max_rss_before_mb"));
  }
  const auto& n = j.at("nsga2");
  std::printf(
      "  nsga2 on zdt1       %8.3f ms per generation (population 100, 1000 generations, 1 "
      "thread, default checkpoint cadence: one per second), %.3f ms (checkpoint every "
      "generation)\n",
      d(n, "ms_per_generation_checkpoint_default"),
      d(n, "ms_per_generation_checkpoint_every_generation"));
  std::printf("  max RSS             %8.1f MB\n", d(j, "max_rss_mb"));
}

constexpr const char* kMethod =
    "Measured (default options, one 5 s rollout each): "
    "World construction time; rollouts per second of the default basic and tripod walks through "
    "the Evaluator on 1 and 2 threads (a batch of --rollouts identical default points; 1- and "
    "2-thread batches interleaved) and their ratio; the real-time factor (simulated s per wall s) "
    "of one closed-loop rollout on 1 thread (run_walk, World build included); the same model "
    "bare (standing pose, constant targets, no controller or IK; World built outside the timing) "
    "stepped by World::step for as many control steps, and World::step_physics per step; "
    "optionally the wall time and peak RSS (getrusage) of an optimisation run of --evaluations; "
    "NSGA-II's wall time per generation on ZDT1 (population 100, 1000 generations, 1 thread, "
    "through the run driver: evaluation, variation, sorting, history and checkpoints at the "
    "default cadence, one per second, or every generation, into a temporary folder). "
    "Each case: one warm-up, then repeats for --seconds-per-case (at least 5); the median is "
    "reported. The machine's load average is printed: other processes distort every figure";

gaitlab::cli::Register reg{
    "bench",
    "Speed figures: rollouts/s on 1 and 2 threads, real-time factor, bare physics rate, World "
    "build time, peak memory of an optimisation run (--help says what is measured)",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      app.footer(kMethod);
      app.add_option("--seconds-per-case", a->seconds_per_case,
                     "Wall time spent on each timed case after its warm-up, s (the threaded "
                     "batches get twice this, shared by 1 and 2 threads)")
          ->check(gaitlab::cli::real_in(0.001, 3600, "s"))
          ->capture_default_str();
      gaitlab::cli::add_count(app, "--rollouts", a->rollouts,
                              "Rollouts per Evaluator batch (at least one per thread)", 2, 10000)
          ->capture_default_str();
      gaitlab::cli::add_count(
          app, "--evaluations", a->evaluations,
          "Also run --optimiser on gait-basic for this many evaluations into a "
          "temporary folder (deleted after) and report wall time and peak RSS; 0 skips "
          "(10000 takes several minutes)",
          0, gaitlab::cli::kMaxEvaluations)
          ->capture_default_str();
      app.add_option("--optimiser", a->optimiser, "Optimiser of the --evaluations run")
          ->capture_default_str();
      app.add_option("--threads", a->job_threads, "Threads of the --evaluations run")
          ->check(gaitlab::cli::count_in(1, gaitlab::cli::kMaxThreads))
          ->capture_default_str();
      app.add_flag("--mpi", a->mpi,
                   "Only the MPI figures: under `mpirun -np N`, rollouts/s on 1 rank and on N, "
                   "the layer's cost per point; and rank 0's work per generation against "
                   "population size");
      app.add_option("--engine", a->engines,
                     "Physics engine of the rollout figures: bullet, mujoco, or bullet,mujoco for "
                     "both side by side")
          ->delimiter(',')
          ->capture_default_str();
      app.add_flag("--json", a->json, "Print every figure as one JSON object");
      gaitlab::cli::add_quiet(app, a->quiet);
      app.callback([a] {
        using namespace gaitlab;
        if (!(a->seconds_per_case > 0) || !std::isfinite(a->seconds_per_case))
          throw InputError("--seconds-per-case must be > 0, got " +
                           std::to_string(a->seconds_per_case));
        if (a->rollouts < 2)
          throw InputError("--rollouts must be >= 2 (one per thread), got " +
                           std::to_string(a->rollouts));
        if (a->job_threads < 1)
          throw InputError("--threads must be >= 1, got " + std::to_string(a->job_threads));
        (void)make_optimiser(a->optimiser, {});  // unknown name: InputError listing the valid ones
        const auto j = run_bench(*a);
        if (a->json)
          std::cout << j.dump() << "\n";
        else
          print_text(j);
      });
    }};
}  // namespace
