#include "optimisers/nsga2.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

bool Nsga2Options::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (population < 4 || population % 2 != 0)
    return fail("nsga2: population must be even and >= 4, got " + std::to_string(population));
  if (const std::string e = variation_error("nsga2", eta_c, p_c, eta_m, p_m); !e.empty())
    return fail(e);
  return true;
}

Nsga2::Nsga2(Nsga2Options options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

Population Nsga2::initialise(const Problem& problem, const Vector& start,
                             const Evaluator& evaluator, Rng& rng) const {
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  Vector seed = start.empty() ? problem.default_point() : start;
  if (!seed.empty() && seed.size() != problem.dimension())
    throw InputError("nsga2: start point has " + std::to_string(seed.size()) + " values; '" +
                     problem.name() + "' needs " + std::to_string(problem.dimension()));
  std::vector<Vector> points;
  if (!seed.empty()) {
    repair(seed, lo, hi, integer);
    points.push_back(seed);
  }
  while (points.size() < options_.population) {
    if (options_.around_start && !seed.empty()) {
      Vector x = seed;
      polynomial_mutation(x, lo, hi, options_.eta_m, 1.0, rng);
      repair(x, lo, hi, integer);
      points.push_back(std::move(x));
    } else {
      points.push_back(uniform_point(lo, hi, integer, rng));
    }
  }
  return evaluate_points(problem, evaluator, std::move(points));
}

Population Nsga2::evolve(const Problem& problem, const Population& current,
                         const Evaluator& evaluator, Rng& rng) const {
  if (current.empty()) throw InputError("nsga2: cannot evolve an empty population");
  if (current.size() != options_.population)
    throw InputError("nsga2: population has " + std::to_string(current.size()) +
                     " individuals, options.population is " + std::to_string(options_.population));
  const std::vector<ObjectiveInfo> info = problem.objectives();
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const double p_m = options_.p_m > 0.0 ? options_.p_m : 1.0 / double(problem.dimension());

  // Parents: rank and crowding of the current population.
  std::vector<Fitness> fit = fitness_of(current, info);
  std::vector<Front> fronts = non_dominated_sort(fit);
  const std::vector<std::size_t> rank = front_ranks(fronts, current.size());
  std::vector<Vector> f(fit.size());
  for (std::size_t i = 0; i < fit.size(); ++i) f[i] = std::move(fit[i].f);  // fit is done with
  const std::vector<double> crowding = crowding_distances(f, fronts);

  // Tournament without replacement: every parent enters exactly two tournaments. The generation
  // that reaches the evaluation budget breeds only what is left of it (the first pairs of
  // winners); survivors are still `population` of parents plus offspring.
  const std::vector<std::size_t> winners = mating_selection(rank, crowding, rng);
  const std::size_t n_offspring = std::min(options_.population, evaluator.remaining());
  std::vector<Vector> offspring;
  offspring.reserve(n_offspring);
  for (std::size_t j = 0; j + 1 < winners.size() && offspring.size() < n_offspring; j += 2) {
    auto [c1, c2] = sbx_children(current[winners[j]].x, current[winners[j + 1]].x, lo, hi, integer,
                                 options_.eta_c, options_.p_c, options_.eta_m, p_m, rng);
    offspring.push_back(std::move(c1));
    if (offspring.size() < n_offspring) offspring.push_back(std::move(c2));
  }

  // (mu + lambda): parents then offspring, survivors by front, the split front by crowding.
  Population combined = parents_and_children(problem, evaluator, current, std::move(offspring));
  fit = fitness_of(combined, info);
  fronts = non_dominated_sort(fit);
  f.resize(fit.size());
  for (std::size_t i = 0; i < fit.size(); ++i) f[i] = std::move(fit[i].f);

  Population next;
  next.reserve(options_.population);
  for (const Front& front : fronts) {
    const std::size_t room = options_.population - next.size();
    if (room == 0) break;
    if (front.size() <= room) {
      for (std::size_t i : front) next.push_back(std::move(combined[i]));  // each index once
      continue;
    }
    const std::vector<double> d = crowding_distance(f, front);
    std::vector<std::size_t> order(front.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return d[a] > d[b]; });
    for (std::size_t k = 0; k < room; ++k) next.push_back(std::move(combined[front[order[k]]]));
  }
  return next;
}

}  // namespace gaitlab
