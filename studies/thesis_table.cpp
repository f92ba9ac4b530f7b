#include "studies/thesis_table.hpp"

#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

#include "core/constrained_problem.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/mpi.hpp"
#include "core/paths.hpp"
#include "core/process.hpp"
#include "driver/optimise_job.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"
#include "objectives/gait_problem.hpp"
#include "robots/steve/convergence.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/walk.hpp"
#include "studies/batch.hpp"
#include "studies/engine_transfer.hpp"
#include "studies/table_analysis.hpp"
#include "studies/table_plan.hpp"
#include "studies/table_report.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

bool TableOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const bool sharded = shard_count > 0;
  if (sharded && (shard_index < 1 || shard_index > shard_count))
    return fail("--shard: expected K/N with 1 <= K <= N");
  if (sharded && work.empty())
    return fail(
        "--shard runs its jobs into --work, which the other shards and the final "
        "`gaitlab table --work DIR --out OUT` read: give --work");
  if (!sharded && out.empty()) return fail("--out must name a folder");
  if (seeds < 1) return fail("--seeds must be >= 1");
  if (first_seed < 1 || first_seed > std::numeric_limits<std::size_t>::max() - seeds)
    return fail("--first-seed must be >= 1 and leave room for --seeds");
  if (generations < 1) return fail("--generations must be >= 1");
  if (refine_evaluations < 2) return fail("refine evaluations must be >= 2");
  if (honest && honest_population < 4) return fail("--honest-population must be >= 4");
  if (honest && honest_generations < 1) return fail("--honest-generations must be >= 1");
  return true;
}

namespace {

std::vector<ThesisRow> thesis_reference() {
  const std::string path = source_path("data/reference/thesis_table.csv");
  std::vector<ThesisRow> out;
  if (!fs::exists(path)) return out;
  const auto t = read_csv(path);
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    out.push_back({t.rows[i][t.column("outcome")], t.number(i, t.column("fitness")),
                   t.number(i, t.column("forward_m")), t.number(i, t.column("lateral_m")),
                   t.number(i, t.column("rotation_deg")), t.number(i, t.column("gyro_deg")),
                   t.number(i, t.column("speed_mps"))});
  return out;
}

// The thesis's trained row of `gait`.
ThesisRow thesis_trained(const std::string& gait) {
  for (auto& r : thesis_reference())
    if (r.outcome == "trained_" + gait) return r;
  throw std::runtime_error("data/reference/thesis_table.csv has no trained_" + gait + " row");
}

// The honest walk re-run at higher commanded speeds (past the search space's bound if need be):
// what it reached, and which of its constraints (all on rollout metrics) it broke.
std::vector<HonestSummary::Step> speed_ladder(const steve::Robot& robot,
                                              const steve::WalkParams& walk,
                                              const std::vector<Constraint>& constraints,
                                              const PhysicsOptions& physics) {
  steve::RolloutOptions options;
  options.physics = physics;
  std::vector<HonestSummary::Step> ladder;
  for (double factor : {1.0, 1.25, 1.5, 2.0}) {
    steve::WalkParams p = walk;
    p.speed = walk.speed * factor;
    const auto r = steve::run_walk(robot, p, options);
    Evaluation e;
    e.metrics = steve::GaitProblem::metrics(r);
    HonestSummary::Step step;
    step.commanded_mps = p.speed;
    step.achieved_mps = r.feasible ? r.speed_mps : 0.0;
    if (!r.feasible) step.broken.push_back("walk failed: " + r.reason);
    for (const auto& c : constraints)
      if (r.feasible && c.on_metric && constraint_gap(c, e) > 0)
        step.broken.push_back(c.name + " " + fmt(e.metrics[c.index], 3) +
                              (c.upper ? " > " : " < ") + format_double(c.bound));
    ladder.push_back(std::move(step));
  }
  return ladder;
}

}  // namespace

std::vector<std::string> honest_constraints(const std::string& gait) {
  const ThesisRow t = thesis_trained(gait);
  return {"slip_ratio<=0.2",
          "leg_contact_steps<=0",
          "max_sector_deg<=" + format_double(steve::kSectorHalfWidthDeg),
          "support_ratio>=0.95",
          "rotation_deg<=" + format_double(t.rotation_deg),
          "gyro_deg<=" + format_double(t.gyro_deg)};
}

namespace {

// The interpreter tools/plot_front.py runs under: $GAITLAB_PYTHON when set, else the python3 on
// PATH when it has matplotlib, else Debian's /usr/bin/python3 (the one tools/setup.sh equips).
// Chosen before the jobs: a missing matplotlib must not cost them.
std::string plotting_python() {
  auto plots = [](const std::string& py) {
    return run_program({py, "-c", "import matplotlib, numpy"}, true, true) == 0;
  };
  const char* env = std::getenv("GAITLAB_PYTHON");
  const std::vector<std::string> candidates =
      env && *env ? std::vector<std::string>{env}
                  : std::vector<std::string>{"python3", "/usr/bin/python3"};
  for (const auto& py : candidates)
    if (plots(py)) return py;
  throw std::runtime_error(
      "the table draws front.png with tools/plot_front.py, but " +
      (env && *env ? "GAITLAB_PYTHON '" + std::string(env) + "'"
                   : std::string("neither python3 nor /usr/bin/python3")) +
      " can import matplotlib and numpy: run bash tools/setup.sh, or give --no-plot");
}

// Locked for the run. The table replaces its own files only: --out must be empty or hold an
// earlier table (its lock file, or a table.csv this command wrote, as in results/thesis/).
std::unique_ptr<RunFolder> claim_out(const TableOptions& o) {
  auto folder = std::make_unique<RunFolder>(o.out, "table");
  if (folder->previous_command() != "table") {
    std::string first_line;
    if (fs::exists(folder->path("table.csv"))) {
      const std::string text = read_file_bytes(folder->path("table.csv").string());
      first_line = text.substr(0, text.find('\n'));
    }
    const bool earlier_table = first_line.rfind("# gaitlab table:", 0) == 0;
    for (auto& e : folder->entries())
      if (!earlier_table && !is_temporary_name(e))
        throw InputError(folder->refusal(
            "it holds no earlier gaitlab table and nothing in it is overwritten; use another "
            "--out"));
  }
  folder->claim();
  return folder;
}

// One job of the plan. A kept --work folder makes the table resumable: a job whose run folder
// already holds a checkpoint continues from it (driver/run: byte-identical to an uninterrupted
// run, and a finished run costs nothing); a folder of a different configuration is refused.
OptimiseOutcome run_table_job(OptimiseJob job, unsigned threads, const InRun& in_run) {
  job.resume = fs::exists(job.out + "/checkpoint");
  job.threads = threads;
  if (in_run)
    job.on_generation = [in_run](std::size_t g, std::size_t e, const Population&) { in_run(g, e); };
  return run_job(job);
}

BatchItem item_of(const OptimiseJob& job) {
  BatchItem item;
  item.what = job.optimiser + " " + job.problem + " seed " + std::to_string(job.seed);
  item.generations = job.generations;
  item.evaluations = job.evaluations;
  return item;
}

// The task text of job k of the plan for an MPI worker (table_task): the options the plan
// depends on, the work folder and k.
std::string task_of(const TableOptions& o, const std::string& work, std::size_t k) {
  toml::table t;
  t.insert("study", "table");
  t.insert("seeds", static_cast<std::int64_t>(o.seeds));
  t.insert("first_seed", static_cast<std::int64_t>(o.first_seed));
  t.insert("generations", static_cast<std::int64_t>(o.generations));
  t.insert("honest", o.honest);
  t.insert("honest_population", static_cast<std::int64_t>(o.honest_population));
  t.insert("honest_generations", static_cast<std::int64_t>(o.honest_generations));
  t.insert("robust", o.robust);
  t.insert("engine", std::string(engine_name(o.physics.engine)));
  t.insert("substeps", static_cast<std::int64_t>(o.physics.substeps));
  t.insert("servo", std::string(servo_name(o.physics.servo)));
  t.insert("kp", format_double(o.physics.kp));  // text: the shortest exact round trip
  t.insert("kd", format_double(o.physics.kd));
  t.insert("threads", static_cast<std::int64_t>(o.threads));
  t.insert("work", work);
  t.insert("job", static_cast<std::int64_t>(k));
  std::ostringstream s;
  s << toml::toml_formatter(t, toml::format_flags::none);
  return s.str();
}

// Stage 2 (run): the plan's jobs (this shard's, with a shard), side by side or on the MPI
// workers; their outcomes in plan order (a job of another shard: an empty outcome).
std::vector<OptimiseOutcome> run_jobs(const TableOptions& o, const TablePlan& plan,
                                      TableResult& result) {
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < plan.jobs.size(); ++k)
    if (in_shard(k, o.shard_index, o.shard_count)) mine.push_back(k);
  std::vector<BatchItem> items;
  for (std::size_t k : mine) {
    items.push_back(item_of(plan.jobs[k].job));
    items.back().task = task_of(o, plan.work, k);
  }
  BatchOptions bo;
  bo.threads = result.threads;
  bo.label = "job";
  bo.quiet = o.quiet;
  std::vector<OptimiseOutcome> outcomes(plan.jobs.size());
  const auto done = run_batch(items, bo, [&](std::size_t i, unsigned threads, const InRun& in_run) {
    auto& out = outcomes[mine[i]];
    out = run_table_job(plan.jobs[mine[i]].job, threads, in_run);
    return BatchDone{out.run.evaluations, out.run.resumed, out.best_text};
  });
  for (std::size_t i = 0; i < mine.size(); ++i) {
    auto& out = outcomes[mine[i]];
    if (!out.problem) {  // run on a worker: its finished folder, read back (it costs nothing)
      const OptimiseJob& job = plan.jobs[mine[i]].job;
      if (!fs::exists(job.out + "/checkpoint"))
        throw std::runtime_error("gaitlab table: a worker ran " + job.out +
                                 " but rank 0 cannot see it: give --work a folder every rank sees");
      out = run_table_job(job, o.threads, {});
    }
    result.resumed_jobs += done[i].resumed;
    result.job_seconds += out.run.elapsed_s;
  }
  return outcomes;
}

// Stage 4 (check the walks): the BOBYQA refinement of the trained basic walk, beside the
// physics cross-check of every row with a walk: its servo chatter, and its figures at 2x and 4x
// finer physics steps (robots/steve/convergence.hpp).
void check_walks(const TableOptions& o, const std::string& work, const steve::Robot& robot,
                 const std::string& refine_start, double refine_fitness, TableResult& result) {
  std::vector<std::size_t> checked;  // rows with a walk (an honest row no seed found has none)
  for (std::size_t i = 0; i < result.rows.size(); ++i)
    if (fs::exists(o.out + "/params/" + result.rows[i].outcome + ".toml")) checked.push_back(i);
  const OptimiseJob refine = refine_job(o, work, refine_start);
  std::vector<BatchItem> items{item_of(refine)};
  for (std::size_t i : checked) {
    BatchItem item;
    item.what = "convergence of " + result.rows[i].outcome;
    items.push_back(item);
  }
  BatchOptions bo;
  bo.threads = result.threads;
  bo.label = "check";
  bo.quiet = o.quiet;
  run_batch(items, bo, [&](std::size_t k, unsigned threads, const InRun& in_run) -> BatchDone {
    if (k == 0) {
      const auto out = run_table_job(refine, threads, in_run);
      result.refine_start = refine_fitness;
      result.refine_gain = out.best_value - refine_fitness;
      result.refine_evaluations = out.run.evaluations;
      result.resumed_jobs += out.run.resumed;
      result.job_seconds += out.run.elapsed_s;
      return {out.run.evaluations, out.run.resumed, out.best_text};
    }
    auto& r = result.rows[checked[k - 1]];
    const auto p = steve::load_walk_params(o.out + "/params/" + r.outcome + ".toml");
    steve::RolloutOptions options;
    options.physics = o.physics;
    const auto c = steve::check_convergence(robot, p, options);
    r.torque_reversals = c.runs.front().result.torque_reversals;
    r.chatters = r.torque_reversals > kChatterReversals;
    r.converged = c.converged;
    r.worst = c.worst;
    const auto& fine = c.runs.back().result;
    r.substeps_fine = c.runs.back().substeps;
    r.speed_fine = fine.speed_mps;
    r.lateral_fine = fine.lateral_m;
    r.rotation_fine = fine.rotation_deg;
    r.gyro_fine = fine.gyro_deg;
    r.slip_fine = fine.slip_ratio;
    r.sector_fine = fine.max_sector_deg;
    std::string said = r.converged ? "converged" : "not converged (" + r.worst + ")";
    std::size_t runs = c.runs.size();
    if (const auto engine = other_engine(o.physics.engine); engine_available(engine)) {
      steve::RolloutOptions there = options;
      there.physics.engine = engine;
      const std::string gait = r.outcome.find("tripod") != std::string::npos ? "tripod" : "basic";
      const auto t = check_transfer(robot, p, options, there, honest_constraints(gait));
      r.other_engine = t.engine;
      r.speed_other = t.other.speed_mps;
      r.rotation_other = t.other.rotation_deg;
      r.gyro_other = t.other.gyro_deg;
      r.slip_other = t.other.slip_ratio;
      r.speed_own = t.own.speed_mps;
      r.transfer = t.transfer;
      for (const auto& b : t.broken) r.broken_other += (r.broken_other.empty() ? "" : "; ") + b;
      r.engine_specific = t.engine_specific;
      said += ", transfer " + format_double(t.transfer);
      runs += 2;
    }
    return {runs, false, said};
  });
  result.evaluations += result.refine_evaluations + 3 * checked.size();
  for (std::size_t i : checked) result.evaluations += result.rows[i].other_engine.empty() ? 0 : 2;
}

std::string hardware(const TableOptions& o, const TableResult& result) {
  return mpi::active() ? std::to_string(mpi::size() - 1) + " MPI worker ranks (" +
                             (o.threads ? std::to_string(o.threads) + " threads each"
                                        : std::string("all of each rank's CPUs")) +
                             ")"
                       : std::to_string(result.threads) + " threads";
}

}  // namespace

TableResult run_table(const TableOptions& o) {
  std::string why;
  if (!o.valid(&why)) throw InputError(why);
  const auto t0 = std::chrono::steady_clock::now();
  TableResult result;
  result.threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const bool sharded = o.shard_count > 0;
  const bool temp_work = o.work.empty();
  const std::string work =
      temp_work
          ? (fs::temp_directory_path() / ("gaitlab-table-" + std::to_string(getpid()))).string()
          : o.work;
  const std::string python = o.plot && !sharded ? plotting_python() : std::string();
  std::unique_ptr<RunFolder> folder;
  if (!sharded) folder = claim_out(o);
  if (temp_work) fs::remove_all(work);
  if (!sharded) fs::create_directories(o.out + "/params");

  // Stages 1 and 2: plan the optimisation jobs and run them (a shard: its slice, then stop).
  const TablePlan plan = plan_table(o, work);
  std::vector<OptimiseOutcome> outcomes = run_jobs(o, plan, result);
  if (sharded) {
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

  // Stage 3 (analyse), per gait, beside its preset row (one rollout) and its honest row's speed
  // ladder (rollouts); the rows' parameter files are written as they are chosen.
  std::vector<TableRow> rows, honest_rows, best_rows, robust_rows;
  const auto robot = steve::Robot::load();
  std::string refine_start;  // trained basic best.toml, for the refinement
  double refine_fitness = 0;
  auto outcomes_of = [&](const std::string& name, const std::string& gait) {
    std::vector<OptimiseOutcome> runs;
    if (name == "honest" && !o.honest) return runs;
    if (name == "robust" && !plan.robust) return runs;
    for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s)
      runs.push_back(std::move(outcomes[plan.index(name, gait, s)]));
    return runs;
  };
  auto copy_best = [&](const std::string& name, const std::string& gait, std::size_t seed,
                       const std::string& outcome) {
    write_file_atomic(o.out + "/params/" + outcome + ".toml",
                      read_file_bytes(work + "/" + name + "-" + gait + "/seed" +
                                      std::to_string(seed) + "/best.toml"));
  };
  for (const auto& gait : plan.gaits) {
    // The thesis protocol's untrained row: the preset, one rollout.
    ProblemConfig fitness_only;
    fitness_only.gait_objectives = {"fitness"};
    fitness_only.rollout.physics = o.physics;
    auto problem = make_problem("gait-" + gait, fitness_only);
    const auto base = problem->evaluate(problem->default_point());
    if (!base.feasible)
      throw std::runtime_error("the default " + gait + " walk fails: " + base.reason);
    TableRow untrained = row_from(gait, base.metrics, GaitMetrics(*problem));
    untrained.evaluations = 1;
    result.evaluations += 1;
    write_file_atomic(
        o.out + "/params/" + gait + ".toml",
        problem->point_file(problem->default_point(),
                            gait + ": the preset walk, as `gaitlab walk --gait " + gait + "`"));

    GaitAnalysis a = analyse_gait(gait, outcomes_of("ga", gait), outcomes_of("nsga2", gait),
                                  outcomes_of("honest", gait), untrained,
                                  plan.honest_constraints.at(gait), o.first_seed);
    result.evaluations += a.evaluations;
    copy_best("ga", gait, a.trained_seed, "trained_" + gait);
    copy_best("ga", gait, a.best_seed, "best_trained_" + gait);
    best_rows.push_back(a.best);
    if (gait == "basic") {
      refine_start = o.out + "/params/trained_basic.toml";
      refine_fitness = a.trained.fitness;
    }
    if (o.honest) {
      if (a.honest.seed) {
        copy_best("honest", gait, a.honest.seed, "honest_" + gait);
        std::vector<Constraint> parsed;
        for (auto& c : a.honest_summary.constraints)
          parsed.push_back(parse_constraint(*problem, c));
        a.honest_summary.ladder = speed_ladder(
            *robot, steve::load_walk_params(o.out + "/params/honest_" + gait + ".toml"), parsed,
            o.physics);
        result.evaluations += a.honest_summary.ladder.size();
      }
      honest_rows.push_back(a.honest);
      result.honest.push_back(a.honest_summary);
    }
    if (plan.robust) {
      auto h = analyse_honest("robust_" + gait, gait, outcomes_of("robust", gait), untrained,
                              plan.honest_constraints.at(gait), o.first_seed);
      result.evaluations += h.evaluations;
      if (h.row.seed) copy_best("robust", gait, h.row.seed, "robust_" + gait);
      robust_rows.push_back(h.row);
    }
    write_csv(o.out + "/nsga2_" + gait + "_front.csv", front_csv(gait, a.front));
    result.pareto.push_back(a.pareto);
    rows.push_back(untrained);
    rows.push_back(a.trained);
  }
  // Thesis row order: basic, trained_basic, tripod, trained_tripod; then the honest rows, then
  // the best-of-seeds rows.
  result.rows = rows;
  result.rows.insert(result.rows.end(), honest_rows.begin(), honest_rows.end());
  result.rows.insert(result.rows.end(), best_rows.begin(), best_rows.end());
  result.rows.insert(result.rows.end(), robust_rows.begin(), robust_rows.end());

  check_walks(o, work, *robot, refine_start, refine_fitness, result);  // stage 4
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Stages 5 and 6: render, write.
  TableSetup setup;
  setup.seeds = o.seeds;
  setup.first_seed = o.first_seed;
  setup.generations = o.generations;
  setup.ga_evaluations = plan.ga_evaluations;
  setup.nsga2_generations = plan.nsga2_generations;
  setup.honest = o.honest;
  setup.honest_population = o.honest_population;
  setup.honest_generations = o.honest_generations;
  setup.physics = o.physics;
  setup.hardware = hardware(o, result);
  write_csv(o.out + "/outcomes.csv", outcomes_csv(result));
  write_csv(o.out + "/table.csv", table_csv(result, o.seeds));
  write_file_atomic(o.out + "/table.md", table_markdown(setup, result, thesis_reference()));
  if (o.plot) {
    const std::string script = source_path("tools/plot_front.py");
    const std::vector<std::string> cmd{python,
                                       script,
                                       "matrix",
                                       "--front",
                                       o.out + "/nsga2_basic_front.csv",
                                       "--label",
                                       "NSGA-II basic",
                                       "--front",
                                       o.out + "/nsga2_tripod_front.csv",
                                       "--label",
                                       "NSGA-II tripod",
                                       "--mark",
                                       o.out + "/outcomes.csv",
                                       "--out",
                                       o.out + "/front.png",
                                       "--force"};
    if (run_program(cmd) != 0) {
      std::string words;
      for (const auto& a : cmd) words.append(words.empty() ? "" : " ").append(a);
      throw std::runtime_error("plotting failed: " + words);
    }
  }
  if (temp_work) fs::remove_all(work);
  folder->finish();
  return result;
}

std::string table_task(const std::string& task) {
  const toml::table t = toml::parse(task);
  auto count = [&](const char* key) {
    return static_cast<std::size_t>(t[key].value_or(std::int64_t{0}));
  };
  TableOptions o;
  o.out = "-";  // not written by a worker
  o.seeds = count("seeds");
  o.first_seed = count("first_seed");
  o.generations = count("generations");
  o.honest = t["honest"].value_or(true);
  o.honest_population = count("honest_population");
  o.honest_generations = count("honest_generations");
  o.robust = t["robust"].value_or(true);
  o.physics.engine = engine_from_name(t["engine"].value_or(std::string("bullet")), "engine");
  o.physics.substeps = static_cast<int>(count("substeps"));
  o.physics.servo = servo_from_name(t["servo"].value_or(std::string()), "servo");
  o.physics.kp = std::strtod(t["kp"].value_or(std::string()).c_str(), nullptr);
  o.physics.kd = std::strtod(t["kd"].value_or(std::string()).c_str(), nullptr);
  o.threads = static_cast<unsigned>(count("threads"));
  std::string why;
  if (!o.valid(&why)) throw InputError("table task: " + why);
  const TablePlan plan = plan_table(o, t["work"].value_or(std::string()));
  const auto out = run_table_job(plan.jobs.at(count("job")).job, o.threads, {});
  return batch_reply({out.run.evaluations, out.run.resumed, out.best_text});
}

}  // namespace gaitlab
