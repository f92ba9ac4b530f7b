#include "optimisers/random_search.hpp"

#include <algorithm>
#include <numeric>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

bool RandomSearchOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (population < 1) return fail("random: population must be >= 1, got 0");
  if (archive < 1) return fail("random: archive must be >= 1, got 0");
  return true;
}

RandomSearch::RandomSearch(RandomSearchOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

Population RandomSearch::archive_of(const Problem& problem, const Population& points) const {
  if (points.empty()) return {};
  const std::vector<Fitness> fit = fitness_of(points, problem.objectives());
  Front front = non_dominated_sort(fit).front();
  if (front.size() > options_.archive) {
    std::vector<Vector> f(fit.size());
    for (std::size_t i : front) f[i] = fit[i].f;
    const std::vector<double> d = crowding_distance(f, front);
    std::vector<std::size_t> order(front.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
    order.resize(options_.archive);
    std::sort(order.begin(), order.end());
    Front kept;
    for (std::size_t k : order) kept.push_back(front[k]);
    front = std::move(kept);
  }
  Population out;
  for (std::size_t i : front) out.push_back(points[i]);
  return out;
}

namespace {

std::vector<Vector> samples(const Problem& problem, std::size_t n, Rng& rng) {
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  std::vector<Vector> points;
  for (std::size_t i = 0; i < n; ++i) points.push_back(uniform_point(lo, hi, integer, rng));
  return points;
}

}  // namespace

Population RandomSearch::initialise(const Problem& problem, const Vector& start,
                                    const Evaluator& evaluator, Rng& rng) const {
  if (!start.empty() && start.size() != problem.dimension())
    throw InputError("random: start point has " + std::to_string(start.size()) + " values; '" +
                     problem.name() + "' needs " + std::to_string(problem.dimension()));
  std::vector<Vector> points;
  if (!start.empty()) {
    Vector x = start;
    repair(x, problem.lower(), problem.upper(), problem.integer());
    points.push_back(std::move(x));
  }
  for (Vector& x : samples(problem, options_.population - points.size(), rng))
    points.push_back(std::move(x));
  return archive_of(problem, evaluate_points(problem, evaluator, std::move(points)));
}

Population RandomSearch::evolve(const Problem& problem, const Population& current,
                                const Evaluator& evaluator, Rng& rng) const {
  Population all = current;
  for (Individual& ind :
       evaluate_points(problem, evaluator,
                       samples(problem, std::min(options_.population, evaluator.remaining()), rng)))
    all.push_back(std::move(ind));
  return archive_of(problem, all);
}

}  // namespace gaitlab
