#include "optimisers/ga.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

bool GaOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (population < 2) return fail("ga: population must be >= 2, got " + std::to_string(population));
  if (elites >= population)
    return fail("ga: elites must be < population (" + std::to_string(population) + "), got " +
                std::to_string(elites));
  if (!(mutation_rate >= 0.0 && mutation_rate <= 1.0))
    return fail("ga: mutation_rate must be in [0, 1], got " + std::to_string(mutation_rate));
  if (!(epsilon > 0.0) || !std::isfinite(epsilon))
    return fail("ga: epsilon must be finite and > 0, got " + std::to_string(epsilon));
  if (target && std::isinf(*target))
    return fail("ga: target must be finite or NaN, got " + std::to_string(*target));
  return true;
}

Ga::Ga(GaOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

namespace {

void check_objective(const Problem& problem, std::size_t objective) {
  const std::size_t m = problem.objectives().size();
  if (objective >= m)
    throw InputError("ga: objective index " + std::to_string(objective) + " out of range; '" +
                     problem.name() + "' has " + std::to_string(m) + " objective(s)");
}

// "Larger is better" score of a feasible individual; nullopt when it has none to rank by.
std::optional<double> score(const Individual& ind, const ObjectiveInfo& info, std::size_t k) {
  if (!ind.eval.feasible || k >= ind.eval.objectives.size()) return std::nullopt;
  const double f = ind.eval.objectives[k];
  if (!std::isfinite(f)) return std::nullopt;
  return info.sense == Sense::maximise ? f : -f;
}

}  // namespace

std::vector<std::size_t> Ga::ranking(const Problem& problem, const Population& population) const {
  const ObjectiveInfo info = problem.objectives().at(options_.objective);
  std::vector<std::optional<double>> s(population.size());
  for (std::size_t i = 0; i < population.size(); ++i)
    s[i] = score(population[i], info, options_.objective);
  std::vector<std::size_t> order(population.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (s[a].has_value() != s[b].has_value()) return s[a].has_value();
    if (s[a]) return *s[a] > *s[b];
    return population[a].eval.violation < population[b].eval.violation;
  });
  return order;
}

// Roulette weights. The score is the objective as "larger is better". Roulette needs positive
// weights, so when the lowest feasible score is <= 0 every feasible score is shifted by
// (-min + epsilon): the worst feasible parent keeps the small probability epsilon / sum instead
// of none. Infeasible individuals rank below every feasible one: weight min(epsilon, lowest
// feasible weight) / 2. With nothing feasible, parents are drawn uniformly.
std::vector<double> Ga::selection_weights(const Problem& problem,
                                          const Population& population) const {
  const ObjectiveInfo info = problem.objectives().at(options_.objective);
  std::vector<std::optional<double>> s(population.size());
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < population.size(); ++i) {
    s[i] = score(population[i], info, options_.objective);
    if (s[i]) lowest = std::min(lowest, *s[i]);
  }
  if (std::isinf(lowest)) return std::vector<double>(population.size(), 1.0);
  const double shift = lowest <= 0.0 ? -lowest + options_.epsilon : 0.0;
  const double infeasible = 0.5 * std::min(options_.epsilon, lowest + shift);
  std::vector<double> w(population.size());
  for (std::size_t i = 0; i < population.size(); ++i) w[i] = s[i] ? *s[i] + shift : infeasible;
  return w;
}

Population Ga::initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                          Rng& rng) const {
  check_objective(problem, options_.objective);
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const std::size_t n = problem.dimension();
  const Vector base = start.empty() ? problem.default_point() : start;
  if (!base.empty() && base.size() != n)
    throw InputError("ga: start point has " + std::to_string(base.size()) + " values; '" +
                     problem.name() + "' needs " + std::to_string(n));
  const double rate = options_.mutation_rate > 0.0 ? options_.mutation_rate : 1.0 / double(n);
  std::vector<Vector> points;
  for (std::size_t i = 0; i < options_.population; ++i) {
    Vector x;
    if (base.empty()) {
      x = uniform_point(lo, hi, integer, rng);
    } else {
      x = base;
      uniform_reset_mutation(x, lo, hi, integer, rate, rng);
      repair(x, lo, hi, integer);
    }
    points.push_back(std::move(x));
  }
  return evaluate_points(problem, evaluator, std::move(points));
}

Population Ga::evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                      Rng& rng) const {
  check_objective(problem, options_.objective);
  if (current.empty()) throw InputError("ga: cannot evolve an empty population");
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const double rate =
      options_.mutation_rate > 0.0 ? options_.mutation_rate : 1.0 / double(problem.dimension());
  const std::vector<std::size_t> order = ranking(problem, current);
  const std::vector<double> weights = selection_weights(problem, current);
  const std::size_t n_elites = std::min(options_.elites, current.size());
  // The generation that reaches the evaluation budget breeds only what is left of it.
  const std::size_t n_children = std::min(
      options_.population - std::min(options_.population, n_elites), evaluator.remaining());

  std::vector<Vector> children;
  while (children.size() < n_children) {
    const Individual& a = current[roulette(weights, rng)];
    const Individual& b = current[roulette(weights, rng)];
    auto [c1, c2] = uniform_crossover(a.x, b.x, rng);
    const bool pair = options_.crossover == GaCrossover::two_children;
    for (Vector* c : {&c1, &c2}) {
      if (c == &c2 && !pair) break;
      uniform_reset_mutation(*c, lo, hi, integer, rate, rng);
      repair(*c, lo, hi, integer);
    }
    children.push_back(std::move(c1));
    if (pair && children.size() < n_children) children.push_back(std::move(c2));
  }
  Population next;
  for (std::size_t i = 0; i < n_elites; ++i) next.push_back(current[order[i]]);
  for (Individual& child : evaluate_points(problem, evaluator, std::move(children)))
    next.push_back(std::move(child));
  return next;
}

bool Ga::done(const Problem& problem, const Population& population) const {
  const std::vector<ObjectiveInfo> info = problem.objectives();
  if (options_.objective >= info.size()) return false;
  const Sense sense = info[options_.objective].sense;
  double target = std::numeric_limits<double>::quiet_NaN();
  if (options_.target)
    target = *options_.target;
  else if (sense == Sense::maximise)
    target = 10000.0;
  if (std::isnan(target)) return false;
  for (const Individual& ind : population) {
    if (!ind.eval.feasible || options_.objective >= ind.eval.objectives.size()) continue;
    const double f = ind.eval.objectives[options_.objective];
    if (sense == Sense::maximise ? f >= target : f <= target) return true;
  }
  return false;
}

}  // namespace gaitlab
