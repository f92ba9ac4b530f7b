// gaitlab_pagmo_compare: a standing comparison of gaitlab's NSGA-II with pagmo's `nsga2` at
// identical settings (issue 19). Built only when CMake finds pagmo (Debian: libpagmo-dev); the
// library and the tests never need it.
//
// Both optimisers search the same gaitlab problem objects (benchmarks/problems.hpp; pagmo through
// a thin user-defined problem), and both final populations are measured by gaitlab's own
// hypervolume (analysis/indicators.hpp) and compared by its rank-sum test (analysis/stats),
// so the only difference is the optimiser. Writes into --out:
//   runs.csv        one row per (problem, optimiser, seed): evaluations, front size, hypervolume
//   comparison.csv  per problem: medians, quartiles, IQRs, two-sided rank-sum p, verdict
//   comparison.md   the same as a table, with the settings and the command that regenerates it
// With --timing it writes nothing and prints speed figures beside pagmo's instead (issue 14):
// NSGA-II on ZDT1, population 100, 1,000 generations, one thread, wall ms per generation (pagmo's
// evolve; gaitlab's evolve alone; gaitlab's whole run through driver/run, checkpoint every 1 and
// every 100 generations, and at the default cadence of one per second), and exact hypervolume of
// 2,000 points on the unit sphere in 4 and 5 objectives (pagmo's hypervolume::compute; gaitlab's
// analysis/indicators), each the median of interleaved repeats. Exit codes: 0 success, 2 bad
// input, 1 internal failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/config.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/hypervolume.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/indicators.hpp"
#include "analysis/stats.hpp"
#include "benchmarks/problems.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/process.hpp"
#include "core/rng.hpp"
#include "driver/run.hpp"
#include "optimisers/nsga2.hpp"

namespace gaitlab {
namespace {

// A gaitlab benchmark as a pagmo user-defined problem (pagmo needs it default-constructible).
struct PagmoProblem {
  std::shared_ptr<const BenchmarkProblem> problem;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return problem->evaluate(x).objectives;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {problem->lower(), problem->upper()};
  }
  pagmo::vector_double::size_type get_nobj() const { return problem->objectives().size(); }
  std::string get_name() const { return "gaitlab " + problem->name(); }
};

struct Settings {
  std::vector<std::string> problems = {"zdt1", "zdt2", "zdt3", "zdt4", "zdt6", "dtlz2"};
  std::size_t seeds = 31;
  std::size_t generations = 250;
  std::size_t population = 100;
  std::string out;  // required unless --timing: nothing writes into the source tree untold
};

// Deb 2002's settings, shared by both sides.
constexpr double eta_c = 20.0, p_c = 0.9, eta_m = 20.0;

struct RunResult {
  std::size_t evaluations = 0;
  std::size_t front = 0;  // points in the non-dominated front of the final population
  double hypervolume = 0;
};

RunResult measure(const std::vector<Vector>& objectives, const Vector& reference,
                  std::size_t evaluations) {
  const std::vector<Vector> front = nondominated(objectives);
  return {evaluations, front.size(), hypervolume(front, reference)};
}

RunResult run_gaitlab(const BenchmarkProblem& problem, const Settings& s, std::uint64_t seed) {
  Nsga2Options o;
  o.population = s.population;
  o.eta_c = eta_c;
  o.p_c = p_c;
  o.eta_m = eta_m;
  o.p_m = 1.0 / double(problem.dimension());
  const Nsga2 nsga2(o);
  const Evaluator evaluator(1);
  Rng rng(seed);
  Population pop = nsga2.initialise(problem, {}, evaluator, rng);
  for (std::size_t g = 0; g < s.generations; ++g) pop = nsga2.evolve(problem, pop, evaluator, rng);
  std::vector<Vector> f;
  for (const Individual& ind : pop)
    if (ind.eval.feasible) f.push_back(minimised(ind.eval, problem.objectives()));
  return measure(f, problem.default_reference(), evaluator.count());
}

RunResult run_pagmo(const std::shared_ptr<const BenchmarkProblem>& problem, const Settings& s,
                    std::uint64_t seed) {
  const pagmo::problem prob{PagmoProblem{problem}};
  const auto seed32 = static_cast<unsigned>(seed);
  pagmo::population pop(prob, s.population, seed32);
  const pagmo::algorithm algo{pagmo::nsga2(static_cast<unsigned>(s.generations), p_c, eta_c,
                                           1.0 / double(problem->dimension()), eta_m, seed32)};
  pop = algo.evolve(pop);
  return measure(pop.get_f(), problem->default_reference(),
                 static_cast<std::size_t>(pop.get_problem().get_fevals()));
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& x : v) out += (out.empty() ? "" : sep) + x;
  return out;
}

int run(const Settings& s, const std::string& command) {
  // Input checks first: nothing is written when one fails.
  if (s.seeds < 1) throw InputError("--seeds must be >= 1, got 0");
  if (s.generations < 1) throw InputError("--generations must be >= 1, got 0");
  if (s.population < 8 || s.population % 4 != 0)  // pagmo's nsga2: a multiple of 4, > 4
    throw InputError("--population must be a multiple of 4 and >= 8 (pagmo's nsga2), got " +
                     std::to_string(s.population));
  std::vector<std::shared_ptr<const BenchmarkProblem>> problems;
  for (const auto& name : s.problems) problems.push_back(make_benchmark(name));
  if (problems.empty()) throw InputError("--problems must name at least one problem");
  if (std::filesystem::exists(s.out) && !std::filesystem::is_directory(s.out))
    throw InputError("--out '" + s.out + "' exists and is not a folder");

  std::ostringstream runs, csv, md;
  runs << "# gaitlab and pagmo NSGA-II, one row per run (perf/pagmo_compare.cpp); run k "
          "uses seed k\n# for both. hypervolume: final population's non-dominated front, "
          "reference 1.1 per\n# objective (gaitlab's analysis/indicators); dimensionless. "
          "evaluations: count.\n"
       << "problem,optimiser,seed,evaluations,front_size,hypervolume\n";
  csv << "# gaitlab NSGA-II against pagmo " << PAGMO_VERSION
      << " nsga2 at identical settings (perf/pagmo_compare.cpp):\n# population " << s.population
      << ", " << s.generations << " generations, SBX eta_c " << eta_c << " p_c " << p_c
      << ", polynomial mutation eta_m " << eta_m << " p_m 1/n; seeds 1.." << s.seeds
      << ".\n# Hypervolume (dimensionless) of the final non-dominated front, reference "
         "1.1 per objective;\n# median and quartiles Hyndman-Fan type 7; p_value: two-sided "
         "Wilcoxon rank-sum, gaitlab\n# against pagmo; not_below: 1 when p_value > 0.05 or "
         "gaitlab's median is the larger.\n"
      << "problem,variables,objectives,runs,evaluations,gaitlab_median,gaitlab_q1,gaitlab_q3,"
         "gaitlab_iqr,pagmo_median,pagmo_q1,pagmo_q3,pagmo_iqr,p_value,not_below\n";
  md << "# gaitlab NSGA-II against pagmo's nsga2\n\n"
     << "Regenerate (a few minutes, one thread; build with libpagmo-dev installed):\n\n    "
     << command << "\n\n"
     << "Settings, identical on both sides: population " << s.population << ", " << s.generations
     << " generations (" << s.population * (s.generations + 1) << " evaluations), SBX eta_c "
     << eta_c << " and p_c " << p_c << ", polynomial mutation eta_m " << eta_m
     << " and p_m 1/n, uniform initial population; "
     << "seeds 1.." << s.seeds << " (gaitlab `Rng(k)`, pagmo population and algorithm seed k). "
     << "pagmo " << PAGMO_VERSION << " (Debian libpagmo-dev). Both search the same gaitlab "
     << "problem objects; both final populations are measured by gaitlab's hypervolume "
     << "(analysis/indicators.hpp; non-dominated front, reference 1.1 per objective) and "
     << "compared by its two-sided Wilcoxon rank-sum test (analysis/stats.hpp).\n\n"
     << "Cells: median hypervolume (IQR) over the seeds. not below: p > 0.05, or gaitlab's "
     << "median the larger.\n\n"
     << "| problem | n | M | gaitlab median (IQR) | pagmo median (IQR) | gaitlab - pagmo | p | "
        "not below |\n|---|---|---|---|---|---|---|---|\n";

  bool all_not_below = true;
  for (const auto& problem : problems) {
    std::vector<double> g, p;
    std::size_t g_evals = 0, p_evals = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 1; k <= s.seeds; ++k) {
      const RunResult a = run_gaitlab(*problem, s, k);
      const RunResult b = run_pagmo(problem, s, k);
      g.push_back(a.hypervolume);
      p.push_back(b.hypervolume);
      g_evals = a.evaluations;
      p_evals = b.evaluations;
      for (auto [name, r] : {std::pair{"gaitlab", a}, std::pair{"pagmo", b}})
        runs << problem->name() << "," << name << "," << k << "," << r.evaluations << "," << r.front
             << "," << format_double(r.hypervolume) << "\n";
    }
    if (g_evals != p_evals)
      throw std::runtime_error(problem->name() + ": gaitlab used " + std::to_string(g_evals) +
                               " evaluations, pagmo " + std::to_string(p_evals));
    const Quartiles qg = quartiles(g), qp = quartiles(p);
    const RankSumResult test = rank_sum_test(g, p);
    const bool not_below = test.p > 0.05 || qg.median >= qp.median;
    all_not_below = all_not_below && not_below;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << problem->name() << ": gaitlab " << qg.median << ", pagmo " << qp.median << ", p "
              << test.p << " (" << seconds << " s)\n";
    csv << problem->name() << "," << problem->dimension() << "," << problem->objectives().size()
        << "," << s.seeds << "," << g_evals << "," << format_double(qg.median) << ","
        << format_double(qg.q1) << "," << format_double(qg.q3) << "," << format_double(qg.iqr())
        << "," << format_double(qp.median) << "," << format_double(qp.q1) << ","
        << format_double(qp.q3) << "," << format_double(qp.iqr()) << "," << format_double(test.p)
        << "," << (not_below ? 1 : 0) << "\n";
    md << "| " << problem->name() << " | " << problem->dimension() << " | "
       << problem->objectives().size() << " | " << fixed(qg.median, 6) << " (" << fixed(qg.iqr(), 3)
       << ") | " << fixed(qp.median, 6) << " (" << fixed(qp.iqr(), 3) << ") | "
       << fixed(qg.median - qp.median, 3) << " | " << fixed(test.p, 3) << " | "
       << (not_below ? "yes" : "**no**") << " |\n";
  }
  md << "\nPer-run values: `runs.csv`; the same table with quartiles: `comparison.csv`.\n";

  std::filesystem::create_directories(s.out);
  const std::filesystem::path out(s.out);
  write_file_atomic((out / "runs.csv").string(), runs.str());
  write_file_atomic((out / "comparison.csv").string(), csv.str());
  write_file_atomic((out / "comparison.md").string(), md.str());
  std::cout << "wrote " << (out / "comparison.md").string() << ", comparison.csv, runs.csv; "
            << (all_not_below ? "gaitlab not below pagmo on any problem"
                              : "gaitlab below pagmo on some problem")
            << "\n";
  return 0;
}

double seconds_of(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The cases' medians over `repeats` rounds, each round running every case once (so a change of
// load hits them alike).
std::vector<double> interleaved(const std::vector<std::function<void()>>& cases, int repeats) {
  std::vector<std::vector<double>> t(cases.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t i = 0; i < cases.size(); ++i) t[i].push_back(seconds_of(cases[i]));
  std::vector<double> out;
  for (auto& v : t) out.push_back(median_of(v));
  return out;
}

int timing(int repeats) {
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 1) load[0] = -1;
  std::cout << "gaitlab_pagmo_compare --timing (pagmo " << PAGMO_VERSION << "; median of "
            << repeats << " interleaved repeats; load average " << load[0] << ")\n";
  const std::shared_ptr<const BenchmarkProblem> zdt1 = make_benchmark("zdt1");
  constexpr std::size_t kGenerations = 1000, kPopulation = 100;
  Nsga2Options o;
  o.population = kPopulation;
  o.eta_c = eta_c;
  o.p_c = p_c;
  o.eta_m = eta_m;
  o.p_m = 1.0 / double(zdt1->dimension());
  const Nsga2 nsga2(o);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gaitlab-pagmo-timing-" + std::to_string(::getpid()));
  // every: checkpoint every N generations (no time rule); 0: RunOptions' default (1 s).
  auto gaitlab_run = [&](std::size_t every) {
    std::filesystem::remove_all(dir);
    Evaluator evaluator(1);
    RunOptions ro;
    ro.generations = kGenerations;
    ro.out_dir = dir.string();
    ro.quiet = true;
    if (every > 0) {
      ro.checkpoint_every = every;
      ro.checkpoint_seconds = std::numeric_limits<double>::infinity();
    }
    (void)run_optimisation(nsga2, *zdt1, evaluator, ro);
  };
  // The CLI as a user meets it: `gaitlab optimise` beside this binary, progress lines on (to
  // /dev/null: a log's lines mode), its start-up cancelled by a 1-generation run.
  const std::string cli =
      (std::filesystem::read_symlink("/proc/self/exe").parent_path() / "gaitlab").string();
  auto cli_run = [&](std::size_t generations) {
    std::filesystem::remove_all(dir);
    const int code =
        run_program({cli, "optimise", "--problem", "zdt1", "--optimiser", "nsga2", "--population",
                     std::to_string(kPopulation), "--generations", std::to_string(generations),
                     "--threads", "1", "--out", dir.string()},
                    true, true);
    if (code != 0)
      throw std::runtime_error("'" + cli + " optimise' failed (exit " + std::to_string(code) + ")");
  };
  const std::vector<double> t =
      interleaved({[&] {
                     const pagmo::problem prob{PagmoProblem{zdt1}};
                     pagmo::population pop(prob, kPopulation, 1u);
                     const pagmo::algorithm algo{pagmo::nsga2(static_cast<unsigned>(kGenerations),
                                                              p_c, eta_c, o.p_m, eta_m, 1u)};
                     pop = algo.evolve(pop);
                   },
                   [&] {
                     const Evaluator evaluator(1);
                     Rng rng(1);
                     Population pop = nsga2.initialise(*zdt1, {}, evaluator, rng);
                     for (std::size_t g = 0; g < kGenerations; ++g)
                       pop = nsga2.evolve(*zdt1, pop, evaluator, rng);
                   },
                   [&] { gaitlab_run(1); }, [&] { gaitlab_run(100); }, [&] { gaitlab_run(0); },
                   [&] { cli_run(kGenerations + 1); }, [&] { cli_run(1); }},
                  repeats);
  const double cli_s = t[5] - t[6];
  std::filesystem::remove_all(dir);
  const double per = 1e3 / double(kGenerations);
  std::cout << std::fixed << std::setprecision(3)
            << "NSGA-II, ZDT1, population 100, 1000 generations, 1 thread [ms per generation]\n"
            << "  pagmo nsga2 evolve                    " << t[0] * per << "\n"
            << "  gaitlab Nsga2::evolve loop            " << t[1] * per << "  (" << t[1] / t[0]
            << "x pagmo)\n"
            << "  gaitlab run, checkpoint every gen     " << t[2] * per << "  (" << t[2] / t[0]
            << "x pagmo)\n"
            << "  gaitlab run, checkpoint every 100     " << t[3] * per << "  (" << t[3] / t[0]
            << "x pagmo)\n"
            << "  gaitlab run, default cadence (1 s)    " << t[4] * per << "  (" << t[4] / t[0]
            << "x pagmo)\n"
            << "  gaitlab optimise CLI, progress on     " << cli_s * per << "  (" << cli_s / t[0]
            << "x pagmo; 1001 minus 1 generation)\n";

  std::cout << "Exact hypervolume, 2000 points on the unit sphere, reference 1.1 [s]\n";
  for (std::size_t m : {4u, 5u}) {
    Rng rng(20261213);
    std::vector<Vector> pts;
    while (pts.size() < 2000) {
      Vector p(m);
      double norm = 0;
      for (double& c : p) {
        c = rng.uniform(1e-6, 1.0);
        norm += c * c;
      }
      for (double& c : p) c /= std::sqrt(norm);
      pts.push_back(p);
    }
    const Vector ref(m, 1.1);
    double hv_pagmo = 0, hv_gaitlab = 0;
    const std::vector<double> h =
        interleaved({[&] { hv_pagmo = pagmo::hypervolume(pts, false).compute(ref); },
                     [&] { hv_gaitlab = hypervolume(pts, ref); }},
                    repeats);
    std::cout << std::setprecision(4) << "  M = " << m << ": pagmo " << h[0] << ", gaitlab " << h[1]
              << " (" << h[1] / h[0] << "x pagmo); values " << std::setprecision(15) << hv_pagmo
              << " / " << hv_gaitlab << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  gaitlab::Settings s;
  CLI::App app{"gaitlab NSGA-II against pagmo's nsga2 at identical settings"};
  std::string problems = gaitlab::join(s.problems, ",");
  app.add_option("--problems", problems, "comma-separated benchmark problems");
  app.add_option("--seeds", s.seeds, "runs per optimiser and problem (seeds 1..N)");
  app.add_option("--generations", s.generations, "generations per run");
  app.add_option("--population", s.population, "population (a multiple of 4, pagmo's rule)");
  app.add_option("--out", s.out,
                 "output folder (--out results/pagmo_nsga2 regenerates the committed one)");
  int timing_repeats = 0;
  app.add_option("--timing", timing_repeats,
                 "print speed figures beside pagmo's (NSGA-II per generation, hypervolume) from "
                 "this many interleaved repeats, write nothing")
      ->check(CLI::Range(1, 1000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  s.problems.clear();
  std::stringstream in(problems);
  for (std::string item; std::getline(in, item, ',');) s.problems.push_back(item);
  // The command as given, for the table (argv[0] as typed).
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  try {
    if (timing_repeats > 0) return gaitlab::timing(timing_repeats);
    if (s.out.empty())
      throw gaitlab::InputError("--out: required (or --timing R, which writes nothing)");
    return gaitlab::run(s, command);
  } catch (const gaitlab::InputError& e) {
    std::cerr << "gaitlab_pagmo_compare: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gaitlab_pagmo_compare: internal error: " << e.what() << "\n";
    return 1;
  }
}
