#include "optimisers/operators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace gaitlab {

namespace {

// beta_q for one side of bounded SBX: `beta` is 1 + 2 (distance to the bound) / (y2 - y1);
// alpha = 2 - beta^-(eta+1) renormalises the spread distribution to the feasible side.
double sbx_beta_q(double beta, double eta_c, double u) {
  const double alpha = 2.0 - std::pow(beta, -(eta_c + 1.0));
  if (u <= 1.0 / alpha) return std::pow(u * alpha, 1.0 / (eta_c + 1.0));
  return std::pow(1.0 / (2.0 - u * alpha), 1.0 / (eta_c + 1.0));
}

}  // namespace

std::pair<Vector, Vector> sbx_crossover(const Vector& a, const Vector& b, const Vector& lower,
                                        const Vector& upper, double eta_c, double p_c, Rng& rng) {
  Vector c1 = a, c2 = b;
  if (rng.uniform() > p_c) return {std::move(c1), std::move(c2)};
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (rng.uniform() > 0.5) continue;
    if (std::fabs(a[i] - b[i]) <= 1e-14) continue;
    const double y1 = std::min(a[i], b[i]), y2 = std::max(a[i], b[i]);
    const double lo = lower[i], hi = upper[i];
    const double u = rng.uniform();
    const double bq_lo = sbx_beta_q(1.0 + 2.0 * (y1 - lo) / (y2 - y1), eta_c, u);
    const double bq_hi = sbx_beta_q(1.0 + 2.0 * (hi - y2) / (y2 - y1), eta_c, u);
    double child1 = 0.5 * ((y1 + y2) - bq_lo * (y2 - y1));
    double child2 = 0.5 * ((y1 + y2) + bq_hi * (y2 - y1));
    child1 = std::clamp(child1, lo, hi);
    child2 = std::clamp(child2, lo, hi);
    if (rng.uniform() <= 0.5) std::swap(child1, child2);
    c1[i] = child1;
    c2[i] = child2;
  }
  return {std::move(c1), std::move(c2)};
}

void polynomial_mutation(Vector& x, const Vector& lower, const Vector& upper, double eta_m,
                         double p_m, Rng& rng) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (rng.uniform() > p_m) continue;
    const double lo = lower[i], hi = upper[i];
    if (!(hi > lo)) continue;
    const double y = std::clamp(x[i], lo, hi);
    const double delta1 = (y - lo) / (hi - lo), delta2 = (hi - y) / (hi - lo);
    const double u = rng.uniform();
    const double power = 1.0 / (eta_m + 1.0);
    double delta_q;
    if (u <= 0.5) {
      const double val = 2.0 * u + (1.0 - 2.0 * u) * std::pow(1.0 - delta1, eta_m + 1.0);
      delta_q = std::pow(val, power) - 1.0;
    } else {
      const double val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * std::pow(1.0 - delta2, eta_m + 1.0);
      delta_q = 1.0 - std::pow(val, power);
    }
    x[i] = std::clamp(y + delta_q * (hi - lo), lo, hi);
  }
}

std::pair<Vector, Vector> uniform_crossover(const Vector& a, const Vector& b, Rng& rng) {
  Vector c1 = a, c2 = b;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (rng.coin()) std::swap(c1[i], c2[i]);
  return {std::move(c1), std::move(c2)};
}

namespace {

double uniform_gene(double lo, double hi, bool integer, Rng& rng) {
  if (!integer) return rng.uniform(lo, hi);
  const double first = std::ceil(lo), last = std::floor(hi);
  if (!(last >= first)) return std::clamp(std::round(lo), lo, hi);  // no integer in the box
  return first + static_cast<double>(rng.below(static_cast<std::uint64_t>(last - first) + 1));
}

}  // namespace

void uniform_reset_mutation(Vector& x, const Vector& lower, const Vector& upper,
                            const std::vector<bool>& integer, double p, Rng& rng) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (rng.uniform() < p) x[i] = uniform_gene(lower[i], upper[i], integer[i], rng);
}

void repair(Vector& x, const Vector& lower, const Vector& upper, const std::vector<bool>& integer) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (integer[i]) {
      const double first = std::ceil(lower[i]), last = std::floor(upper[i]);
      x[i] = last >= first ? std::clamp(std::round(x[i]), first, last)
                           : std::clamp(x[i], lower[i], upper[i]);
    } else {
      x[i] = std::clamp(x[i], lower[i], upper[i]);
    }
  }
}

Vector uniform_point(const Vector& lower, const Vector& upper, const std::vector<bool>& integer,
                     Rng& rng) {
  Vector x(lower.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = uniform_gene(lower[i], upper[i], integer[i], rng);
  return x;
}

std::size_t crowded_tournament(std::size_t a, std::size_t b, const std::vector<std::size_t>& rank,
                               const std::vector<double>& crowding, Rng& rng) {
  if (rank[a] != rank[b]) return rank[a] < rank[b] ? a : b;
  if (crowding[a] != crowding[b]) return crowding[a] > crowding[b] ? a : b;
  return rng.coin() ? a : b;
}

std::vector<std::pair<std::size_t, std::size_t>> tournament_pairs(std::size_t n, Rng& rng) {
  if (n < 2 || n % 2 != 0)
    throw std::invalid_argument("tournament_pairs: n must be even and >= 2, got " +
                                std::to_string(n));
  std::vector<std::size_t> p(n), q(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = q[i] = i;
  // Fisher-Yates, both permutations in one loop as Deb's code draws them (swap with rnd(i, n-1)).
  for (std::size_t i = 0; i + 1 < n; ++i) {
    std::swap(p[i], p[i + rng.below(n - i)]);
    std::swap(q[i], q[i + rng.below(n - i)]);
  }
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  pairs.reserve(n);
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    pairs.emplace_back(p[k], p[k + 1]);
    pairs.emplace_back(p[k + 2], p[k + 3]);
    pairs.emplace_back(q[k], q[k + 1]);
    pairs.emplace_back(q[k + 2], q[k + 3]);
  }
  if (k < n) {  // n % 4 == 2: one tournament from each permutation, whose winners mate
    pairs.emplace_back(p[k], p[k + 1]);
    pairs.emplace_back(q[k], q[k + 1]);
  }
  return pairs;
}

std::vector<std::size_t> mating_selection(const std::vector<std::size_t>& rank,
                                          const std::vector<double>& crowding, Rng& rng) {
  const std::vector<std::pair<std::size_t, std::size_t>> pairs = tournament_pairs(rank.size(), rng);
  std::vector<std::size_t> winners;
  winners.reserve(pairs.size());
  for (auto [a, b] : pairs) winners.push_back(crowded_tournament(a, b, rank, crowding, rng));
  return winners;
}

std::size_t roulette(const std::vector<double>& weights, Rng& rng) {
  double total = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w))
      throw std::invalid_argument("roulette: weight " + std::to_string(w) +
                                  " is not finite and >= 0");
    total += w;
  }
  if (!(total > 0.0)) throw std::invalid_argument("roulette: weights sum to zero");
  const double r = rng.uniform() * total;
  double cumulative = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    cumulative += weights[i];
    if (r < cumulative) return i;
  }
  // Rounding can leave r == total: return the last index with positive weight.
  for (std::size_t i = weights.size(); i-- > 0;)
    if (weights[i] > 0.0) return i;
  return 0;
}

std::pair<Vector, Vector> sbx_children(const Vector& a, const Vector& b, const Vector& lower,
                                       const Vector& upper, const std::vector<bool>& integer,
                                       double eta_c, double p_c, double eta_m, double p_m,
                                       Rng& rng) {
  auto children = sbx_crossover(a, b, lower, upper, eta_c, p_c, rng);
  for (Vector* c : {&children.first, &children.second}) {
    polynomial_mutation(*c, lower, upper, eta_m, p_m, rng);
    repair(*c, lower, upper, integer);
  }
  return children;
}

std::string variation_error(const std::string& who, double eta_c, double p_c, double eta_m,
                            double p_m) {
  if (!(eta_c >= 0.0) || !std::isfinite(eta_c))
    return who + ": eta_c must be finite and >= 0, got " + std::to_string(eta_c);
  if (!(p_c >= 0.0 && p_c <= 1.0))
    return who + ": p_c must be in [0, 1], got " + std::to_string(p_c);
  if (!(eta_m >= 0.0) || !std::isfinite(eta_m))
    return who + ": eta_m must be finite and >= 0, got " + std::to_string(eta_m);
  if (!(p_m >= 0.0 && p_m <= 1.0))
    return who + ": p_m must be in [0, 1], got " + std::to_string(p_m);
  return "";
}

std::vector<Vector> start_and_uniform(const Problem& problem, const Vector& start, std::size_t n,
                                      Rng& rng, const std::string& who) {
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  Vector seed = start.empty() ? problem.default_point() : start;
  if (!seed.empty() && seed.size() != problem.dimension())
    throw InputError(who + ": start point has " + std::to_string(seed.size()) + " values; '" +
                     problem.name() + "' needs " + std::to_string(problem.dimension()));
  std::vector<Vector> points;
  if (!seed.empty()) {
    repair(seed, lo, hi, integer);
    points.push_back(seed);
  }
  while (points.size() < n) points.push_back(uniform_point(lo, hi, integer, rng));
  return points;
}

Population evaluate_points(const Problem& problem, const Evaluator& evaluator,
                           std::vector<Vector> points) {
  std::vector<Evaluation> evals = evaluator.evaluate(problem, points);
  Population out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = {std::move(points[i]), std::move(evals[i])};
  return out;
}

Population parents_and_children(const Problem& problem, const Evaluator& evaluator,
                                const Population& parents, std::vector<Vector> children) {
  Population pool;
  pool.reserve(parents.size() + children.size());
  pool.insert(pool.end(), parents.begin(), parents.end());
  for (Individual& child : evaluate_points(problem, evaluator, std::move(children)))
    pool.push_back(std::move(child));
  return pool;
}

}  // namespace gaitlab
