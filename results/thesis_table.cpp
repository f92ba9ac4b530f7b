#include "results/thesis_table.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "benchmarks/indicators.hpp"
#include "benchmarks/stats.hpp"
#include "core/constrained_problem.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/mpi.hpp"
#include "core/pareto.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "objectives/gait_problem.hpp"
#include "results/optimise_job.hpp"
#include "results/run_files.hpp"
#include "results/run_folder.hpp"
#include "robots/steve/convergence.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

bool TableOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (out.empty()) return fail("--out must name a folder");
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

// Metric positions in GaitProblem::metric_names() (checked by check_metric_order).
enum Metric {
  kForward,
  kLateral,
  kRotation,
  kGyro,
  kSpeed,
  kFitness,
  kSlip,
  kSupport,
  kUnreach,
  kSeconds,
  kLegContacts,
  kSector
};
void check_metric_order(const Problem& p) {
  const std::vector<std::string> expected{"forward_m",  "lateral_m",         "rotation_deg",
                                          "gyro_deg",   "speed_mps",         "fitness",
                                          "slip_ratio", "support_ratio",     "unreachable_updates",
                                          "seconds_s",  "leg_contact_steps", "max_sector_deg"};
  const auto names = p.metric_names();
  if (names.size() < expected.size() ||
      !std::equal(expected.begin(), expected.end(), names.begin()))
    throw std::logic_error("gait metric order changed: update results/thesis_table.cpp");
}
constexpr double kSectorLimitDeg = 22.5;  // robots/steve kSectorHalfWidth, in degrees
constexpr long kChatterReversals = 100;   // TableRow::chatters

// The four objectives (speed, lateral, rotation, gyro) of an individual, from its metrics, so the
// GA's single-objective runs and NSGA-II's runs are compared on the same numbers.
Vector four(const Individual& ind) {
  const auto& m = ind.eval.metrics;
  return {m[kSpeed], std::abs(m[kLateral]), m[kRotation], m[kGyro]};
}
Vector minimised4(const Vector& f) {
  return {-f[0], f[1], f[2], f[3]};
}

TableRow row_from(const std::string& outcome, const Vector& m) {
  TableRow r;
  r.outcome = outcome;
  r.forward_m = m[kForward];
  r.lateral_m = m[kLateral];
  r.rotation_deg = m[kRotation];
  r.gyro_deg = m[kGyro];
  r.speed_mps = m[kSpeed];
  r.fitness = m[kFitness];
  r.slip_ratio = m[kSlip];
  r.support_ratio = m[kSupport];
  r.unreachable_updates = m[kUnreach];
  r.leg_contact_steps = m[kLegContacts];
  r.max_sector_deg = m[kSector];
  r.left_sector = r.max_sector_deg > kSectorLimitDeg;
  r.fitness_q1 = r.fitness_q3 = r.fitness;
  r.speed_q1 = r.speed_q3 = r.speed_mps;
  r.slides = r.slip_ratio > 0.1;
  return r;
}

// The row of run `chosen` (its best point), with fitness and speed quartiles over the runs
// `over`, seeds counted from `first_seed`.
TableRow seed_row(const std::string& outcome, const std::vector<OptimiseOutcome>& runs,
                  const std::vector<std::size_t>& over, std::size_t chosen,
                  std::size_t first_seed) {
  auto metrics = [&](std::size_t i) -> const Vector& {
    return runs[i].run.population[runs[i].best].eval.metrics;
  };
  TableRow r = row_from(outcome, metrics(chosen));
  r.seed = first_seed + chosen;
  r.evaluations = runs[chosen].run.evaluations;
  std::vector<double> fit, speed;
  for (auto i : over) {
    fit.push_back(metrics(i)[kFitness]);
    speed.push_back(metrics(i)[kSpeed]);
  }
  const auto qf = quartiles(fit), qs = quartiles(speed);
  r.fitness_q1 = qf.q1;
  r.fitness_q3 = qf.q3;
  r.speed_q1 = qs.q1;
  r.speed_q3 = qs.q3;
  return r;
}

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

struct Reference {
  std::string outcome;
  double fitness, forward_m, lateral_m, rotation_deg, gyro_deg, speed_mps;
};

std::vector<Reference> thesis_reference() {
  const std::string path = source_path("results/reference/thesis_table.csv");
  std::vector<Reference> out;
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
Reference thesis_trained(const std::string& gait) {
  for (auto& r : thesis_reference())
    if (r.outcome == "trained_" + gait) return r;
  throw std::runtime_error("results/reference/thesis_table.csv has no trained_" + gait + " row");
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

// The CLI flags that give `physics`, where it is not the default: the table's "Produced by".
std::string physics_flags(const PhysicsOptions& physics) {
  const PhysicsOptions d;
  std::string out;
  if (physics.substeps != d.substeps) out += " --substeps " + std::to_string(physics.substeps);
  if (physics.servo != d.servo) out += std::string(" --servo ") + servo_name(physics.servo);
  if (physics.kp != d.kp) out += " --kp " + format_double(physics.kp);
  if (physics.kd != d.kd) out += " --kd " + format_double(physics.kd);
  return out;
}

}  // namespace

std::vector<std::string> honest_constraints(const std::string& gait) {
  const Reference t = thesis_trained(gait);
  return {"slip_ratio<=0.2",
          "leg_contact_steps<=0",
          "max_sector_deg<=" + format_double(kSectorLimitDeg),
          "support_ratio>=0.95",
          "rotation_deg<=" + format_double(t.rotation_deg),
          "gyro_deg<=" + format_double(t.gyro_deg)};
}

TableResult run_table(const TableOptions& o) {
  std::string why;
  if (!o.valid(&why)) throw InputError(why);
  const auto t0 = std::chrono::steady_clock::now();
  TableResult result;
  result.threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  const bool temp_work = o.work.empty();
  const std::string work =
      temp_work
          ? (fs::temp_directory_path() / ("gaitlab-table-" + std::to_string(getpid()))).string()
          : o.work;
  // front.png is drawn by tools/plot_front.py, which runs under the interpreter it is given:
  // $GAITLAB_PYTHON when set, else the python3 on PATH when it has matplotlib, else Debian's
  // /usr/bin/python3 (the one tools/setup.sh equips). Chosen now, not after the jobs: a missing
  // matplotlib must not cost them.
  std::string python;
  if (o.plot) {
    auto plots = [](const std::string& py) {
      return std::system(("'" + py + "' -c 'import matplotlib, numpy' >/dev/null 2>&1").c_str()) ==
             0;
    };
    const char* env = std::getenv("GAITLAB_PYTHON");
    const std::vector<std::string> candidates =
        env && *env ? std::vector<std::string>{env}
                    : std::vector<std::string>{"python3", "/usr/bin/python3"};
    for (const auto& py : candidates)
      if (python.empty() && plots(py)) python = py;
    if (python.empty())
      throw std::runtime_error(
          "the table draws front.png with tools/plot_front.py, but " +
          (env && *env ? "GAITLAB_PYTHON '" + std::string(env) + "'"
                       : std::string("neither python3 nor /usr/bin/python3")) +
          " can import matplotlib and numpy: run bash tools/setup.sh, or give --no-plot");
  }
  // Locked for the run. The table replaces its own files only: --out must be empty or hold an
  // earlier table (its lock file, or a table.csv this command wrote, as in results/thesis/).
  RunFolder folder(o.out, "table");
  if (folder.previous_command() != "table") {
    std::string first_line;
    if (fs::exists(folder.path("table.csv"))) {
      const std::string text = read_file_bytes(folder.path("table.csv").string());
      first_line = text.substr(0, text.find('\n'));
    }
    const bool earlier_table = first_line.rfind("# gaitlab table:", 0) == 0;
    for (auto& e : folder.entries())
      if (!earlier_table && !is_temporary_name(e))
        throw InputError(folder.refusal(
            "it holds no earlier gaitlab table and nothing in it is overwritten; use another "
            "--out"));
  }
  folder.claim();
  if (temp_work) fs::remove_all(work);
  // A job of the table: `optimiser` on gait `gait` with seed `s`, in work/<name>-<gait>/seed<s>.
  auto job_dir = [&](const std::string& name, const std::string& gait, std::size_t s) {
    return work + "/" + name + "-" + gait + "/seed" + std::to_string(s);
  };
  auto table_job = [&](const std::string& optimiser, const std::string& name,
                       const std::string& gait, std::size_t s) {
    OptimiseJob job;
    job.optimiser = optimiser;
    job.problem = "gait-" + gait;
    job.problem_config.rollout.physics = o.physics;
    job.seed = s;
    job.out = job_dir(name, gait, s);
    job.quiet = true;
    return job;
  };
  fs::create_directories(o.out + "/params");

  // Jobs: per gait, GA and NSGA-II for every seed (and the honest NSGA-II runs), then one BOBYQA
  // refinement.
  const std::vector<std::string> gaits{"basic", "tripod"};
  const std::size_t ga_evals = 10 + 6 * o.generations;  // 4 elites are not re-evaluated
  // NSGA-II (population 10) gets exactly the GA's rollout budget; its last generation is truncated
  // to what is left (results/run.hpp), so even one GA generation leaves it a generation to run.
  const std::size_t nsga_generations = (ga_evals - 10 + 9) / 10;
  auto ga_job = [&](const std::string& gait, std::size_t s) {
    OptimiseJob job = table_job("ga", "ga", gait, s);
    job.problem_config.gait_objectives = {"fitness"};
    job.generations = o.generations;
    return job;
  };
  auto nsga2_job = [&](const std::string& gait, std::size_t s) {
    OptimiseJob job = table_job("nsga2", "nsga2", gait, s);
    job.optimiser_config.population = 10;
    // Deb's uniform initial population (with the default walk as one member): starting
    // around the default, as the GA does, explores less and finds slower fronts here.
    job.evaluations = ga_evals;
    return job;
  };
  // Honest rows: speed, maximised under the honesty constraints and the thesis's trained
  // rotation and gyro as caps, which is the question of issue 12 (how fast can a walk go that
  // does not slide, roll or leave its sectors?). By NSGA-II (Deb's constraint-domination): the
  // thesis GA's uniform reset stalls within 5% of the preset's fitness under these bounds, and
  // NSGA-II on eq. (19) stalled there too, and so did population 20 on speed (seed 1: 0.053
  // m/s after 400 rollouts, where population 40 reaches 0.086 m/s in 1,240).
  std::map<std::string, std::vector<std::string>> constraints_of;  // per gait
  for (const auto& gait : gaits) constraints_of[gait] = honest_constraints(gait);
  auto honest_job = [&](const std::string& gait, std::size_t s) {
    OptimiseJob job = table_job("nsga2", "honest", gait, s);
    job.problem_config.gait_objectives = {"speed"};
    job.optimiser_config.population = o.honest_population;
    job.generations = o.honest_generations;
    job.constraints = constraints_of.at(gait);
    return job;
  };
  ProgressOptions po;
  po.label = "job";
  po.total = gaits.size() * ((o.honest ? 3 : 2) * o.seeds) + 1;
  po.quiet = o.quiet;
  Progress progress(po);
  std::mutex progress_mutex;  // the jobs report from their own threads
  std::size_t job_count = 0;

  // Every optimisation run but the refinement is independent of the others, so they run side by
  // side, one thread each, the longest (honest) first so that no long job starts last; each
  // run's files and figures do not depend on its thread count (core/evaluator.hpp), so the table
  // is the same as with one job after another. Under mpirun they run one after another with each
  // batch spread over the ranks (the MPI layer serves one caller at a time).
  // A kept --work folder makes the table resumable: a job whose run folder already holds a
  // checkpoint continues from it (results/run: byte-identical to an uninterrupted run, and a
  // finished run costs nothing); a folder of a different configuration is refused.
  std::vector<OptimiseJob> jobs;
  if (o.honest)
    for (const auto& gait : gaits)
      for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s)
        jobs.push_back(honest_job(gait, s));
  for (const auto& gait : gaits)
    for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
      jobs.push_back(ga_job(gait, s));
      jobs.push_back(nsga2_job(gait, s));
    }
  const unsigned side_by_side =
      mpi::active() ? 1u
                    : static_cast<unsigned>(std::min<std::size_t>(result.threads, jobs.size()));
  const unsigned job_threads =
      mpi::active() ? o.threads : std::max(1u, result.threads / side_by_side);
  std::vector<double> running(jobs.size(), 0.0);  // done fraction of each running job
  std::size_t evaluations_done = 0;
  auto run_in_work = [&](OptimiseJob job, std::size_t slot) {
    job.resume = !temp_work && fs::exists(job.out + "/checkpoint");
    job.threads = job_threads;
    // Progress inside the jobs too: an honest job runs 1,240 rollouts.
    const std::size_t g_limit =
        job.generations ? job.generations : (job.evaluations ? 0 : std::size_t{10});
    const std::string what =
        job.optimiser + " " + job.problem + " seed " + std::to_string(job.seed);
    job.on_generation = [&, g_limit, e_limit = job.evaluations, what, slot](
                            std::size_t g, std::size_t e, const Population&) {
      const double fg = g_limit ? double(g) / double(g_limit) : 0.0;
      const double fe = e_limit ? double(e) / double(e_limit) : 0.0;
      std::lock_guard lock(progress_mutex);
      running[slot] = std::min(1.0, std::max(fg, fe));
      double sum = 0;
      for (double f : running) sum += f;
      progress.report_partial(job_count, sum, evaluations_done + e,
                              "in " + what + ": generation " + std::to_string(g));
    };
    auto out = run_job(job);
    std::lock_guard lock(progress_mutex);
    running[slot] = 0;
    result.resumed_jobs += out.run.resumed;
    result.job_seconds += out.run.elapsed_s;
    evaluations_done += out.run.evaluations;
    progress.report(++job_count, evaluations_done, what + ": " + out.best_text);
    return out;
  };
  std::vector<OptimiseOutcome> outcomes(jobs.size());
  run_concurrently(jobs.size(), side_by_side,
                   [&](std::size_t k) { outcomes[k] = run_in_work(jobs[k], k); });
  // The outcome of job `name` (ga, nsga2, honest) on `gait` with seed `s`, found by its folder.
  auto outcome_of = [&](const std::string& name, const std::string& gait,
                        std::size_t s) -> OptimiseOutcome& {
    const std::string dir = job_dir(name, gait, s);
    for (std::size_t k = 0; k < jobs.size(); ++k)
      if (jobs[k].out == dir) return outcomes[k];
    throw std::logic_error("gaitlab table: no job wrote " + dir);
  };
  std::vector<TableRow> rows, honest_rows;
  const auto robot = steve::Robot::load();  // the honest ladders and the physics cross-checks
  std::string median_ga_best;               // trained basic best.toml, for the refinement
  double median_ga_fitness = 0;
  for (const auto& gait : gaits) {
    // The thesis protocol's untrained row: the preset, one rollout.
    ProblemConfig fitness_only;
    fitness_only.gait_objectives = {"fitness"};
    fitness_only.rollout.physics = o.physics;
    auto problem = make_problem("gait-" + gait, fitness_only);
    check_metric_order(*problem);
    const auto base = problem->evaluate(problem->default_point());
    if (!base.feasible)
      throw std::runtime_error("the default " + gait + " walk fails: " + base.reason);
    TableRow untrained = row_from(gait, base.metrics);
    untrained.evaluations = 1;
    result.evaluations += 1;
    write_file_atomic(
        o.out + "/params/" + gait + ".toml",
        problem->point_file(problem->default_point(),
                            gait + ": the preset walk, as `gaitlab walk --gait " + gait + "`"));

    // Trained rows: the thesis GA per seed.
    std::vector<OptimiseOutcome> ga;
    for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
      ga.push_back(std::move(outcome_of("ga", gait, s)));
      if (!ga.back().has_best)
        throw std::runtime_error("GA on " + gait + " found no feasible walk");
      result.evaluations += ga.back().run.evaluations;
    }
    std::vector<std::size_t> order(ga.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](auto a, auto b) { return ga[a].best_value < ga[b].best_value; });
    const std::size_t med = order[(order.size() - 1) / 2];  // lower median for even counts
    TableRow trained = seed_row("trained_" + gait, ga, order, med, o.first_seed);
    write_file_atomic(o.out + "/params/trained_" + gait + ".toml",
                      read_file_bytes(work + "/ga-" + gait + "/seed" +
                                      std::to_string(o.first_seed + med) + "/best.toml"));
    if (gait == "basic") {
      median_ga_best = o.out + "/params/trained_basic.toml";
      median_ga_fitness = trained.fitness;
    }

    // Past the thesis: NSGA-II on the four objectives, same rollout budget, same seeds.
    ParetoSummary ps;
    ps.gait = gait;
    std::vector<double> hv_n, hv_g;
    std::vector<std::vector<Vector>> fronts;
    std::vector<Vector> refs;
    const Vector ga_row{trained.speed_mps, std::abs(trained.lateral_m), trained.rotation_deg,
                        trained.gyro_deg};
    CsvTable front_csv;
    front_csv.comments = {
        "gaitlab table: NSGA-II fronts (feasible, non-dominated) on gait " + gait + ", every seed",
        "objectives: speed:max,lateral:min,rotation:min,gyro:min",
        "units: speed m/s; lateral m (|drift|); rotation deg; gyro deg; fitness "
        "eq. (19)"};
    front_csv.columns = {"seed", "speed", "lateral", "rotation", "gyro", "fitness", "slip_ratio"};
    for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
      const auto& out = outcome_of("nsga2", gait, s);
      result.evaluations += out.run.evaluations;
      ps.evaluations = out.run.evaluations;
      const Population nd = non_dominated_feasible(out.run.population, out.problem->objectives());
      std::vector<Vector> front, ga_pop;
      bool dominates = false, fitter = false;
      for (auto& ind : nd) {
        Vector f = four(ind);
        dominates = dominates || (f[0] >= ga_row[0] && f[1] <= ga_row[1] && f[2] <= ga_row[2] &&
                                  f[3] <= ga_row[3]);
        fitter = fitter || ind.eval.metrics[kFitness] >= trained.fitness;
        // A front is a set: an individual NSGA-II kept twice (an unmutated copy) counts once.
        if (std::find(front.begin(), front.end(), f) != front.end()) continue;
        front.push_back(std::move(f));
        front_csv.rows.push_back(
            {std::to_string(s), format_double(front.back()[0]), format_double(front.back()[1]),
             format_double(front.back()[2]), format_double(front.back()[3]),
             format_double(ind.eval.metrics[kFitness]), format_double(ind.eval.metrics[kSlip])});
      }
      for (auto& ind : ga[s - o.first_seed].run.population)
        if (ind.eval.feasible) ga_pop.push_back(four(ind));
      // One reference per seed for both sets: the nadir of their union + 10% of its range.
      std::vector<Vector> fmin, gmin;
      for (auto& f : front) fmin.push_back(minimised4(f));
      for (auto& f : ga_pop) gmin.push_back(minimised4(f));
      std::vector<Vector> all_min = fmin;
      all_min.insert(all_min.end(), gmin.begin(), gmin.end());
      const Vector ref = all_min.empty() ? Vector(4, 0.0) : nadir_reference(all_min);
      hv_n.push_back(fmin.empty() ? 0.0 : hypervolume(fmin, ref));
      hv_g.push_back(gmin.empty() ? 0.0 : hypervolume(gmin, ref));
      refs.push_back(ref);
      ps.dominating_seeds += dominates;
      ps.fitter_seeds += fitter;
      fronts.push_back(front);
    }
    ps.hv_nsga2 = quartiles(hv_n).median;
    ps.hv_ga = quartiles(hv_g).median;
    // Knee and fastest-no-worse points from the seed with the median NSGA-II hypervolume.
    std::vector<std::size_t> hv_order(hv_n.size());
    std::iota(hv_order.begin(), hv_order.end(), 0);
    std::sort(hv_order.begin(), hv_order.end(), [&](auto a, auto b) { return hv_n[a] < hv_n[b]; });
    const std::size_t hm = hv_order[(hv_order.size() - 1) / 2];
    const auto& front = fronts[hm];
    ps.reference = refs[hm];
    ps.front_size = front.size();
    if (!front.empty()) {
      Vector ideal(4, INFINITY), nadir(4, -INFINITY);
      for (auto& f : front)
        for (std::size_t k = 0; k < 4; ++k) {
          const double v = minimised4(f)[k];
          ideal[k] = std::min(ideal[k], v);
          nadir[k] = std::max(nadir[k], v);
        }
      double best_d = INFINITY;
      for (auto& f : front) {
        double d = 0;
        for (std::size_t k = 0; k < 4; ++k) {
          const double range = nadir[k] - ideal[k];
          const double z = range > 0 ? (minimised4(f)[k] - ideal[k]) / range : 0.0;
          d += z * z;
        }
        if (d < best_d) best_d = d, ps.knee = f;
      }
      for (auto& f : front)
        if (f[2] <= ga_row[2] && f[3] <= ga_row[3] && (ps.fastest.empty() || f[0] > ps.fastest[0]))
          ps.fastest = f;
    }

    // The honest rows (honest_job).
    if (o.honest) {
      const auto& constraints = constraints_of.at(gait);
      std::vector<OptimiseOutcome> runs;
      for (std::size_t s = o.first_seed; s < o.first_seed + o.seeds; ++s) {
        runs.push_back(std::move(outcome_of("honest", gait, s)));
        result.evaluations += runs.back().run.evaluations;
      }
      // The row is the fastest honest walk over the seeds: the question is how fast a walk can
      // go that meets the constraints, and the search is seed-bound (on the basic gait most
      // seeds stay with the preset's 40-unit swing; the fast walks swing ~110 units, a basin
      // NSGA-II's narrow integer variation seldom reaches). Every seed's speed is shown.
      std::vector<std::size_t> ok;
      for (std::size_t i = 0; i < runs.size(); ++i)
        if (runs[i].has_best) ok.push_back(i);
      HonestSummary hs;
      hs.gait = gait;
      hs.constraints = constraints;
      hs.untrained_speed = untrained.speed_mps;
      hs.target_factor = gait == "basic" ? 2.0 : 3.0;
      for (auto& run : runs) hs.seed_speeds.push_back(run.has_best ? run.best_value : NAN);
      TableRow honest;
      honest.outcome = "honest_" + gait;
      if (!ok.empty()) {
        std::sort(ok.begin(), ok.end(),
                  [&](auto a, auto b) { return runs[a].best_value < runs[b].best_value; });
        const std::size_t hm = ok.back();
        honest = seed_row("honest_" + gait, runs, ok, hm, o.first_seed);
        write_file_atomic(o.out + "/params/honest_" + gait + ".toml",
                          read_file_bytes(work + "/honest-" + gait + "/seed" +
                                          std::to_string(honest.seed) + "/best.toml"));
        hs.speed_mps = honest.speed_mps;
        std::vector<Constraint> parsed;
        for (auto& c : constraints) parsed.push_back(parse_constraint(*problem, c));
        hs.ladder = speed_ladder(
            *robot, steve::load_walk_params(o.out + "/params/honest_" + gait + ".toml"), parsed,
            o.physics);
        result.evaluations += hs.ladder.size();
      }
      honest.evaluations = runs.front().run.evaluations;
      honest.feasible_seeds = ok.size();
      honest_rows.push_back(honest);
      result.honest.push_back(hs);
    }
    write_csv(o.out + "/nsga2_" + gait + "_front.csv", front_csv);
    result.pareto.push_back(ps);
    rows.push_back(untrained);
    rows.push_back(trained);
  }
  // Thesis row order: basic, trained_basic, tripod, trained_tripod; then the honest rows.
  result.rows = rows;
  result.rows.insert(result.rows.end(), honest_rows.begin(), honest_rows.end());

  // BOBYQA refinement of the trained basic GA best (one NLopt run: one point at a time), beside
  // the physics cross-check of every row's walk (see TableRow): its servo chatter, and its
  // figures at 4 sub-steps.
  std::vector<std::size_t> checked;  // rows with a walk (an honest row no seed found has none)
  for (std::size_t i = 0; i < result.rows.size(); ++i)
    if (fs::exists(o.out + "/params/" + result.rows[i].outcome + ".toml")) checked.push_back(i);
  run_concurrently(checked.size() + 1, mpi::active() ? 1u : result.threads, [&](std::size_t k) {
    if (k == 0) {
      OptimiseJob job;
      job.optimiser = "nlopt:LN_BOBYQA";
      job.problem = "gait-basic";
      job.problem_config.rollout.physics = o.physics;
      job.problem_config.gait_objectives = {"fitness"};
      job.evaluations = o.refine_evaluations;  // one NLopt run of this many rollouts
      job.start = median_ga_best;
      job.out = work + "/bobyqa-basic";
      job.quiet = true;
      const auto out = run_in_work(job, 0);
      result.refine_start = median_ga_fitness;
      result.refine_gain = out.best_value - median_ga_fitness;
      result.refine_evaluations = out.run.evaluations;
      return;
    }
    auto& r = result.rows[checked[k - 1]];
    const auto p = steve::load_walk_params(o.out + "/params/" + r.outcome + ".toml");
    steve::RolloutOptions options;
    options.physics = o.physics;
    const auto c = steve::check_convergence(*robot, p, options);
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
  });
  result.evaluations += result.refine_evaluations + 3 * checked.size();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Outcomes marked on the Pareto plot.
  CsvTable marks;
  marks.comments = {"gaitlab table: the table's outcomes (thesis protocol, then honest rows)",
                    "units: speed m/s; lateral m (|drift|); rotation deg; gyro deg"};
  marks.columns = {"name", "speed", "lateral", "rotation", "gyro"};
  for (auto& r : result.rows)
    marks.rows.push_back({r.outcome, format_double(r.speed_mps),
                          format_double(std::abs(r.lateral_m)), format_double(r.rotation_deg),
                          format_double(r.gyro_deg)});
  write_csv(o.out + "/outcomes.csv", marks);

  // table.csv: the reference's columns and outcome names first, then ours.
  CsvTable csv;
  csv.comments = {
      "gaitlab table: the thesis's results table reproduced (5 s rollouts, fitness eq. 19)",
      "units: forward_m lateral_m m; rotation_deg gyro_deg deg; speed_mps m/s; "
      "ratios dimensionless; evaluations = rollouts per run",
      "trained rows: the GA run with the median best fitness over the seeds; honest rows: the "
      "fastest walk over the seeds whose NSGA-II run met every honesty constraint "
      "(feasible_seeds); *_q1/_q3 are quartiles over those seeds",
      "units: leg_contact_steps control steps; max_sector_deg deg (largest |hip yaw - psi|); "
      "torque_reversals count over 5 s; *_fine: the same walk at substeps_fine physics "
      "sub-steps (4x the table's; m/s, m, deg, 1); converged 1 when no figure moved past its "
      "tolerance (robots/steve/convergence.hpp), worst the figure that moved most"};
  csv.columns = {"outcome",
                 "fitness",
                 "forward_m",
                 "lateral_m",
                 "rotation_deg",
                 "gyro_deg",
                 "speed_mps",
                 "fitness_q1",
                 "fitness_q3",
                 "speed_q1",
                 "speed_q3",
                 "slip_ratio",
                 "support_ratio",
                 "unreachable_updates",
                 "evaluations",
                 "seeds",
                 "seed",
                 "slides",
                 "leg_contact_steps",
                 "max_sector_deg",
                 "left_sector",
                 "feasible_seeds",
                 "torque_reversals",
                 "chatters",
                 "converged",
                 "worst",
                 "substeps_fine",
                 "speed_mps_fine",
                 "lateral_m_fine",
                 "rotation_deg_fine",
                 "gyro_deg_fine",
                 "slip_ratio_fine",
                 "max_sector_deg_fine"};
  for (auto& r : result.rows)
    csv.rows.push_back({r.outcome,
                        format_double(r.fitness),
                        format_double(r.forward_m),
                        format_double(r.lateral_m),
                        format_double(r.rotation_deg),
                        format_double(r.gyro_deg),
                        format_double(r.speed_mps),
                        format_double(r.fitness_q1),
                        format_double(r.fitness_q3),
                        format_double(r.speed_q1),
                        format_double(r.speed_q3),
                        format_double(r.slip_ratio),
                        format_double(r.support_ratio),
                        format_double(r.unreachable_updates),
                        std::to_string(r.evaluations),
                        std::to_string(r.seed ? o.seeds : 0),
                        std::to_string(r.seed),
                        r.slides ? "1" : "0",
                        format_double(r.leg_contact_steps),
                        format_double(r.max_sector_deg),
                        r.left_sector ? "1" : "0",
                        std::to_string(r.feasible_seeds),
                        std::to_string(r.torque_reversals),
                        r.chatters ? "1" : "0",
                        r.converged ? "1" : "0",
                        r.worst,
                        std::to_string(r.substeps_fine),
                        format_double(r.speed_fine),
                        format_double(r.lateral_fine),
                        format_double(r.rotation_fine),
                        format_double(r.gyro_fine),
                        format_double(r.slip_fine),
                        format_double(r.sector_fine)});
  write_csv(o.out + "/table.csv", csv);

  // table.md
  const auto ref = thesis_reference();
  std::ostringstream md;
  md << "# STEVE: the thesis's results table, reproduced and extended\n\n";
  md << "Produced by `gaitlab table --seeds " << o.seeds
     << (o.first_seed != 1 ? " --first-seed " + std::to_string(o.first_seed) : "")
     << " --generations " << o.generations << physics_flags(o.physics)
     << (o.honest ? " --honest-population " + std::to_string(o.honest_population) +
                        " --honest-generations " + std::to_string(o.honest_generations)
                  : std::string(" --no-honest"))
     << "` in " << fmt(result.seconds, 1) << " s of wall time on "
     << (mpi::active() ? std::to_string(mpi::size() - 1) + " MPI worker ranks (" +
                             (o.threads ? std::to_string(o.threads) + " threads each"
                                        : std::string("all of each rank's CPUs")) +
                             ")"
                       : std::to_string(result.threads) + " threads")
     << ": " << result.evaluations << " rollouts of 5 s ("
     << fmt(result.evaluations * 5.0 / 60.0, 0)
     << " min of simulated walking; the thesis ran every rollout in real time in Webots)";
  if (result.resumed_jobs)
    md << ", " << result.resumed_jobs << " of its optimisation jobs resumed from `--work` (their "
       << "own run time, summed over sessions: " << fmt(result.job_seconds, 0) << " s)";
  md << ".\n\n";
  md << "Protocol: rollouts of 5 s, fitness eq. (19) = 1000·Y − (10·X)² − rotation − gyro/2; GA "
        "population 10 with 40% elites, "
     << o.generations << " generations (" << ga_evals << " rollouts per run), seeds "
     << o.first_seed << ".." << o.first_seed + o.seeds - 1
     << ". Trained rows show the run with the median best fitness; the IQR columns give the "
        "spread over seeds. Angles in degrees.\n\n";
  const double basic_speed = result.rows[0].speed_mps;
  md << "## Ours\n\n| Outcome | Fitness | Forward Distance (m) | Lateral Distance (m) | Rotation "
        "(degrees) | Orientation (degrees) | Speed (m/s) | × Basic | Fitness IQR | Speed IQR (m/s) "
        "| Slip | Support | Leg contacts | Sector (degrees) | Servo reversals | Converged: at 4× "
        "finer steps, speed, slip, rotation, orientation | Rollouts "
        "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (auto& r : result.rows) {
    md << "| " << r.outcome << (r.slides ? " ⚠ slides" : "")
       << (r.left_sector ? " ⚠ leaves sector" : "") << (r.chatters ? " ⚠ chatters" : "")
       << (r.converged ? "" : " ⚠ not converged") << " | " << fmt(r.fitness, 2) << " | "
       << fmt(r.forward_m, 4) << " | " << fmt(r.lateral_m, 5) << " | " << fmt(r.rotation_deg, 4)
       << " | " << fmt(r.gyro_deg, 4) << " | " << fmt(r.speed_mps, 5) << " | "
       << fmt(r.speed_mps / basic_speed, 2) << "× | ";
    if (r.seed)
      md << fmt(r.fitness_q1, 1) << "–" << fmt(r.fitness_q3, 1) << " | " << fmt(r.speed_q1, 4)
         << "–" << fmt(r.speed_q3, 4);
    else
      md << "– | –";
    md << " | " << fmt(r.slip_ratio, 3) << " | " << fmt(r.support_ratio, 3) << " | "
       << fmt(r.leg_contact_steps, 0) << " | " << fmt(r.max_sector_deg, 2) << " | "
       << r.torque_reversals << " | " << (r.converged ? "yes" : "no (" + r.worst + ")") << ": "
       << fmt(r.speed_fine, 4) << ", " << fmt(r.slip_fine, 3) << ", " << fmt(r.rotation_fine, 1)
       << ", " << fmt(r.gyro_fine, 1) << " | " << r.evaluations << " |\n";
  }
  if (!ref.empty()) {
    md << "\n## The thesis (Webots), for comparison\n\n| Outcome | Fitness | Forward Distance (m) "
          "| Lateral Distance (m) | Rotation (degrees) | Orientation (degrees) | Speed (m/s) | × "
          "Basic |\n|---|---|---|---|---|---|---|---|\n";
    for (auto& r : ref)
      md << "| " << r.outcome << " | " << fmt(r.fitness, 2) << " | " << fmt(r.forward_m, 4) << " | "
         << fmt(r.lateral_m, 5) << " | " << fmt(r.rotation_deg, 4) << " | " << fmt(r.gyro_deg, 4)
         << " | " << fmt(r.speed_mps, 5) << " | " << fmt(r.speed_mps / ref[0].speed_mps, 2)
         << "× |\n";
  }
  md << "\nBoth presets command 0.05 m/s: the thesis gives no commanded speed for its tripod (its "
        "tripod row is the speed it measured), so what the tripod gait itself adds is measured "
        "here, not put in. Slip is the feet's summed horizontal travel in stance contact over "
        "the travel of the body points they stood under (0: planted, 1: dragged along); a row "
        "over 0.1 is flagged ⚠: it gains distance partly by sliding its feet, as the thesis's "
        "trained walk once slid on its back legs. Support is the share of control steps with the "
        "centre of mass over the support polygon. Leg contacts: control steps in which links of "
        "two legs touch. Sector: the largest measured |hip yaw − ψ|; over 22.5° a leg left its "
        "own 45° sector (the thesis's self-collision avoidance) and the row is flagged. Servo "
        "reversals: physics steps in which a servo's torque jumped from beyond +0.5 to beyond "
        "−0.5 N·m or back (an integrator chattering); over "
     << kChatterReversals
     << " the row is flagged ⚠ chatters. Converged: the same walk re-run at 2× and 4× finer "
        "physics steps (`gaitlab converge`); a row whose speed, slip or lateral distance moves "
        "more than 5% (lateral at least 5 mm, slip at least 0.01), or rotation, orientation or "
        "sector more than 5% or 1°, whichever is larger, is flagged ⚠ not converged: part of "
        "its figure was made by the integrator. Physics: "
     << o.physics.substeps << " sub-steps per control step, servo " << o.physics.servo_description()
     << ", solver " << o.physics.solver_description() << ".\n";
  if (!result.honest.empty()) {
    md << "\n## Honest rows: as fast as a walk can go without sliding, rolling or leaving its "
          "sectors\n\nSpeed, maximised by NSGA-II (constraint-domination: feasible first, then "
          "by violation), population "
       << o.honest_population << ", " << o.honest_generations << " generations ("
       << o.honest_population * (1 + o.honest_generations)
       << " rollouts per seed), the same seeds, under: slip ≤ 0.2, no leg–leg contact, every hip "
          "yaw inside its sector, support ≥ 0.95, and rotation and gyro no worse than the "
          "thesis's trained row of the gait. The row is the fastest such walk over the seeds (its "
          "fitness is eq. (19) of that walk); the speed IQR and every seed's best are shown, "
          "since the search, not the physics, decides most seeds. Target "
          "(issue 12): the honest basic at ≥ 2× "
          "the untrained basic's speed, the honest tripod at ≥ 3× the untrained tripod's.\n\n"
          "| Gait | Constraints | Speed (m/s) | Target (m/s) | Reached | Seeds with an honest "
          "walk | Best speed per seed (m/s) |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t g = 0; g < result.honest.size(); ++g) {
      const auto& h = result.honest[g];
      const auto& r = honest_rows[g];
      std::string cs;
      for (auto& c : h.constraints) cs += (cs.empty() ? "" : ", ") + c;
      const double target = h.target_factor * h.untrained_speed;
      md << "| " << h.gait << " | " << cs << " | " << fmt(h.speed_mps, 4) << " ("
         << fmt(h.speed_mps / h.untrained_speed, 2) << "× untrained) | " << fmt(target, 4) << " ("
         << fmt(h.target_factor, 0) << "×) | "
         << (r.feasible_seeds == 0   ? "no honest walk"
             : h.speed_mps >= target ? "yes"
                                     : "no, " + fmt(100.0 * h.speed_mps / target, 0) + "%")
         << " | " << r.feasible_seeds << "/" << o.seeds << " | ";
      for (std::size_t i = 0; i < h.seed_speeds.size(); ++i)
        md << (i ? ", " : "")
           << (std::isnan(h.seed_speeds[i]) ? std::string("none") : fmt(h.seed_speeds[i], 4));
      md << " |\n";
    }
    md << "\nWhat binds: the honest row's walk re-run with only its commanded speed raised "
          "(everything else as trained). The first constraint to break is the one that stops the "
          "optimiser.\n\n| Gait | Commanded (m/s) | Reached (m/s) | × untrained | Constraints "
          "broken |\n|---|---|---|---|---|\n";
    for (const auto& h : result.honest)
      for (const auto& step : h.ladder) {
        std::string broken;
        for (auto& b : step.broken) broken += (broken.empty() ? "" : "; ") + b;
        md << "| " << h.gait << " | " << fmt(step.commanded_mps, 4) << " | "
           << fmt(step.achieved_mps, 4) << " | " << fmt(step.achieved_mps / h.untrained_speed, 2)
           << "× | " << (broken.empty() ? "none" : broken) << " |\n";
      }
  }
  md << "\n## Past the thesis: NSGA-II on (speed, lateral, rotation, gyro), same budget\n\n"
        "Population 10, "
     << nsga_generations
     << " generations per seed (the last one cut to the GA's rollout budget). Hypervolume in the "
        "minimised space (−speed, |lateral|, rotation, "
        "gyro) against the reference point r = nadir of (NSGA-II front ∪ GA final population) + "
        "10% of its range, per seed; medians over seeds. Eq. (19) rises with speed and falls "
        "with |lateral|, rotation and gyro, so a front point that dominates the median GA row is "
        "also at least as fit: the second count bounds the first.\n\n";
  md << "| Gait | Rollouts/run | HV NSGA-II | HV GA population | r (median seed) | Front "
        "dominates or equals the median GA row | Front holds a point at least as fit (eq. 19) | "
        "Knee point (speed, lateral, rotation, gyro) | Fastest no worse in rotation and gyro "
        "|\n|---|---|---|---|---|---|---|---|---|\n";
  auto vec = [](const std::vector<double>& v) {
    if (v.empty()) return std::string("none");
    return "(" + fmt(v[0], 4) + ", " + fmt(v[1], 4) + ", " + fmt(v[2], 2) + ", " + fmt(v[3], 2) +
           ")";
  };
  for (auto& p : result.pareto)
    md << "| " << p.gait << " | " << p.evaluations << " | " << fmt(p.hv_nsga2, 4) << " | "
       << fmt(p.hv_ga, 4) << " | (" << fmt(p.reference[0], 3) << ", " << fmt(p.reference[1], 3)
       << ", " << fmt(p.reference[2], 1) << ", " << fmt(p.reference[3], 1) << ") | "
       << p.dominating_seeds << "/" << o.seeds << " seeds | " << p.fitter_seeds << "/" << o.seeds
       << " seeds | " << vec(p.knee) << " | " << vec(p.fastest) << " |\n";
  md << "\n## BOBYQA refinement of the trained basic walk\n\n`nlopt:LN_BOBYQA` from "
        "`params/trained_basic.toml` (fitness "
     << fmt(result.refine_start, 2) << "): " << result.refine_evaluations
     << " extra rollouts, fitness gain " << fmt(result.refine_gain, 2) << ".\n";
  md << "\n![NSGA-II fronts with the table's outcomes](front.png)\n\nReplay any row: `gaitlab walk "
        "--params results/thesis/params/<outcome>.toml`.\n";
  write_file_atomic(o.out + "/table.md", md.str());

  if (o.plot) {
    const std::string script = source_path("tools/plot_front.py");
    const std::string cmd = "'" + python + "' '" + script + "' matrix --front '" + o.out +
                            "/nsga2_basic_front.csv' --label 'NSGA-II basic' --front '" + o.out +
                            "/nsga2_tripod_front.csv' --label 'NSGA-II tripod' --mark '" + o.out +
                            "/outcomes.csv' --out '" + o.out + "/front.png' >/dev/null";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plotting failed: " + cmd);
    fs::rename(o.out + "/front_matrix.png", o.out + "/front.png");
  }
  if (temp_work) fs::remove_all(work);
  return result;
}

}  // namespace gaitlab
