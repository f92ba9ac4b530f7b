#include "results/optimise_job.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "results/run_files.hpp"
#include "results/run_folder.hpp"
#include "robots/steve/gait_problem.hpp"

namespace gaitlab {

namespace {
int metric_index(const Problem& p, const std::string& name) {
  const auto names = p.metric_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

// Larger is better: the fitness metric when the problem records it, else the first objective.
double score(const Problem& p, const Individual& ind) {
  const int f = metric_index(p, "fitness");
  if (f >= 0) return ind.eval.metrics[f];
  const double v = ind.eval.objectives[0];
  return p.objectives()[0].sense == Sense::maximise ? v : -v;
}
}  // namespace

std::string job_config(const OptimiseJob& job, const Problem& problem) {
  toml::table t;
  t.insert("optimiser", job.optimiser);
  t.insert("problem", job.problem);
  t.insert("seed", std::to_string(job.seed));
  t.insert("population", static_cast<int64_t>(job.optimiser_config.population));
  t.insert("objective", static_cast<int64_t>(job.optimiser_config.objective));
  t.insert("around_start", job.optimiser_config.around_start);
  t.insert("evaluations_per_generation",
           static_cast<int64_t>(job.optimiser_config.evaluations_per_generation));
  toml::array objectives;
  for (auto& o : problem.objectives()) objectives.push_back(o.name);
  t.insert("objectives", objectives);
  t.insert("dtlz_objectives", static_cast<int64_t>(job.problem_config.objectives));
  t.insert("start", job.start);
  if (auto* g = dynamic_cast<const steve::GaitProblem*>(&problem)) {
    t.insert("space", g->space().describe());
    t.insert("rollout_seconds", g->rollout().seconds);
    t.insert("physics_substeps", g->rollout().physics.substeps);
    t.insert("preset", steve::to_toml(g->preset()));
  }
  std::ostringstream o;
  o << toml::toml_formatter(t, toml::format_flags::none);
  return o.str();
}

Vector start_point(const Problem& problem, const std::string& path, std::string* source) {
  if (!std::filesystem::exists(path)) throw InputError("start file '" + path + "' does not exist");
  if (path.size() > 5 && path.substr(path.size() - 5) == ".toml") {
    auto* g = dynamic_cast<const steve::GaitProblem*>(&problem);
    if (!g) throw InputError("a .toml start file needs a gait problem");
    const auto p = steve::load_walk_params(path, &g->preset());
    if (source) *source = "walk parameters " + path;
    return g->encode(p);
  }
  const Population front = read_front_csv(problem, path);
  if (front.empty()) throw InputError("start file '" + path + "' holds no points");
  if (source) *source = "row 1 of " + std::to_string(front.size()) + " rows read from " + path;
  return front.front().x;
}

OptimiseOutcome run_job(const OptimiseJob& job) {
  OptimiseOutcome out;
  out.problem = make_problem(job.problem, job.problem_config);
  const Problem& problem = *out.problem;
  auto optimiser = make_optimiser(job.optimiser, job.optimiser_config);
  Vector start;
  if (!job.start.empty()) start = start_point(problem, job.start, &out.start_source);
  Evaluator evaluator(job.threads);
  // Opened here so the lock also covers best.toml, written after the run.
  if (job.resume && !std::filesystem::exists(job.out))
    throw InputError("cannot resume '" + job.out + "': no such folder");
  RunFolder folder(job.out, "optimise");
  RunOptions ro;
  ro.folder = &folder;
  ro.generations = job.generations;
  ro.max_evaluations = job.evaluations;
  ro.seed = job.seed;
  ro.out_dir = job.out;
  ro.resume = job.resume;
  ro.quiet = job.quiet;
  ro.config_text = job_config(job, problem);
  ro.on_generation = job.on_generation;
  ro.summary = [&problem](const Population& pop) {
    double best = -INFINITY;
    std::size_t feasible = 0;
    for (auto& ind : pop)
      if (ind.eval.feasible) best = std::max(best, score(problem, ind)), ++feasible;
    std::ostringstream s;
    s << (metric_index(problem, "fitness") >= 0 ? "best fitness " : "best ") << best
      << "  feasible " << feasible << "/" << pop.size();
    return s.str();
  };
  out.run = run_optimisation(*optimiser, problem, evaluator, ro, start);
  for (std::size_t i = 0; i < out.run.population.size(); ++i) {
    const auto& ind = out.run.population[i];
    if (!ind.eval.feasible) continue;
    if (!out.has_best || score(problem, ind) > out.best_fitness) {
      out.best = i;
      out.has_best = true;
      out.best_fitness = score(problem, ind);
    }
  }
  if (auto* g = dynamic_cast<const steve::GaitProblem*>(&problem); g && out.has_best) {
    std::ostringstream o;
    o << "# best feasible point of " << job.optimiser << " on " << job.problem << ", seed "
      << job.seed << " (fitness " << format_double(out.best_fitness) << ")\n";
    o << steve::to_toml(g->decode(out.run.population[out.best].x));
    folder.write("best.toml", o.str());
  }
  return out;
}

}  // namespace gaitlab
