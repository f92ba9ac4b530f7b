#include "optimisers/moead.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/reference_directions.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

bool MoeadOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (population != 0 && population < 3)
    return fail("moead: population must be 0 (default) or >= 3, got " + std::to_string(population));
  if (neighbours < 2)
    return fail("moead: neighbours must be >= 2, got " + std::to_string(neighbours));
  if (!(delta >= 0.0 && delta <= 1.0))
    return fail("moead: delta must be in [0, 1], got " + std::to_string(delta));
  if (!(theta >= 0.0) || !std::isfinite(theta))
    return fail("moead: theta must be finite and >= 0, got " + std::to_string(theta));
  if (const std::string e = variation_error("moead", eta_c, p_c, eta_m, p_m); !e.empty())
    return fail(e);
  if (!(cr >= 0.0 && cr <= 1.0))
    return fail("moead: cr must be in [0, 1], got " + std::to_string(cr));
  if (!(f > 0.0) || !std::isfinite(f))
    return fail("moead: f must be finite and > 0, got " + std::to_string(f));
  return true;
}

Moead::Moead(MoeadOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

std::vector<Vector> Moead::weights(std::size_t m) const {
  if (m < 2)
    throw InputError("moead needs at least 2 objectives, the problem has " + std::to_string(m));
  if (options_.population == 0) return default_directions(m);
  if (das_dennis_count(m, 1) > options_.population)
    throw InputError("moead: population " + std::to_string(options_.population) + " is below the " +
                     std::to_string(m) + " weights of the smallest lattice");
  std::size_t p = 1;
  while (das_dennis_count(m, p + 1) <= options_.population) ++p;
  return das_dennis(m, p);
}

double decomposed(const Vector& f, const Vector& w, const Vector& z, Decomposition d,
                  double theta) {
  if (d == Decomposition::tchebycheff) {
    double g = -std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < f.size(); ++j)
      g = std::max(g, (w[j] == 0.0 ? 1e-6 : w[j]) * std::abs(f[j] - z[j]));
    return g;
  }
  double norm = 0, along = 0;
  for (std::size_t j = 0; j < f.size(); ++j) {
    norm += w[j] * w[j];
    along += (f[j] - z[j]) * w[j];
  }
  norm = std::sqrt(norm);
  const double d1 = along / norm;
  double d2 = 0;
  for (std::size_t j = 0; j < f.size(); ++j) {
    const double r = f[j] - z[j] - d1 * w[j] / norm;
    d2 += r * r;
  }
  return d1 + theta * std::sqrt(d2);
}

Population Moead::initialise(const Problem& problem, const Vector& start,
                             const Evaluator& evaluator, Rng& rng) const {
  return evaluate_points(
      problem, evaluator,
      start_and_uniform(problem, start, weights(problem.objectives().size()).size(), rng, "moead"));
}

namespace {

// Indices of the t weight vectors nearest to each (itself first: distance 0; ties by index).
std::vector<std::vector<std::size_t>> neighbourhoods(const std::vector<Vector>& w, std::size_t t) {
  std::vector<std::vector<std::size_t>> b(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> d;
    d.reserve(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) {
      double s = 0;
      for (std::size_t j = 0; j < w[i].size(); ++j) s += (w[i][j] - w[k][j]) * (w[i][j] - w[k][j]);
      d.push_back({s, k});
    }
    std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(t), d.end());
    for (std::size_t q = 0; q < t; ++q) b[i].push_back(d[q].second);
  }
  return b;
}

// Deb's constraint-domination first, then the subproblem value: does `child` replace `member`?
bool better(const Fitness& child, double g_child, const Fitness& member, double g_member) {
  if (child.feasible != member.feasible) return child.feasible;
  if (!child.feasible) return child.violation < member.violation;
  return g_child <= g_member;
}

}  // namespace

Population Moead::evolve(const Problem& problem, const Population& current,
                         const Evaluator& evaluator, Rng& rng) const {
  const std::vector<ObjectiveInfo> info = problem.objectives();
  const std::vector<Vector> w = weights(info.size());
  const std::size_t n = w.size();
  if (current.size() != n)
    throw InputError("moead: population has " + std::to_string(current.size()) +
                     " individuals, this problem's is " + std::to_string(n));
  const std::size_t t = std::min(options_.neighbours, n);
  const auto b = neighbourhoods(w, t);
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const double p_m = options_.p_m > 0.0 ? options_.p_m : 1.0 / double(problem.dimension());

  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  const std::size_t n_children = std::min(n, evaluator.remaining());

  std::vector<Vector> children;
  std::vector<bool> local(n_children);  // mated within the neighbourhood
  children.reserve(n_children);
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), std::size_t{0});
  for (std::size_t c = 0; c < n_children; ++c) {
    const std::size_t i = order[c];
    local[c] = rng.uniform() < options_.delta;
    const std::vector<std::size_t>& pool = local[c] ? b[i] : all;
    auto draw_two = [&](std::size_t* a, std::size_t* bb) {
      *a = pool[rng.below(pool.size())];
      do *bb = pool[rng.below(pool.size())];
      while (*bb == *a && pool.size() > 1);
    };
    Vector y;
    if (options_.variation == MoeadVariation::sbx) {
      std::size_t r1 = 0, r2 = 0;
      draw_two(&r1, &r2);
      y = sbx_crossover(current[r1].x, current[r2].x, lo, hi, options_.eta_c, options_.p_c, rng)
              .first;
    } else {
      std::size_t r2 = 0, r3 = 0;
      draw_two(&r2, &r3);
      y = current[i].x;
      const std::size_t forced = rng.below(y.size());
      for (std::size_t k = 0; k < y.size(); ++k)
        if (k == forced || rng.uniform() < options_.cr)
          y[k] = current[i].x[k] + options_.f * (current[r2].x[k] - current[r3].x[k]);
      repair(y, lo, hi, integer);
    }
    polynomial_mutation(y, lo, hi, options_.eta_m, p_m, rng);
    repair(y, lo, hi, integer);
    children.push_back(std::move(y));
  }
  Population evaluated = evaluate_points(problem, evaluator, std::move(children));

  Population next = current;
  std::vector<Fitness> fit = fitness_of(next, info);
  Vector z(info.size(), std::numeric_limits<double>::infinity());
  auto widen = [&](const Fitness& x) {
    if (!x.feasible) return;
    for (std::size_t j = 0; j < z.size(); ++j) z[j] = std::min(z[j], x.f[j]);
  };
  for (const Fitness& x : fit) widen(x);
  const std::vector<Fitness> child_fit = fitness_of(evaluated, info);
  for (std::size_t c = 0; c < evaluated.size(); ++c) {
    const std::size_t i = order[c];
    widen(child_fit[c]);
    std::vector<std::size_t> pool = local[c] ? b[i] : all;
    for (std::size_t k = pool.size(); k > 1; --k) std::swap(pool[k - 1], pool[rng.below(k)]);
    std::size_t replaced = 0;
    for (std::size_t k : pool) {
      if (options_.replacements && replaced >= options_.replacements) break;
      const double gc = child_fit[c].feasible ? decomposed(child_fit[c].f, w[k], z,
                                                           options_.decomposition, options_.theta)
                                              : 0.0;
      const double gm = fit[k].feasible
                            ? decomposed(fit[k].f, w[k], z, options_.decomposition, options_.theta)
                            : 0.0;
      if (!better(child_fit[c], gc, fit[k], gm)) continue;
      next[k] = evaluated[c];
      fit[k] = child_fit[c];
      ++replaced;
    }
  }
  return next;
}

}  // namespace gaitlab
