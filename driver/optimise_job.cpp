#include "driver/optimise_job.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "analysis/indicators.hpp"
#include "core/constrained_problem.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
  return format_double(v);
}

std::string list(const std::vector<double>& v) {
  std::string out;
  for (double x : v) {
    if (!out.empty()) out += ',';
    out += number(x);
  }
  return out;
}

std::string short_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string with_unit(double v, const std::string& unit) {
  std::string out = short_number(v);
  if (!unit.empty() && unit != "-") out += " " + unit;
  return out;
}

// Index of the best point by `c` among feasible points (Kind::front: front_order's first row);
// population.size() when there is none.
std::size_t best_index(const Criterion& c, const Problem& problem, const Population& pop) {
  if (c.kind == Criterion::Kind::front) {
    const auto order = front_order(problem, pop);
    return order.empty() ? pop.size() : order.front();
  }
  const auto info = problem.objectives();
  const bool larger =
      c.kind == Criterion::Kind::objective && info[c.objective].sense == Sense::maximise;
  std::size_t best = pop.size();
  for (std::size_t i = 0; i < pop.size(); ++i) {
    if (!pop[i].eval.feasible) continue;
    const double v = criterion_value(c, problem, pop[i].eval);
    if (std::isnan(v)) continue;
    if (best == pop.size()) {
      best = i;
      continue;
    }
    const double b = criterion_value(c, problem, pop[best].eval);
    if (larger ? v > b : v < b) best = i;
  }
  return best;
}

// The progress line's reference when the problem has none: the nadir + 10% of the range of the
// first front the session reports, kept for the rest of the session, so the line's hypervolume
// only moves with the front (a moving nadir made it fall between generations).
struct ProgressReference {
  Vector point;
  std::size_t generation = 0;
};

// A multi-objective run's own figure: the hypervolume of its front in the minimised space, against
// the problem's conventional reference point, else (progress lines) the session's fixed
// reference, set from this front when still unset, else against the front's nadir + 10% of its
// range (0.1 max(1, |nadir|) where the range is 0), the rule of `gaitlab indicators`. `source`
// says which.
double front_hypervolume(const Problem& problem, const Population& pop,
                         const std::vector<std::size_t>& front, std::string& source,
                         ProgressReference* progress = nullptr, std::size_t generation = 0) {
  const auto info = problem.objectives();
  std::vector<Vector> points;
  for (std::size_t i : front) points.push_back(minimised(pop[i].eval, info));
  Vector ref = problem.reference_point();
  if (!ref.empty()) {
    std::ostringstream words;
    words << "reference";
    for (std::size_t k = 0; k < ref.size(); ++k) words << (k ? "," : " ") << short_number(ref[k]);
    source = words.str();
  } else if (progress) {
    if (progress->point.empty()) {
      progress->point = nadir_reference(points);
      progress->generation = generation;
    }
    ref = progress->point;
    source =
        "reference fixed at generation " + std::to_string(progress->generation) + "'s nadir + 10%";
  } else {
    ref = nadir_reference(points);
    source = "reference: the front's nadir + 10% of its range";
  }
  return hypervolume(points, ref);
}

// Words for the progress and closing lines: the run's own criterion, in its sense and unit.
// `progress` (progress lines only): the session's fixed reference, set on first use.
std::string best_words(const Criterion& c, const Problem& problem, const Population& pop,
                       std::size_t best, ProgressReference* progress = nullptr,
                       std::size_t generation = 0) {
  const auto info = problem.objectives();
  if (c.kind == Criterion::Kind::front) {
    const std::vector<std::size_t> front = nondominated_feasible(problem, pop);
    if (front.empty()) return "front empty (no point meets the constraints)";
    std::string source;
    const double hv = front_hypervolume(problem, pop, front, source, progress, generation);
    return "front of " + std::to_string(front.size()) + " feasible non-dominated points, " +
           "hypervolume " + short_number(hv) + " (" + source + "; best " + info[0].name + " " +
           with_unit(pop[best].eval.objectives[0], info[0].unit) + ")";
  }
  if (best == pop.size()) {
    double least = INFINITY;
    for (auto& ind : pop) least = std::min(least, ind.eval.violation);
    return "no point meets the constraints (least violation " + short_number(least) + ")";
  }
  const double v = criterion_value(c, problem, pop[best].eval);
  if (c.kind == Criterion::Kind::weighted_sum) return "best weighted sum " + short_number(v);
  return "best " + info[c.objective].name + " " + with_unit(v, info[c.objective].unit);
}

std::string feasible_words(const Population& pop) {
  std::size_t n = 0;
  for (auto& ind : pop) n += ind.eval.feasible ? 1 : 0;
  return "feasible " + std::to_string(n) + "/" + std::to_string(pop.size());
}

std::string constraint_words(const Problem& problem) {
  std::string out;
  for (const Constraint& c : problem.constraints()) {
    if (!out.empty()) out += ", ";
    out += constraint_text(c);
  }
  return out.empty() ? "none" : out;
}

}  // namespace

std::string Criterion::describe(const Problem& problem) const {
  const auto info = problem.objectives();
  switch (kind) {
    case Kind::objective: {
      const auto& o = info.at(objective);
      return o.name + (o.sense == Sense::maximise ? " (maximised" : " (minimised") +
             (o.unit.empty() || o.unit == "-" ? "" : ", " + o.unit) + ")";
    }
    case Kind::weighted_sum: {
      std::string s = "weighted sum ";
      for (std::size_t k = 0; k < weights.size(); ++k) {
        if (k) s += " + ";
        s += short_number(weights[k]);
        s += '*';
        s += info[k].name;
      }
      return s + " (minimised; maximised objectives negated)";
    }
    case Kind::front:
      return "Pareto front of " + std::to_string(info.size()) + " objectives";
  }
  return "?";
}

Criterion criterion_of(const OptimiseJob& job, const Problem& problem) {
  Criterion c;
  const auto& oc = job.optimiser_config;
  if (optimiser_takes(job.optimiser, "weights") &&
      oc.scalarisation == Scalarisation::weighted_sum) {
    c.kind = Criterion::Kind::weighted_sum;
    c.weights = oc.weights;
  } else if (optimiser_kind(job.optimiser) == OptimiserKind::single_objective) {
    c.objective = oc.objective;
  } else if (problem.objectives().size() > 1) {
    c.kind = Criterion::Kind::front;
  }
  if (c.kind == Criterion::Kind::objective && c.objective >= problem.objectives().size())
    throw InputError("objective index " + std::to_string(c.objective) + " out of range; '" +
                     problem.name() + "' has " + std::to_string(problem.objectives().size()) +
                     " objective(s)");
  if (c.kind == Criterion::Kind::weighted_sum && c.weights.size() != problem.objectives().size())
    throw InputError("--weights: " + std::to_string(c.weights.size()) + " weight(s) given; '" +
                     problem.name() + "' has " + std::to_string(problem.objectives().size()) +
                     " objective(s)");
  return c;
}

double criterion_value(const Criterion& c, const Problem& problem, const Evaluation& e) {
  if (c.kind == Criterion::Kind::objective) return e.objectives.at(c.objective);
  if (c.kind == Criterion::Kind::front) return e.objectives.at(0);
  const Vector m = minimised(e, problem.objectives());
  double s = 0.0;
  for (std::size_t k = 0; k < c.weights.size(); ++k) s += c.weights[k] * m.at(k);
  return s;
}

std::vector<std::pair<std::string, std::string>> job_fields(const OptimiseJob& job) {
  const OptimiserConfig& o = job.optimiser_config;
  const ProblemConfig& p = job.problem_config;
  std::string objectives;
  for (const auto& n : p.gait_objectives) {
    if (!objectives.empty()) objectives += ',';
    objectives += n;
  }
  std::string constraints;
  for (const auto& c : job.constraints) {
    if (!constraints.empty()) constraints += ' ';
    constraints += c;
  }
  std::vector<std::pair<std::string, std::string>> fields = {
      {"optimiser", job.optimiser},
      {"problem", job.problem},
      {"seed", std::to_string(job.seed)},
      {"start", job.start},
      {"constraints", constraints},
      {"population", std::to_string(o.population)},
      {"objective", std::to_string(o.objective)},
      {"target", o.target ? number(*o.target) : "none"},
      {"archive", std::to_string(o.archive)},
      {"evaluations_per_generation", std::to_string(o.evaluations_per_generation)},
      {"scalarisation",
       o.scalarisation == Scalarisation::weighted_sum ? "weighted_sum" : "objective"},
      {"weights", list(o.weights)},
      {"around_start", o.around_start ? "true" : "false"},
      {"dtlz_objectives", std::to_string(p.objectives)},
      {"gait_objectives", objectives},
      {"space", p.space},
  };
  // Only when given, so the configurations stored before these existed still match.
  if (!o.settings.empty()) fields.push_back({"optimiser_settings", settings_text(o.settings)});
  if (p.position) fields.push_back({"wfg_position", std::to_string(p.position)});
  if (p.distance) fields.push_back({"wfg_distance", std::to_string(p.distance)});
  return fields;
}

namespace {
// Problem::settings() as a TOML table: the stored configuration's and the MPI descriptor's.
toml::table problem_settings(const Problem& problem) {
  toml::table settings;
  for (const auto& [k, v] : problem.settings()) settings.insert(k, v);
  return settings;
}
}  // namespace

std::string job_config(const OptimiseJob& job, const Problem& problem) {
  toml::table t;
  for (const auto& [k, v] : job_fields(job)) t.insert(k, v);
  t.insert("criterion", criterion_of(job, problem).describe(problem));
  toml::array objectives;
  for (auto& o : problem.objectives()) objectives.push_back(o.name);
  t.insert("objectives", objectives);
  t.insert("problem_settings", problem_settings(problem));
  std::ostringstream o;
  o << toml::toml_formatter(t, toml::format_flags::none);
  return o.str();
}

std::unique_ptr<Problem> job_problem(const OptimiseJob& job) {
  std::shared_ptr<const Problem> shared = job.problem_object;
  if (!shared) {
    std::unique_ptr<Problem> inner = make_problem(job.problem, job.problem_config);
    if (job.constraints.empty()) return inner;
    shared = std::move(inner);
  }
  std::vector<Constraint> constraints;
  for (const auto& text : job.constraints) constraints.push_back(parse_constraint(*shared, text));
  // Without constraints the wrapper only forwards (the caller keeps its own object).
  return std::make_unique<ConstrainedProblem>(std::move(shared), std::move(constraints));
}

std::string job_descriptor(const OptimiseJob& job, const Problem& problem) {
  toml::table t;
  t.insert("problem", job.problem);
  t.insert("dtlz_objectives", static_cast<std::int64_t>(job.problem_config.objectives));
  t.insert("wfg_position", static_cast<std::int64_t>(job.problem_config.position));
  t.insert("wfg_distance", static_cast<std::int64_t>(job.problem_config.distance));
  toml::array objectives, constraints;
  for (const auto& n : job.problem_config.gait_objectives) objectives.push_back(n);
  for (const auto& c : job.constraints) constraints.push_back(c);
  t.insert("gait_objectives", objectives);
  t.insert("space", job.problem_config.space);
  t.insert("constraints", constraints);
  // The rollout physics a gait problem is built with (a worker's defaults otherwise): engine,
  // robust engines, sub-steps, servo law and gains; problem_settings below checks the result.
  const PhysicsOptions& physics = job.problem_config.rollout.physics;
  toml::array engines;
  for (auto e : job.problem_config.engines) engines.push_back(engine_name(e));
  t.insert("engine", engine_name(physics.engine));
  t.insert("engines", engines);
  t.insert("substeps", static_cast<std::int64_t>(physics.substeps));
  t.insert("servo", servo_name(physics.servo));
  t.insert("kp", physics.kp);
  t.insert("kd", physics.kd);
  t.insert("problem_settings", problem_settings(problem));
  std::ostringstream o;
  o << toml::toml_formatter(t, toml::format_flags::none);
  return o.str();
}

std::unique_ptr<Problem> descriptor_problem(const std::string& descriptor) {
  const toml::table t = toml::parse(descriptor);
  OptimiseJob job;
  job.problem = t["problem"].value_or(std::string());
  job.problem_config.objectives =
      static_cast<std::size_t>(t["dtlz_objectives"].value_or(std::int64_t{0}));
  job.problem_config.position =
      static_cast<std::size_t>(t["wfg_position"].value_or(std::int64_t{0}));
  job.problem_config.distance =
      static_cast<std::size_t>(t["wfg_distance"].value_or(std::int64_t{0}));
  job.problem_config.gait_objectives.clear();
  if (const auto* a = t["gait_objectives"].as_array())
    for (const auto& n : *a)
      job.problem_config.gait_objectives.push_back(n.value_or(std::string()));
  job.problem_config.space = t["space"].value_or(std::string());
  if (const auto* a = t["constraints"].as_array())
    for (const auto& c : *a) job.constraints.push_back(c.value_or(std::string()));
  PhysicsOptions& physics = job.problem_config.rollout.physics;
  physics.engine = engine_from_name(t["engine"].value_or(std::string("bullet")), "engine");
  if (const auto* a = t["engines"].as_array())
    for (const auto& e : *a)
      job.problem_config.engines.push_back(engine_from_name(e.value_or(std::string()), "engines"));
  physics.substeps = static_cast<int>(t["substeps"].value_or(std::int64_t{physics.substeps}));
  physics.servo =
      servo_from_name(t["servo"].value_or(std::string(servo_name(physics.servo))), "servo");
  physics.kp = t["kp"].value_or(physics.kp);
  physics.kd = t["kd"].value_or(physics.kd);
  std::unique_ptr<Problem> problem = job_problem(job);
  if (job_descriptor(job, *problem) != descriptor)
    throw std::runtime_error(
        "problem '" + job.problem + "' built on this rank has other settings than rank 0's: " +
        first_difference(descriptor, job_descriptor(job, *problem), "on rank 0", "here"));
  return problem;
}

Vector start_point(const Problem& problem, const std::string& path, std::string* source) {
  if (!fs::exists(path)) throw InputError("start file '" + path + "' does not exist");
  if (path.size() > 5 && path.substr(path.size() - 5) == ".toml") {
    Vector x = problem.read_point_file(path);
    if (x.empty())
      throw InputError("start file '" + path + "': problem '" + problem.name() +
                       "' has no point files; give a front .csv");
    if (source) *source = "point file " + path;
    return x;
  }
  const Population front = read_front_csv(problem, path);
  if (front.empty()) throw InputError("start file '" + path + "' holds no points");
  if (source) *source = "row 1 of " + std::to_string(front.size()) + " rows read from " + path;
  return front.front().x;
}

OptimiseOutcome run_job(const OptimiseJob& job) {
  OptimiseOutcome out;
  out.problem = job_problem(job);
  const Problem& problem = *out.problem;
  if (!job.optimiser_config.weights.empty() && !optimiser_takes(job.optimiser, "weights"))
    throw InputError("--weights applies to " + optimisers_taking("weights") + " only, not '" +
                     job.optimiser + "'");
  out.criterion = criterion_of(job, problem);
  auto optimiser = make_optimiser(job.optimiser, job.optimiser_config);
  optimiser->check(problem);
  Vector start;
  if (!job.start.empty()) start = start_point(problem, job.start, &out.start_source);
  Evaluator evaluator(job.threads);
  evaluator.set_remote(&problem, job_descriptor(job, problem));
  // Opened here so the lock also covers best.toml, written after the run.
  if (job.resume && !std::filesystem::exists(job.out))
    throw InputError("cannot resume '" + job.out + "': no such folder");
  RunFolder folder(job.out, "optimise");
  RunOptions ro;
  ro.folder = &folder;
  ro.generations = job.generations == 0 && job.evaluations == 0 ? 10 : job.generations;
  ro.max_evaluations = job.evaluations;
  ro.seed = job.seed;
  ro.out_dir = job.out;
  ro.resume = job.resume;
  ro.quiet = job.quiet;
  ro.cache = job.cache;
  ro.checkpoint_every = job.checkpoint_every;
  ro.checkpoint_seconds = job.checkpoint_seconds;
  ro.progress_interval_s = job.progress_interval_s;
  ro.config_text = job_config(job, problem);
  // The generation a progress line reports comes through on_generation, which runs first.
  std::size_t reported = 0;
  ro.on_generation = [&reported, &job](std::size_t g, std::size_t e, const Population& pop) {
    reported = g;
    if (job.on_generation) job.on_generation(g, e, pop);
  };
  const Criterion criterion = out.criterion;
  ProgressReference progress_reference;
  ro.summary = [&problem, criterion, &progress_reference, &reported](const Population& pop) {
    return best_words(criterion, problem, pop, best_index(criterion, problem, pop),
                      &progress_reference, reported) +
           "  " + feasible_words(pop);
  };
  out.run = run_optimisation(*optimiser, problem, evaluator, ro, start);
  const Population& pop = out.run.population;
  const std::size_t best = best_index(criterion, problem, pop);
  out.has_best = best < pop.size();
  out.best = out.has_best ? best : 0;
  if (out.has_best) out.best_value = criterion_value(criterion, problem, pop[best].eval);
  const auto order = front_order(problem, pop);
  for (std::size_t i : order) out.front_size += pop[i].eval.feasible ? 1 : 0;
  out.best_text = best_words(criterion, problem, pop, best);
  if (criterion.kind == Criterion::Kind::front) {
    const std::vector<std::size_t> front = nondominated_feasible(problem, pop);
    if (!front.empty()) out.hypervolume = front_hypervolume(problem, pop, front, out.reference);
  }

  // Point files. A multi-objective run writes every front row, so any member can be walked.
  const std::string head = "gaitlab optimise: " + job.optimiser + " on " + job.problem + ", seed " +
                           std::to_string(job.seed) + "\nconstraints: " + constraint_words(problem);
  if (out.has_best) {
    std::string why;
    if (criterion.kind == Criterion::Kind::front)
      why = "front.csv row 0 of " + std::to_string(order.size()) + " (individual " +
            std::to_string(best) + "): the feasible non-dominated point best in " +
            problem.objectives()[0].name +
            "; a multi-objective run has no single best, front/<row>.toml holds every row";
    else
      why = "best point by " + criterion.describe(problem) +
            " among the points that meet every constraint: " + out.best_text;
    const std::string text = problem.point_file(pop[best].x, head + "\n" + why);
    if (!text.empty()) folder.write("best.toml", text);
  }
  if (criterion.kind == Criterion::Kind::front && !order.empty() &&
      !problem.point_file(pop[order[0]].x, "").empty()) {
    // Rows of an earlier, larger front must not linger.
    for (const std::string& f : folder.entries("front"))
      if (std::regex_match(f, std::regex("[0-9]+\\.toml"))) folder.remove("front/" + f);
    fs::create_directories(folder.path("front"));
    for (std::size_t r = 0; r < order.size(); ++r) {
      folder.write(front_point_file(r),
                   problem.point_file(pop[order[r]].x, head + "\nfront.csv row " +
                                                           std::to_string(r) + " (individual " +
                                                           std::to_string(order[r]) + ")"));
    }
  }
  folder.finish();
  return out;
}

}  // namespace gaitlab
