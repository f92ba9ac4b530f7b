#include "optimisers/smsemoa.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "analysis/hypervolume.hpp"
#include "core/error.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

bool SmsEmoaOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (population < 2)
    return fail("smsemoa: population must be >= 2, got " + std::to_string(population));
  if (offspring < 1 || offspring > population)
    return fail("smsemoa: offspring must be in 1..population (" + std::to_string(population) +
                "), got " + std::to_string(offspring));
  if (const std::string e = variation_error("smsemoa", eta_c, p_c, eta_m, p_m); !e.empty())
    return fail(e);
  if (samples < 100) return fail("smsemoa: samples must be >= 100, got " + std::to_string(samples));
  return true;
}

SmsEmoa::SmsEmoa(SmsEmoaOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

Population SmsEmoa::initialise(const Problem& problem, const Vector& start,
                               const Evaluator& evaluator, Rng& rng) const {
  return evaluate_points(problem, evaluator,
                         start_and_uniform(problem, start, options_.population, rng, "smsemoa"));
}

std::vector<double> hypervolume_contributions(const std::vector<Vector>& front,
                                              const Vector& reference, std::size_t samples,
                                              Rng& rng) {
  const std::size_t n = front.size(), m = reference.size();
  std::vector<double> c(n, 0.0);
  if (n == 0) return c;
  if (m == 2) {
    // Sorted by f1 (then f2), each member's exclusive box reaches the next member's f1 and the
    // previous member's f2 (the reference at the ends); a dominated member gets 0.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return front[a] < front[b]; });
    double prev_f2 = reference[1];
    for (std::size_t k = 0; k < n; ++k) {
      const Vector& p = front[order[k]];
      if (p[1] >= prev_f2 || p[0] >= reference[0]) continue;  // dominated or outside: 0
      double next_f1 = reference[0];
      for (std::size_t q = k + 1; q < n; ++q)
        if (front[order[q]][1] <= p[1]) {  // the first later member not dominated by p
          next_f1 = std::min(reference[0], front[order[q]][0]);
          break;
        }
      c[order[k]] = (next_f1 - p[0]) * (prev_f2 - p[1]);
      prev_f2 = p[1];
    }
    return c;
  }
  if (m <= kExactObjectives) return exclusive_contributions(front, reference);
  Vector lo(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    lo[j] = reference[j];
    for (const Vector& p : front) lo[j] = std::min(lo[j], p[j]);
  }
  double box = 1;
  for (std::size_t j = 0; j < m; ++j) box *= reference[j] - lo[j];
  std::vector<std::size_t> hits(n, 0);
  Vector s(m);
  for (std::size_t t = 0; t < samples; ++t) {
    for (std::size_t j = 0; j < m; ++j) s[j] = rng.uniform(lo[j], reference[j]);
    std::size_t owner = 0, count = 0;
    for (std::size_t i = 0; i < n && count < 2; ++i) {
      bool dominates_s = true;
      for (std::size_t j = 0; j < m && dominates_s; ++j) dominates_s = front[i][j] <= s[j];
      if (dominates_s) owner = i, ++count;
    }
    if (count == 1) ++hits[owner];
  }
  for (std::size_t i = 0; i < n; ++i) c[i] = box * double(hits[i]) / double(samples);
  return c;
}

namespace {

// True when every member is feasible, free of NaN, and none dominates another: then they form one
// front, the one non_dominated_sort gives (every index, ascending), found at a fraction of its
// cost (each pair compared once, both directions in one pass). The newest members' pairs go
// first, so a child that dominates or is dominated ends the check early.
bool one_front(const std::vector<Fitness>& f) {
  for (const Fitness& p : f) {
    if (!p.feasible) return false;
    for (double v : p.f)
      if (std::isnan(v)) return false;
  }
  for (std::size_t i = f.size(); i-- > 0;)
    for (std::size_t j = 0; j < i; ++j) {
      const Vector &a = f[i].f, &b = f[j].f;
      bool less = false, greater = false;
      for (std::size_t c = 0; c < a.size(); ++c) {
        less |= a[c] < b[c];
        greater |= a[c] > b[c];
      }
      if (less != greater) return false;  // one dominates the other
    }
  return true;
}

}  // namespace

std::size_t smsemoa_worst(const std::vector<Fitness>& f, std::size_t samples, Rng& rng) {
  // 2 objectives: non_dominated_sort is O(n log n) already.
  std::vector<Front> fronts;
  if (f.size() > 1 && f[0].f.size() >= 3 && one_front(f)) {
    fronts.emplace_back(f.size());
    std::iota(fronts.back().begin(), fronts.back().end(), std::size_t{0});
  } else {
    fronts = non_dominated_sort(f);
  }
  const Front& last = fronts.back();
  if (last.size() == 1 || !f[last.front()].feasible) return last.back();
  const std::size_t m = f[last.front()].f.size();
  Vector lo(m), hi(m);
  for (std::size_t j = 0; j < m; ++j) {
    lo[j] = hi[j] = f[last.front()].f[j];
    for (std::size_t i : last)
      lo[j] = std::min(lo[j], f[i].f[j]), hi[j] = std::max(hi[j], f[i].f[j]);
  }
  std::vector<Vector> scaled;
  scaled.reserve(last.size());
  for (std::size_t i : last) {
    Vector p(m);
    for (std::size_t j = 0; j < m; ++j) {
      const double range = hi[j] > lo[j] ? hi[j] - lo[j] : 1.0;
      p[j] = (f[i].f[j] - lo[j]) / range;
    }
    scaled.push_back(std::move(p));
  }
  const std::vector<double> c = hypervolume_contributions(scaled, Vector(m, 2.0), samples, rng);
  std::size_t worst = 0;
  for (std::size_t k = 1; k < c.size(); ++k)
    if (c[k] <= c[worst]) worst = k;  // ties: the highest index
  return last[worst];
}

Population SmsEmoa::evolve(const Problem& problem, const Population& current,
                           const Evaluator& evaluator, Rng& rng) const {
  if (current.size() != options_.population)
    throw InputError("smsemoa: population has " + std::to_string(current.size()) +
                     " individuals, options.population is " + std::to_string(options_.population));
  const std::vector<ObjectiveInfo> info = problem.objectives();
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const double p_m = options_.p_m > 0.0 ? options_.p_m : 1.0 / double(problem.dimension());
  Population pop = current;
  std::vector<Fitness> fit = fitness_of(pop, info);
  for (std::size_t done = 0; done < options_.population;) {
    const std::size_t lambda =
        std::min({options_.offspring, options_.population - done, evaluator.remaining()});
    if (lambda == 0) break;  // the evaluation budget is spent
    std::vector<Vector> children;
    children.reserve(lambda);
    for (std::size_t c = 0; c < lambda; ++c) {
      const std::size_t a = rng.below(pop.size());
      std::size_t b = rng.below(pop.size() - 1);
      if (b >= a) ++b;
      Vector y = sbx_crossover(pop[a].x, pop[b].x, lo, hi, options_.eta_c, options_.p_c, rng).first;
      polynomial_mutation(y, lo, hi, options_.eta_m, p_m, rng);
      repair(y, lo, hi, integer);
      children.push_back(std::move(y));
    }
    Population born = evaluate_points(problem, evaluator, std::move(children));
    const std::vector<Fitness> born_fit = fitness_of(born, info);
    for (std::size_t c = 0; c < born.size(); ++c) {
      pop.push_back(std::move(born[c]));
      fit.push_back(born_fit[c]);
    }
    while (pop.size() > options_.population) {
      const std::size_t w = smsemoa_worst(fit, options_.samples, rng);
      pop.erase(pop.begin() + static_cast<std::ptrdiff_t>(w));
      fit.erase(fit.begin() + static_cast<std::ptrdiff_t>(w));
    }
    done += lambda;
  }
  return pop;
}

}  // namespace gaitlab
