#include "results/thesis_table.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <thread>

#include "benchmarks/indicators.hpp"
#include "benchmarks/stats.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "results/optimise_job.hpp"
#include "results/run_files.hpp"
#include "results/run_folder.hpp"
#include "robots/steve/gait_problem.hpp"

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
  return true;
}

namespace {

// Metric positions in GaitProblem::metric_names().
enum Metric { kForward, kLateral, kRotation, kGyro, kSpeed, kFitness, kSlip, kSupport, kUnreach };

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
  r.fitness_q1 = r.fitness_q3 = r.fitness;
  r.speed_q1 = r.speed_q3 = r.speed_mps;
  r.slides = r.slip_ratio > 0.1;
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

}  // namespace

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
  fs::create_directories(o.out + "/params");

  // Jobs: per gait, GA and NSGA-II for every seed, then one BOBYQA refinement.
  const std::vector<std::string> gaits{"basic", "tripod"};
  const std::size_t ga_evals = 10 + 6 * o.generations;  // 4 elites are not re-evaluated
  // NSGA-II (population 10) gets exactly the GA's rollout budget; its last generation is truncated
  // to what is left (results/run.hpp), so even one GA generation leaves it a generation to run.
  const std::size_t nsga_generations = (ga_evals - 10 + 9) / 10;
  ProgressOptions po;
  po.label = "job";
  po.total = gaits.size() * (2 * o.seeds) + 1;
  po.quiet = o.quiet;
  Progress progress(po);
  std::size_t job_count = 0;

  std::vector<TableRow> rows;
  std::string median_ga_best;  // trained basic best.toml, for the refinement
  double median_ga_fitness = 0;
  for (const auto& gait : gaits) {
    // The thesis protocol's untrained row: the preset, one rollout.
    ProblemConfig fitness_only;
    fitness_only.gait_objectives = {"fitness"};
    auto problem = make_problem("gait-" + gait, fitness_only);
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
      OptimiseJob job;
      job.optimiser = "ga";
      job.problem = "gait-" + gait;
      job.problem_config.gait_objectives = {"fitness"};
      job.generations = o.generations;
      job.seed = s;
      job.threads = o.threads;
      job.out = work + "/ga-" + gait + "/seed" + std::to_string(s);
      job.quiet = true;
      ga.push_back(run_job(job));
      if (!ga.back().has_best)
        throw std::runtime_error("GA on " + gait + " found no feasible walk");
      result.evaluations += ga.back().run.evaluations;
      progress.report(++job_count, result.evaluations,
                      "ga " + gait + " seed " + std::to_string(s) + " best fitness " +
                          fmt(ga.back().best_value, 1));
    }
    std::vector<std::size_t> order(ga.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](auto a, auto b) { return ga[a].best_value < ga[b].best_value; });
    const std::size_t med = order[(order.size() - 1) / 2];  // lower median for even counts
    const Individual& best = ga[med].run.population[ga[med].best];
    TableRow trained = row_from("trained_" + gait, best.eval.metrics);
    trained.seed = o.first_seed + med;
    trained.evaluations = ga[med].run.evaluations;
    std::vector<double> fit, speed;
    for (auto& g : ga) {
      const auto& m = g.run.population[g.best].eval.metrics;
      fit.push_back(m[kFitness]);
      speed.push_back(m[kSpeed]);
    }
    const auto qf = quartiles(fit), qs = quartiles(speed);
    trained.fitness_q1 = qf.q1;
    trained.fitness_q3 = qf.q3;
    trained.speed_q1 = qs.q1;
    trained.speed_q3 = qs.q3;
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
      OptimiseJob job;
      job.optimiser = "nsga2";
      job.problem = "gait-" + gait;
      job.optimiser_config.population = 10;
      // Deb's uniform initial population (with the default walk as one member): starting
      // around the default, as the GA does, explores less and finds slower fronts here.
      job.evaluations = ga_evals;
      job.seed = s;
      job.threads = o.threads;
      job.out = work + "/nsga2-" + gait + "/seed" + std::to_string(s);
      job.quiet = true;
      const auto out = run_job(job);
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
      Vector ref(4), lo(4, INFINITY);
      for (std::size_t k = 0; k < 4; ++k) {
        ref[k] = -INFINITY;
        for (auto& v : all_min) ref[k] = std::max(ref[k], v[k]), lo[k] = std::min(lo[k], v[k]);
        ref[k] += 0.1 * std::max(ref[k] - lo[k], 1e-9);
      }
      hv_n.push_back(fmin.empty() ? 0.0 : hypervolume(fmin, ref));
      hv_g.push_back(gmin.empty() ? 0.0 : hypervolume(gmin, ref));
      refs.push_back(ref);
      ps.dominating_seeds += dominates;
      ps.fitter_seeds += fitter;
      fronts.push_back(front);
      progress.report(++job_count, result.evaluations,
                      "nsga2 " + gait + " seed " + std::to_string(s) + " front " +
                          std::to_string(front.size()));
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
    write_csv(o.out + "/nsga2_" + gait + "_front.csv", front_csv);
    result.pareto.push_back(ps);
    rows.push_back(untrained);
    rows.push_back(trained);
  }
  // Thesis row order: basic, trained_basic, tripod, trained_tripod.
  result.rows = rows;

  // BOBYQA refinement of the trained basic GA best.
  {
    OptimiseJob job;
    job.optimiser = "nlopt:LN_BOBYQA";
    job.problem = "gait-basic";
    job.problem_config.gait_objectives = {"fitness"};
    job.evaluations = o.refine_evaluations;  // one NLopt run of this many rollouts
    job.start = median_ga_best;
    job.threads = o.threads;
    job.out = work + "/bobyqa-basic";
    job.quiet = true;
    const auto out = run_job(job);
    result.evaluations += out.run.evaluations;
    result.refine_start = median_ga_fitness;
    result.refine_gain = out.best_value - median_ga_fitness;
    result.refine_evaluations = out.run.evaluations;
    progress.report(++job_count, result.evaluations,
                    "bobyqa refinement gain " + fmt(result.refine_gain, 2));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Outcomes marked on the Pareto plot.
  CsvTable marks;
  marks.comments = {"gaitlab table: the four thesis-protocol outcomes",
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
      "trained rows: the GA run with the median best fitness over the seeds; *_q1/_q3 "
      "are quartiles over seeds"};
  csv.columns = {"outcome",  "fitness",    "forward_m",     "lateral_m",           "rotation_deg",
                 "gyro_deg", "speed_mps",  "fitness_q1",    "fitness_q3",          "speed_q1",
                 "speed_q3", "slip_ratio", "support_ratio", "unreachable_updates", "evaluations",
                 "seeds",    "seed",       "slides"};
  for (auto& r : result.rows)
    csv.rows.push_back(
        {r.outcome, format_double(r.fitness), format_double(r.forward_m),
         format_double(r.lateral_m), format_double(r.rotation_deg), format_double(r.gyro_deg),
         format_double(r.speed_mps), format_double(r.fitness_q1), format_double(r.fitness_q3),
         format_double(r.speed_q1), format_double(r.speed_q3), format_double(r.slip_ratio),
         format_double(r.support_ratio), format_double(r.unreachable_updates),
         std::to_string(r.evaluations), std::to_string(r.seed ? o.seeds : 0),
         std::to_string(r.seed), r.slides ? "1" : "0"});
  write_csv(o.out + "/table.csv", csv);

  // table.md
  const auto ref = thesis_reference();
  std::ostringstream md;
  md << "# STEVE: the thesis's results table, reproduced and extended\n\n";
  md << "Produced by `gaitlab table --seeds " << o.seeds
     << (o.first_seed != 1 ? " --first-seed " + std::to_string(o.first_seed) : "")
     << " --generations " << o.generations << "` in " << fmt(result.seconds, 1)
     << " s of wall time on " << result.threads << " threads: " << result.evaluations
     << " rollouts of 5 s (" << fmt(result.evaluations * 5.0 / 60.0, 0)
     << " min of simulated walking; the thesis ran every rollout in real time in Webots).\n\n";
  md << "Protocol: rollouts of 5 s, fitness eq. (19) = 1000·Y − (10·X)² − rotation − gyro/2; GA "
        "population 10 with 40% elites, "
     << o.generations << " generations (" << ga_evals << " rollouts per run), seeds "
     << o.first_seed << ".." << o.first_seed + o.seeds - 1
     << ". Trained rows show the run with the median best fitness; the IQR columns give the "
        "spread over seeds. Angles in degrees.\n\n";
  const double basic_speed = result.rows[0].speed_mps;
  md << "## Ours\n\n| Outcome | Fitness | Forward Distance (m) | Lateral Distance (m) | Rotation "
        "(degrees) | Orientation (degrees) | Speed (m/s) | × Basic | Fitness IQR | Speed IQR (m/s) "
        "| Slip | Support | Rollouts |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (auto& r : result.rows) {
    md << "| " << r.outcome << (r.slides ? " ⚠ slides" : "") << " | " << fmt(r.fitness, 2) << " | "
       << fmt(r.forward_m, 4) << " | " << fmt(r.lateral_m, 5) << " | " << fmt(r.rotation_deg, 4)
       << " | " << fmt(r.gyro_deg, 4) << " | " << fmt(r.speed_mps, 5) << " | "
       << fmt(r.speed_mps / basic_speed, 2) << "× | ";
    if (r.seed)
      md << fmt(r.fitness_q1, 1) << "–" << fmt(r.fitness_q3, 1) << " | " << fmt(r.speed_q1, 4)
         << "–" << fmt(r.speed_q3, 4);
    else
      md << "– | –";
    md << " | " << fmt(r.slip_ratio, 3) << " | " << fmt(r.support_ratio, 3) << " | "
       << r.evaluations << " |\n";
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
  md << "\nSlip is the mean horizontal speed of feet in stance contact over the body speed; a "
        "row over 0.1 is flagged ⚠: it gains distance partly by sliding its feet, as the thesis's "
        "trained walk once slid on its back legs. Support is the share of control steps with the "
        "centre of mass over the support polygon.\n";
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
  md << "\n![NSGA-II fronts with the four outcomes](front.png)\n\nReplay any row: `gaitlab walk "
        "--params results/thesis/params/<outcome>.toml`.\n";
  write_file_atomic(o.out + "/table.md", md.str());

  if (o.plot) {
    const std::string script = source_path("tools/plot_front.py");
    const std::string cmd = "python3 '" + script + "' matrix --front '" + o.out +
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
