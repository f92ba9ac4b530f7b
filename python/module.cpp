// The `gaitlab` Python module's C++ half (the package is python/gaitlab/): bindings over the
// C++ API, not a second implementation. Problems from the catalogue (benchmarks/catalogue), a
// problem written in Python (python/py_problem.hpp), every optimiser of the registry with its
// OptimiserConfig fields as keyword arguments, the run driver through driver/optimise_job (the
// code `gaitlab optimise` runs, so the files are the CLI's), the indicators, non-dominated
// sorting and `gaitlab walk --json`'s record. Matrices are float64 NumPy arrays, one row per
// point. The GIL is released while gaitlab works; only a Python problem's evaluate takes it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/indicators.hpp"
#include "benchmarks/catalogue.hpp"
#include "benchmarks/problems.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/pareto.hpp"
#include "driver/optimise_job.hpp"
#include "driver/run_files.hpp"
#include "optimisers/registry.hpp"
#include "python/py_problem.hpp"
#include "robots/steve/walk_record.hpp"
#include "studies/experiment.hpp"

namespace py = pybind11;
using namespace gaitlab;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Rows of a 2-D array (one point each); `what` names it in errors. An empty (0, m) array gives
// no points.
std::vector<Vector> points_of(const py::object& v, const std::string& what) {
  Array a;
  try {
    a = Array::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2)
    throw InputError(what + " must be a 2-D array of numbers, one row per point");
  const std::size_t n = a.shape(0), m = a.shape(1);
  std::vector<Vector> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i].assign(a.data() + i * m, a.data() + (i + 1) * m);
  return out;
}

// points_of, refused unless every value is finite: what the indicators measure (naming the row
// and column of the first NaN or infinity).
std::vector<Vector> finite_points_of(const py::object& v, const std::string& what) {
  auto p = points_of(v, what);
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p[i].size(); ++j)
      if (!std::isfinite(p[i][j]))
        throw InputError(what + " row " + std::to_string(i) + " column " + std::to_string(j) +
                         " is " + format_double(p[i][j]) + ": indicators need finite values");
  return p;
}

Vector vector_of(const py::object& v, const std::string& what) {
  Array a;
  try {
    a = Array::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1) throw InputError(what + " must be a 1-D array of numbers");
  return Vector(a.data(), a.data() + a.shape(0));
}

// (n, cols) array; rows shorter than cols (a failed point's missing metrics) are NaN-filled.
py::array_t<double> matrix(const std::vector<const Vector*>& rows, std::size_t cols) {
  py::array_t<double> a({rows.size(), cols});
  double* p = a.mutable_data();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < cols; ++j)
      p[i * cols + j] = j < rows[i]->size() ? (*rows[i])[j] : std::nan("");
  return a;
}

py::array_t<double> matrix(const std::vector<Vector>& rows, std::size_t cols) {
  std::vector<const Vector*> ptrs;
  for (const Vector& r : rows) ptrs.push_back(&r);
  return matrix(ptrs, cols);
}

py::array_t<double> array(const Vector& v) {
  py::array_t<double> a(v.size());
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(double));
  return a;
}

template <class T>
py::array_t<std::int64_t> index_array(const std::vector<T>& v) {
  py::array_t<std::int64_t> a(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) a.mutable_data()[i] = static_cast<std::int64_t>(v[i]);
  return a;
}

// Same columns for every point.
std::size_t width(const std::vector<Vector>& points, const std::string& what) {
  if (points.empty()) return 0;
  for (const Vector& p : points)
    if (p.size() != points.front().size()) throw InputError(what + ": rows differ in length");
  return points.front().size();
}

// A catalogue problem with the settings it was made with, so a run of it is the CLI's run.
struct CatalogueProblem {
  std::string name;
  ProblemConfig config;
  bool gait_objectives_given = false;
  std::shared_ptr<const Problem> problem;  // made with `config` (gaits: all four objectives
                                           // unless given)
};

CatalogueProblem make_catalogue(const std::string& name, std::size_t objectives,
                                const std::optional<std::vector<std::string>>& gait_objectives,
                                const std::string& space, std::optional<double> seconds,
                                std::size_t position, std::size_t distance,
                                const std::optional<std::string>& engine) {
  CatalogueProblem c;
  c.name = name;
  c.config.objectives = objectives;
  c.config.position = position;
  c.config.distance = distance;
  if (gait_objectives) {
    c.config.gait_objectives = *gait_objectives;
    c.gait_objectives_given = true;
  }
  c.config.space = space;
  if (seconds) c.config.rollout.seconds = *seconds;
  if (engine) c.config.rollout.physics.engine = engine_from_name(*engine, "engine");
  const ProblemTraits traits = problem_traits(name);
  if ((gait_objectives && !traits.objective_choice) || (!space.empty() && !traits.space_file) ||
      ((seconds || engine) && !traits.physics))
    throw InputError(
        "gait_objectives, space, seconds and engine apply to gait problems only, not '" + name +
        "'");
  // The benchmarks check their own counts (make_benchmark: ZDT, bnh and osy have 2, DTLZ, WFG
  // and C-DTLZ any M >= 2); the other problems would ignore them.
  const auto benchmarks = benchmark_names();
  if (objectives && std::find(benchmarks.begin(), benchmarks.end(),
                              split_problem_spec(name).first) == benchmarks.end())
    throw InputError(
        "objectives applies to the benchmark problems (DTLZ, WFG, C-DTLZ take any "
        "M >= 2), not '" +
        name + "'");
  {
    py::gil_scoped_release nogil;  // a gait problem loads the robot
    c.problem = make_problem(name, c.config);
  }
  return c;
}

py::list objective_list(const Problem& p) {
  py::list out;
  for (const auto& o : p.objectives())
    out.append(py::make_tuple(o.name, o.sense == Sense::maximise ? "max" : "min", o.unit));
  return out;
}

// Every evaluation of `evals` as arrays: F, feasible, violation, metrics, reason.
py::dict evaluation_arrays(const Problem& problem, const std::vector<const Evaluation*>& evals) {
  std::vector<const Vector*> f, m;
  py::array_t<bool> feasible(evals.size());
  py::array_t<double> violation(evals.size());
  py::list reason;
  for (std::size_t i = 0; i < evals.size(); ++i) {
    f.push_back(&evals[i]->objectives);
    m.push_back(&evals[i]->metrics);
    feasible.mutable_data()[i] = evals[i]->feasible;
    violation.mutable_data()[i] = evals[i]->violation;
    reason.append(evals[i]->reason);
  }
  py::dict d;
  d["F"] = matrix(f, problem.objectives().size());
  d["feasible"] = feasible;
  d["violation"] = violation;
  d["metrics"] = matrix(m, problem.metric_names().size());
  d["reason"] = reason;
  return d;
}

std::vector<Evaluation> evaluate_points(const Problem& problem, const py::object& X,
                                        unsigned threads) {
  const std::vector<Vector> points = points_of(X, "X");
  for (const Vector& x : points)
    if (x.size() != problem.dimension())
      throw InputError("X has " + std::to_string(x.size()) + " columns; '" + problem.name() +
                       "' has " + std::to_string(problem.dimension()) + " variables");
  Evaluator evaluator(threads);
  py::gil_scoped_release nogil;
  return evaluator.evaluate(problem, points);
}

// The problem argument of optimise: a name, a gaitlab.Problem, or a Python problem object.
struct RunProblem {
  std::optional<CatalogueProblem> catalogue;
  std::shared_ptr<python::PyProblem> user;
};

RunProblem run_problem(const py::object& p) {
  RunProblem r;
  if (py::isinstance<py::str>(p))
    r.catalogue = make_catalogue(p.cast<std::string>(), 0, std::nullopt, "", std::nullopt, 0, 0,
                                 std::nullopt);
  else if (py::isinstance<CatalogueProblem>(p))
    r.catalogue = p.cast<CatalogueProblem>();
  else
    r.user = std::make_shared<python::PyProblem>(p);
  return r;
}

// Refuses an option `optimiser` would ignore, as `gaitlab optimise` does.
void check_option(const std::string& optimiser, const std::string& option) {
  const auto valid = optimiser_options(optimiser);
  for (const auto& v : valid)
    if (v == option) return;
  std::string list;
  for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
  throw InputError("option '" + option + "' does nothing for optimiser '" + optimiser +
                   "' (it takes " + list + ")");
}

std::size_t count_of(const py::object& v, const std::string& what) {
  // A wrong type is the caller's TypeError naming the parameter, not pybind's cast message.
  if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v))
    throw py::type_error(what + " must be an integer, got " +
                         std::string(py::str(py::type::of(v).attr("__name__"))));
  const long long n = v.cast<long long>();
  if (n < 0) throw InputError(what + " must be >= 0, got " + std::to_string(n));
  return static_cast<std::size_t>(n);
}

struct Generation {
  std::size_t generation, evaluations;
  std::vector<Vector> minimised;  // the population's objectives, all minimised
  std::vector<bool> feasible;
};

py::dict optimise(const py::object& problem_arg, const std::string& optimiser,
                  const py::object& population, const py::object& generations,
                  const py::object& evaluations, std::uint64_t seed, unsigned threads,
                  const std::string& out, bool resume, const std::vector<std::string>& constraints,
                  const std::string& start, const py::object& objective, const py::object& target,
                  const py::object& archive, const py::object& evaluations_per_generation,
                  const py::object& weights, const py::object& around_start, bool quiet, bool cache,
                  std::size_t checkpoint_every, double checkpoint_seconds,
                  const std::vector<std::string>& settings) {
  (void)optimiser_options(optimiser);  // an unknown name first: InputError listing them
  OptimiseJob job;
  job.optimiser = optimiser;
  OptimiserConfig& oc = job.optimiser_config;
  if (!population.is_none()) {
    check_option(optimiser, "population");
    oc.population = count_of(population, "population");
    if (oc.population == 0) throw InputError("population must be >= 1");
  }
  if (!objective.is_none()) {
    check_option(optimiser, "objective");
    oc.objective = count_of(objective, "objective");
  }
  if (!target.is_none()) {
    check_option(optimiser, "target");
    oc.target = target.cast<double>();
  }
  if (!archive.is_none()) {
    check_option(optimiser, "archive");
    oc.archive = count_of(archive, "archive");
  }
  if (!evaluations_per_generation.is_none()) {
    check_option(optimiser, "evaluations_per_generation");
    oc.evaluations_per_generation =
        count_of(evaluations_per_generation, "evaluations_per_generation");
  }
  if (!weights.is_none()) {
    check_option(optimiser, "weights");
    oc.scalarisation = Scalarisation::weighted_sum;
    oc.weights = vector_of(weights, "weights");
  }
  if (!around_start.is_none()) {
    check_option(optimiser, "around_start");
    oc.around_start = around_start.cast<bool>();
  }
  oc.settings = canonical_settings(optimiser, settings, "settings");
  if (!generations.is_none()) {
    job.generations = count_of(generations, "generations");
    if (job.generations == 0) throw InputError("generations must be >= 1");
  }
  if (!evaluations.is_none()) job.evaluations = count_of(evaluations, "evaluations");
  // As RunOptions: checkpoint_every 0 = no generation rule; checkpoint_seconds inf = no time rule.
  if (!(checkpoint_seconds >= 0))
    throw InputError("checkpoint_seconds must be >= 0 (inf: no time rule)");
  if (out.empty()) throw InputError("out: the run folder must not be empty");

  RunProblem rp = run_problem(problem_arg);
  if (rp.catalogue) {
    job.problem = rp.catalogue->name;
    job.problem_config = rp.catalogue->config;
    // The CLI's default objectives for this optimiser (a gait's fitness for a single-objective
    // one).
    if (!rp.catalogue->gait_objectives_given)
      give_objectives_for(job.problem_config, job.problem, optimiser_kind(optimiser));
  } else {
    job.problem = rp.user->name();
    job.problem_object = rp.user;
    job.constraints = rp.user->constraint_texts();
  }
  job.constraints.insert(job.constraints.end(), constraints.begin(), constraints.end());
  job.seed = seed;
  job.threads = threads;
  job.start = start;
  job.out = out;
  job.resume = resume;
  job.quiet = quiet;
  job.cache = cache;
  job.checkpoint_every = checkpoint_every;
  job.checkpoint_seconds = checkpoint_seconds;

  std::vector<Generation> history;
  std::vector<ObjectiveInfo> info;  // set before the run starts
  job.on_generation = [&history, &info](std::size_t g, std::size_t e, const Population& pop) {
    Generation row{g, e, {}, {}};
    for (const Individual& ind : pop) {
      row.minimised.push_back(minimised(ind.eval, info));
      row.feasible.push_back(ind.eval.feasible);
    }
    history.push_back(std::move(row));
    py::gil_scoped_acquire gil;  // Ctrl-C stops the run after a checkpointed generation
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  info = rp.catalogue ? job_problem(job)->objectives() : rp.user->objectives();

  OptimiseOutcome outcome;
  {
    py::gil_scoped_release nogil;
    outcome = run_job(job);
  }
  const Problem& problem = *outcome.problem;
  const Population& pop = outcome.run.population;
  py::dict r;
  std::vector<const Vector*> xs;
  std::vector<const Evaluation*> evals;
  for (const Individual& ind : pop) {
    xs.push_back(&ind.x);
    evals.push_back(&ind.eval);
  }
  r["X"] = matrix(xs, problem.dimension());
  for (auto [k, v] : evaluation_arrays(problem, evals)) r[k] = v;
  r["front"] = index_array(front_order(problem, pop));
  r["objectives"] = objective_list(problem);
  r["variable_names"] = problem.variable_names();
  r["metric_names"] = problem.metric_names();
  r["problem"] = job.problem;
  r["optimiser"] = optimiser;
  r["generations"] = outcome.run.generations;
  r["evaluations"] = outcome.run.evaluations;
  r["session_evaluations"] = outcome.run.session_evaluations;
  r["cache_hits"] = outcome.run.cache_hits;
  r["stopped_by"] = describe(outcome.run.stop);
  r["seconds"] = outcome.run.elapsed_s;
  r["resumed"] = outcome.run.resumed;
  r["criterion"] = outcome.criterion.describe(problem);
  r["best"] = outcome.has_best ? py::object(py::int_(outcome.best)) : py::object(py::none());
  r["best_value"] = outcome.has_best ? py::object(py::float_(outcome.best_value)) : py::none();
  r["front_size"] = outcome.front_size;
  r["summary"] = outcome.best_text;
  r["hypervolume"] = outcome.hypervolume;
  r["reference"] = outcome.reference;
  r["start"] = outcome.start_source;
  py::list h;
  for (const Generation& g : history) {
    py::dict row;
    row["generation"] = g.generation;
    row["evaluations"] = g.evaluations;
    row["F"] = matrix(g.minimised, info.size());
    py::array_t<bool> feasible(g.feasible.size());
    for (std::size_t i = 0; i < g.feasible.size(); ++i) feasible.mutable_data()[i] = g.feasible[i];
    row["feasible"] = feasible;
    h.append(row);
  }
  r["history"] = h;
  return r;
}

// Indicator of an obtained front against a true-front sample, both (n, m) minimised arrays.
template <double (*F)(const std::vector<Vector>&, const std::vector<Vector>&)>
double against_truth(const py::object& front, const py::object& truth) {
  const auto a = finite_points_of(front, "front"), b = finite_points_of(truth, "truth");
  if (!a.empty() && !b.empty() && width(a, "front") != width(b, "truth"))
    throw InputError("front and truth have different numbers of objectives");
  py::gil_scoped_release nogil;
  return F(a, b);
}

}  // namespace

namespace {

// gaitlab.experiment: the grid of `gaitlab experiment`, where a problem may also be an object
// (a gaitlab.problem(...) or one written in Python: it runs under its own name).
py::dict experiment(
    const py::list& problems, const std::vector<std::string>& optimisers, std::size_t seeds,
    std::size_t evaluations, std::size_t generations, std::size_t population,
    const std::string& baseline, unsigned threads, const std::string& out, bool quiet,
    const std::map<std::string, std::pair<std::string, std::vector<std::string>>>& variants) {
  ExperimentOptions o;
  for (const auto& [name, variant] : variants)
    o.variants[name] = {variant.first, canonical_settings(variant.first, variant.second,
                                                          "variants['" + name + "']")};
  for (const py::handle item : problems) {
    const py::object p = py::reinterpret_borrow<py::object>(item);
    if (py::isinstance<py::str>(p)) {
      o.problems.push_back(p.cast<std::string>());
      continue;
    }
    RunProblem rp = run_problem(p);
    ExperimentProblem ep;
    std::string name;
    if (rp.catalogue) {
      name = rp.catalogue->name;
      ep.problem = make_problem(name, rp.catalogue->config);
    } else {
      name = rp.user->name();
      ep.problem = rp.user;
      ep.constraints = rp.user->constraint_texts();
    }
    o.problems.push_back(name);
    o.problem_objects[name] = std::move(ep);
  }
  o.optimisers = optimisers;
  o.seeds = seeds;
  o.evaluations = evaluations;
  o.generations = generations;
  o.population = population;
  o.baseline = baseline;
  o.threads = threads;
  o.out = out;
  o.quiet = quiet;
  ExperimentResult r;
  {
    py::gil_scoped_release nogil;  // a Python problem takes the GIL back for its batches
    r = run_experiment(o);
  }
  py::list runs;
  for (const RunRecord& rec : r.runs) {
    py::dict d;
    d["problem"] = rec.problem;
    d["optimiser"] = rec.optimiser;
    d["seed"] = rec.seed;
    d["generations"] = rec.generations;
    d["evaluations"] = rec.evaluations;
    d["front_size"] = rec.front_size;
    for (const std::string& name : indicator_names())
      d[py::str(name)] = indicator_value(rec.indicators, name);
    runs.append(d);
  }
  py::dict result;
  result["runs"] = runs;
  result["executed"] = r.executed;
  result["resumed"] = r.resumed;
  result["skipped"] = r.skipped;
  result["out"] = out;
  return result;
}

}  // namespace

PYBIND11_MODULE(_gaitlab, m) {
  m.doc() = "gaitlab: multi-objective optimisation of legged-robot gaits (C++ core)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  m.def("problem_names", &problem_names, "Every catalogue problem name.");
  m.def("optimiser_names", &optimiser_names, "Every optimiser name, in registry order.");
  m.def(
      "optimiser_kind",
      [](const std::string& name) {
        return optimiser_kind(name) == OptimiserKind::single_objective ? "single_objective"
                                                                       : "multi_objective";
      },
      py::arg("name"),
      "'single_objective' or 'multi_objective', as the registry declares it (InputError for an "
      "unknown name).");
  m.def("optimisers_taking", &optimisers_taking, py::arg("option"),
        "The optimisers whose options hold `option` (registry order, a family as 'nlopt:*').");
  m.def(
      "optimiser_settings",
      [](const std::string& name) {
        py::dict d;
        for (const OptimiserSetting& s : optimiser_settings(name))
          d[py::str(s.key)] = py::make_tuple(s.default_value, s.help);
        return d;
      },
      py::arg("name"),
      "The optimiser's own settings (optimise(settings=...), experiment(variants=...)): "
      "{key: (default as text, meaning)}");
  m.def("optimiser_options", &optimiser_options, py::arg("name"),
        "The keyword options optimiser `name` takes (besides the run's budget and seed).");

  py::class_<CatalogueProblem>(m, "Problem", "A problem of gaitlab's catalogue (gaitlab.problem).")
      .def_property_readonly("name", [](const CatalogueProblem& c) { return c.problem->name(); })
      .def_property_readonly("dimension",
                             [](const CatalogueProblem& c) { return c.problem->dimension(); })
      .def_property_readonly("lower",
                             [](const CatalogueProblem& c) { return array(c.problem->lower()); })
      .def_property_readonly("upper",
                             [](const CatalogueProblem& c) { return array(c.problem->upper()); })
      .def_property_readonly("integer",
                             [](const CatalogueProblem& c) { return c.problem->integer(); })
      .def_property_readonly("variable_names",
                             [](const CatalogueProblem& c) { return c.problem->variable_names(); })
      .def_property_readonly(
          "objectives", [](const CatalogueProblem& c) { return objective_list(*c.problem); },
          "(name, 'min' | 'max', unit) per objective")
      .def_property_readonly("metric_names",
                             [](const CatalogueProblem& c) { return c.problem->metric_names(); })
      .def_property_readonly(
          "reference_point",
          [](const CatalogueProblem& c) { return array(c.problem->reference_point()); },
          "The conventional hypervolume reference point (minimised space); empty when none")
      .def_property_readonly("settings",
                             [](const CatalogueProblem& c) { return c.problem->settings(); })
      .def(
          "evaluate",
          [](const CatalogueProblem& c, const py::object& X, unsigned threads) {
            const auto e = evaluate_points(*c.problem, X, threads);
            std::vector<const Vector*> f;
            for (const auto& v : e) f.push_back(&v.objectives);
            return matrix(f, c.problem->objectives().size());
          },
          py::arg("X"), py::arg("threads") = 0,
          "F (n, m) for the points X (n, dimension), raw values in the objectives' senses")
      .def(
          "evaluate_all",
          [](const CatalogueProblem& c, const py::object& X, unsigned threads) {
            const auto e = evaluate_points(*c.problem, X, threads);
            std::vector<const Evaluation*> p;
            for (const auto& v : e) p.push_back(&v);
            return evaluation_arrays(*c.problem, p);
          },
          py::arg("X"), py::arg("threads") = 0,
          "dict of F, feasible, violation, metrics (n, len(metric_names)), reason")
      .def(
          "true_front",
          [](const CatalogueProblem& c, std::size_t points) {
            const auto* b = dynamic_cast<const BenchmarkProblem*>(c.problem.get());
            if (!b) throw InputError("'" + c.name + "' has no known true front");
            if (points < 2) throw InputError("points must be >= 2");
            return matrix(b->true_front(points), c.problem->objectives().size());
          },
          py::arg("points") = 500,
          "A sample of the Pareto front (the benchmarks: analytic, or sampled for WFG), minimised")
      .def("__repr__",
           [](const CatalogueProblem& c) { return "gaitlab.problem('" + c.name + "')"; });

  m.def("problem", &make_catalogue, py::arg("name"), py::arg("objectives") = 0,
        py::arg("gait_objectives") = py::none(), py::arg("space") = "",
        py::arg("seconds") = py::none(), py::arg("position") = 0, py::arg("distance") = 0,
        py::arg("engine") = py::none(),
        "A catalogue problem (problem_names()): zdt1..zdt6, dtlz1..dtlz7, wfg1..wfg9, c1-dtlz1, "
        "c2-dtlz2, bnh, osy, sum-of-values, gait-basic, gait-tripod. objectives = M (or the name "
        "'dtlz2:5') for DTLZ, WFG and C-DTLZ; position, distance: WFG's k and l (0: k = 2(M - 1), "
        "l = 20); gait_objectives, space file, rollout seconds and engine (bullet or mujoco) for "
        "the gait problems.");

  m.def("_experiment", &experiment, py::arg("problems"), py::arg("optimisers"), py::arg("seeds"),
        py::arg("evaluations"), py::arg("generations"), py::arg("population"), py::arg("baseline"),
        py::arg("threads"), py::arg("out"), py::arg("quiet"), py::arg("variants"));

  m.def("_optimise", &optimise, py::arg("problem"), py::arg("optimiser"), py::arg("population"),
        py::arg("generations"), py::arg("evaluations"), py::arg("seed"), py::arg("threads"),
        py::arg("out"), py::arg("resume"), py::arg("constraints"), py::arg("start"),
        py::arg("objective"), py::arg("target"), py::arg("archive"),
        py::arg("evaluations_per_generation"), py::arg("weights"), py::arg("around_start"),
        py::arg("quiet"), py::arg("cache"), py::arg("checkpoint_every"),
        py::arg("checkpoint_seconds"), py::arg("settings"));

  m.def(
      "hypervolume",
      [](const py::object& points, const py::object& reference) {
        const auto p = finite_points_of(points, "points");
        const Vector ref = vector_of(reference, "reference");
        if (!p.empty() && width(p, "points") != ref.size())
          throw InputError("points have " + std::to_string(p.front().size()) +
                           " objectives, the reference " + std::to_string(ref.size()));
        py::gil_scoped_release nogil;
        return hypervolume(p, ref);
      },
      py::arg("points"), py::arg("reference"),
      "Exact hypervolume of minimised points (n, m) against a reference point (m,)");
  m.def("igd", &against_truth<igd>, py::arg("front"), py::arg("truth"),
        "Inverted generational distance of a minimised front to a true-front sample");
  m.def("igd_plus", &against_truth<igd_plus>, py::arg("front"), py::arg("truth"), "IGD+");
  m.def("gd", &against_truth<gd>, py::arg("front"), py::arg("truth"), "Generational distance");
  m.def("convergence", &against_truth<convergence>, py::arg("front"), py::arg("truth"),
        "Deb 2002 convergence metric (mean distance to the true front)");
  m.def("spread", &against_truth<spread>, py::arg("front"), py::arg("truth"),
        "Deb 2002 spread (Delta), 2 objectives");
  m.def(
      "nadir_reference",
      [](const py::object& points) {
        return array(nadir_reference(finite_points_of(points, "points")));
      },
      py::arg("points"),
      "Reference point of a set without a conventional one: nadir + 10% of the range");
  m.def(
      "nondominated",
      [](const py::object& points) {
        const auto p = points_of(points, "points");
        const std::size_t w = width(p, "points");
        std::vector<Vector> nd;
        {
          py::gil_scoped_release nogil;
          nd = nondominated(p);
        }
        return matrix(nd, w);
      },
      py::arg("points"),
      "The mutually non-dominated minimised points, duplicates removed, lexicographic order");
  m.def(
      "non_dominated_sort",
      [](const py::object& points) {
        const auto p = points_of(points, "points");
        (void)width(p, "points");
        std::vector<Front> fronts;
        {
          py::gil_scoped_release nogil;
          fronts = non_dominated_sort(p);
        }
        py::list out;
        for (const Front& f : fronts) out.append(index_array(f));
        return out;
      },
      py::arg("points"),
      "Fast non-dominated sort of minimised points: a list of index arrays, front 0 first");
  m.def(
      "crowding_distances",
      [](const py::object& points) {
        const auto p = points_of(points, "points");
        (void)width(p, "points");
        std::vector<double> d;
        {
          py::gil_scoped_release nogil;
          d = crowding_distances(p, non_dominated_sort(p));
        }
        return array(d);
      },
      py::arg("points"), "Crowding distance of every minimised point, each on its own front");

  m.def(
      "_walk",
      [](const std::optional<std::string>& gait, const std::string& params,
         std::optional<double> direction, std::optional<double> speed, std::optional<double> turn,
         const std::string& rotation_path, double seconds, const std::string& engine) {
        const auto path = steve::parse_rotation_path(rotation_path, "rotation_path");
        steve::WalkRequest req;
        req.physics.engine = engine_from_name(engine, "engine");
        req.gait = gait.value_or("basic");
        req.gait_given = gait.has_value();
        req.params = params;
        for (const auto& v : {direction, speed, turn})
          if (v && !std::isfinite(*v))
            throw InputError("direction, speed and turn must be finite when given");
        req.direction_deg = direction.value_or(NAN);  // NaN: the walk parameters' own
        req.speed_mps = speed.value_or(NAN);
        req.turn_degps = turn.value_or(NAN);
        req.seconds = seconds;
        req.rotation_path = path;
        std::string text;
        {
          py::gil_scoped_release nogil;
          static const auto robot = steve::Robot::load();
          text = steve::walk_record(steve::run_request(*robot, req)).dump();
        }
        return text;
      },
      py::arg("gait"), py::arg("params"), py::arg("direction"), py::arg("speed"), py::arg("turn"),
      py::arg("rotation_path"), py::arg("seconds"), py::arg("engine"));
}
