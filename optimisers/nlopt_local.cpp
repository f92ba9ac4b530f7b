#include "optimisers/nlopt_local.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlopt.hpp>
#include <stdexcept>

#include "core/constrained_problem.hpp"
#include "core/error.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

namespace {

struct Algorithm {
  const char* name;
  nlopt::algorithm id;
};
constexpr Algorithm kAlgorithms[] = {{"LN_BOBYQA", nlopt::LN_BOBYQA},
                                     {"LN_COBYLA", nlopt::LN_COBYLA},
                                     {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
                                     {"LN_SBPLX", nlopt::LN_SBPLX}};

const Algorithm* find_algorithm(const std::string& name) {
  for (const Algorithm& a : kAlgorithms)
    if (name == a.name) return &a;
  return nullptr;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

double minimised_value(const Evaluation& e, const std::vector<ObjectiveInfo>& info, std::size_t k) {
  return info[k].sense == Sense::maximise ? -e.objectives[k] : e.objectives[k];
}

}  // namespace

std::vector<std::string> NloptLocal::algorithms() {
  std::vector<std::string> out;
  for (const Algorithm& a : kAlgorithms) out.push_back(a.name);
  return out;
}

bool NloptOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  const std::string me = "nlopt:" + algorithm;
  if (!find_algorithm(algorithm))
    return fail("nlopt: unknown algorithm '" + algorithm +
                "'; valid: " + joined(NloptLocal::algorithms()));
  if (evaluations_per_generation < 1)
    return fail(me + ": evaluations_per_generation must be >= 1, got 0");
  if (scalarisation == Scalarisation::weighted_sum) {
    if (weights.empty())
      return fail(me + ": weighted_sum needs one weight per objective, got none");
    for (double w : weights)
      if (!(w >= 0.0) || !std::isfinite(w))
        return fail(me + ": weights must be finite and >= 0, got " + std::to_string(w));
  }
  if (!(initial_step > 0.0 && initial_step <= 1.0))
    return fail(me + ": initial_step must be in (0, 1], got " + std::to_string(initial_step));
  if (!(xtol_rel >= 0.0))
    return fail(me + ": xtol_rel must be >= 0, got " + std::to_string(xtol_rel));
  if (!(penalty > 0.0) || !std::isfinite(penalty))
    return fail(me + ": penalty must be finite and > 0, got " + std::to_string(penalty));
  if (!(constraint_tolerance >= 0.0))
    return fail(me + ": constraint_tolerance must be >= 0, got " +
                std::to_string(constraint_tolerance));
  return true;
}

NloptLocal::NloptLocal(NloptOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

namespace {

void check_fit(const NloptOptions& o, const Problem& problem) {
  const std::size_t m = problem.objectives().size();
  const std::string me = "nlopt:" + o.algorithm;
  auto index_ok = [&](std::size_t k, const std::string& what) {
    if (k >= m)
      throw InputError(me + ": " + what + " index " + std::to_string(k) + " out of range; '" +
                       problem.name() + "' has " + std::to_string(m) + " objective(s)");
  };
  if (o.scalarisation != Scalarisation::weighted_sum) index_ok(o.objective, "objective");
  if (o.scalarisation == Scalarisation::weighted_sum && o.weights.size() != m)
    throw InputError(me + ": " + std::to_string(o.weights.size()) + " weight(s) given; '" +
                     problem.name() + "' has " + std::to_string(m) + " objective(s)");
  if (!problem.constraints().empty() && o.algorithm != "LN_COBYLA")
    throw InputError(me + " does not support constraints; use nlopt:LN_COBYLA (or ga, nsga2, " +
                     "random, which rank by constraint-domination)");
}

std::vector<std::size_t> free_genes(const Problem& problem) {
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < problem.dimension(); ++i)
    if (!integer[i] && hi[i] > lo[i]) out.push_back(i);
  return out;
}

// State shared with NLopt's C callbacks for one replay of the run.
struct Run {
  const NloptLocal* self;
  const Problem* problem;
  const Evaluator* evaluator;  // nullptr: replay only, never evaluate
  std::vector<std::size_t> free;
  Vector base;  // full point; free genes overwritten per call
  Vector lower, upper;
  std::size_t budget;                  // new evaluations allowed in this replay
  std::size_t fresh = 0;               // new evaluations so far
  Population records;                  // the run's points, start first, in evaluation order
  std::map<Vector, std::size_t> seen;  // point -> index in records
  std::vector<Constraint> constraints;

  const Evaluation& at(const double* z) {
    Vector x = base;
    for (std::size_t j = 0; j < free.size(); ++j)
      x[free[j]] = std::clamp(z[j], lower[free[j]], upper[free[j]]);
    if (auto it = seen.find(x); it != seen.end()) return records[it->second].eval;
    // Never exceed the generation's budget: the next evolve() replays up to here and goes on.
    if (!evaluator || fresh >= budget) throw nlopt::forced_stop();
    std::vector<Evaluation> e = evaluator->evaluate(*problem, {x});
    ++fresh;
    seen.emplace(x, records.size());
    records.push_back({std::move(x), std::move(e[0])});
    return records.back().eval;
  }
};

double objective_callback(unsigned, const double* z, double*, void* data) {
  Run& run = *static_cast<Run*>(data);
  return run.self->scalarise(*run.problem, run.at(z));
}

struct ConstraintData {
  Run* run;
  Constraint constraint;
};

double constraint_callback(unsigned, const double* z, double*, void* data) {
  const ConstraintData& c = *static_cast<ConstraintData*>(data);
  const Evaluation& e = c.run->at(z);
  const double penalty = c.run->self->options().penalty;
  if (evaluation_failed(*c.run->problem, e))
    return penalty + (std::isfinite(e.violation) ? e.violation : 0.0);
  const double g = constraint_gap(c.constraint, e);
  return std::isfinite(g) ? g : penalty;
}

// NLopt's own call limit: a safety net against an algorithm cycling on cached points. A constant,
// so every replay of a run stops at the same place.
constexpr int kMaxNloptCalls = 100000;

// Replays the NLopt run over `current` (current[0] its start) and continues it for at most
// `budget` new evaluations. Returns the records (current, then the new points); `converged` is
// true when NLopt stopped on its own rather than on the budget.
Population replay(const NloptLocal& self, const Problem& problem, const Population& current,
                  const Evaluator* evaluator, std::size_t budget, bool& converged) {
  const std::string me = self.name();
  if (current.empty()) throw InputError(me + ": cannot evolve an empty population");
  const Individual& start = current.front();
  Run run{&self,
          &problem,
          evaluator,
          free_genes(problem),
          start.x,
          problem.lower(),
          problem.upper(),
          budget,
          0,
          current,
          {},
          problem.constraints()};
  if (run.free.empty())
    throw InputError(me + ": '" + problem.name() +
                     "' has no continuous gene with lower < upper to refine");
  for (std::size_t i = 0; i < run.records.size(); ++i) run.seen.emplace(run.records[i].x, i);

  const std::size_t n = run.free.size();
  std::vector<double> lb(n), ub(n), z(n), step(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = run.free[j];
    lb[j] = run.lower[i];
    ub[j] = run.upper[i];
    z[j] = std::clamp(start.x[i], lb[j], ub[j]);
    step[j] = self.options().initial_step * (ub[j] - lb[j]);
  }
  nlopt::opt opt(find_algorithm(self.options().algorithm)->id, static_cast<unsigned>(n));
  opt.set_lower_bounds(lb);
  opt.set_upper_bounds(ub);
  opt.set_min_objective(objective_callback, &run);
  std::vector<ConstraintData> constraint_data;
  constraint_data.reserve(run.constraints.size());
  for (const Constraint& c : run.constraints) {
    constraint_data.push_back({&run, c});
    opt.add_inequality_constraint(constraint_callback, &constraint_data.back(),
                                  self.options().constraint_tolerance);
  }
  opt.set_maxeval(kMaxNloptCalls);
  opt.set_xtol_rel(self.options().xtol_rel);
  opt.set_initial_step(step);
  double value = 0.0;
  converged = true;
  try {
    opt.optimize(z, value);
  } catch (const nlopt::roundoff_limited&) {
    // Progress stalled at rounding level: the run is over.
  } catch (const nlopt::forced_stop&) {
    converged = false;  // our budget guard stopped it; the next generation goes on
  } catch (const std::invalid_argument& e) {
    throw InputError(me + ": NLopt rejected the problem '" + problem.name() + "': " + e.what());
  }
  return std::move(run.records);
}

}  // namespace

double NloptLocal::scalarise(const Problem& problem, const Evaluation& e) const {
  const double bad = options_.penalty + (std::isfinite(e.violation) ? e.violation : 0.0);
  if (evaluation_failed(problem, e)) return bad;
  const std::vector<ObjectiveInfo> info = problem.objectives();
  double s = 0.0;
  if (options_.scalarisation == Scalarisation::weighted_sum) {
    for (std::size_t k = 0; k < options_.weights.size(); ++k)
      s += options_.weights[k] * minimised_value(e, info, k);
  } else {
    s = minimised_value(e, info, options_.objective);
  }
  return std::isfinite(s) ? s : bad;
}

void NloptLocal::check(const Problem& problem) const {
  check_fit(options_, problem);
}

Population NloptLocal::initialise(const Problem& problem, const Vector& start,
                                  const Evaluator& evaluator, Rng&) const {
  check_fit(options_, problem);
  if (free_genes(problem).empty())
    throw InputError(name() + ": '" + problem.name() +
                     "' has no continuous gene with lower < upper to refine");
  const Vector lo = problem.lower(), hi = problem.upper();
  Vector x = start.empty() ? problem.default_point() : start;
  if (x.empty()) {
    x.resize(problem.dimension());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 * (lo[i] + hi[i]);
  }
  if (x.size() != problem.dimension())
    throw InputError(name() + ": start point has " + std::to_string(x.size()) + " values; '" +
                     problem.name() + "' needs " + std::to_string(problem.dimension()));
  repair(x, lo, hi, problem.integer());
  return evaluate_points(problem, evaluator, {x});
}

Population NloptLocal::evolve(const Problem& problem, const Population& current,
                              const Evaluator& evaluator, Rng&) const {
  check_fit(options_, problem);
  bool converged = false;
  return replay(*this, problem, current, &evaluator,
                std::min(options_.evaluations_per_generation, evaluator.remaining()), converged);
}

bool NloptLocal::done(const Problem& problem, const Population& population) const {
  if (!options_.stop_when_converged || population.empty()) return false;
  bool converged = false;
  (void)replay(*this, problem, population, nullptr, 0, converged);
  return converged;
}

std::size_t NloptLocal::best(const Problem& problem, const Population& pop) const {
  // (class, value), smaller is better: feasible by scalarise(), infeasible by violation.
  auto key = [&](const Evaluation& e) {
    return e.feasible ? std::pair{0, scalarise(problem, e)} : std::pair{1, e.violation};
  };
  std::size_t out = 0;
  for (std::size_t i = 1; i < pop.size(); ++i)
    if (key(pop[i].eval) < key(pop[out].eval)) out = i;
  return out;
}

}  // namespace gaitlab
