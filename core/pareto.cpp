#include "core/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace gaitlab {

std::vector<Fitness> fitness_of(const Population& population,
                                const std::vector<ObjectiveInfo>& objectives) {
  std::vector<Fitness> out;
  out.reserve(population.size());
  for (const Individual& ind : population) {
    Fitness fit{minimised(ind.eval, objectives), ind.eval.feasible, ind.eval.violation};
    // NaN (a failed evaluation) counts as the worst value, which keeps dominance a strict
    // partial order: with NaN comparing false both ways it could form cycles and lose points.
    for (double& v : fit.f)
      if (std::isnan(v)) v = std::numeric_limits<double>::infinity();
    if (std::isnan(fit.violation)) fit.violation = std::numeric_limits<double>::infinity();
    out.push_back(std::move(fit));
  }
  return out;
}

bool dominates(const Vector& a, const Vector& b) {
  bool strictly = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) strictly = true;
  }
  return strictly;
}

bool constraint_dominates(const Fitness& a, const Fitness& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible) return a.violation < b.violation;
  return dominates(a.f, b.f);
}

namespace {

template <class Point, class Dominates>
std::vector<Front> sort_fronts(const std::vector<Point>& points, Dominates dom) {
  const std::size_t n = points.size();
  // Pass 1: n_p, how many points dominate p (each pair compared once, both directions).
  std::vector<std::size_t> dominated_by(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (dom(points[i], points[j]))
        ++dominated_by[j];
      else if (dom(points[j], points[i]))
        ++dominated_by[i];
    }
  std::vector<Front> fronts;
  Front current;
  std::vector<std::size_t> remaining;  // not yet in a front, ascending
  for (std::size_t i = 0; i < n; ++i) (dominated_by[i] == 0 ? current : remaining).push_back(i);
  // Pass 2: peel fronts; S_p is recomputed by scanning the remaining points.
  while (!current.empty()) {
    Front next;
    for (std::size_t p : current)
      for (std::size_t q : remaining)
        if (dominated_by[q] > 0 && dom(points[p], points[q]) && --dominated_by[q] == 0)
          next.push_back(q);
    std::sort(next.begin(), next.end());
    std::erase_if(remaining, [&](std::size_t q) { return dominated_by[q] == 0; });
    fronts.push_back(std::move(current));
    current = std::move(next);
  }
  // Unreachable for a strict partial order; guards against a caller's NaN-laden vectors.
  if (!remaining.empty()) fronts.push_back(std::move(remaining));
  return fronts;
}

// Two objectives, O(N log N) (the sweep of Jensen 2003 / ENS-BS): in lexicographic order of
// (f1, f2) every point's dominators come before it, and within a front f2 falls as f1 rises, so
// a front dominates p exactly when its last member does; p joins the first front that does not,
// which is its Deb rank (fronts are nested: if front k dominates p, so does front k - 1). Gives
// the same fronts as sort_fronts. `items` are indices into f, appended to `fronts`.
void sort_fronts_2d(const std::vector<const Vector*>& f, std::vector<std::size_t> items,
                    std::vector<Front>& fronts) {
  struct Key {
    double f0, f1;
    std::size_t i;
  };
  std::vector<Key> keys;  // copied out: the sort then touches no vector of the caller's
  keys.reserve(items.size());
  for (std::size_t i : items) keys.push_back({(*f[i])[0], (*f[i])[1], i});
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.f0 != b.f0) return a.f0 < b.f0;
    if (a.f1 != b.f1) return a.f1 < b.f1;
    return a.i < b.i;
  });
  const std::size_t first = fronts.size();
  std::vector<Key> last;  // last member of each new front
  for (const Key& q : keys) {
    auto dominated = [&](const Key& m) {
      return m.f1 < q.f1 || (m.f1 == q.f1 && m.f0 < q.f0);  // m.f0 <= q.f0 by the order
    };
    const auto k = static_cast<std::size_t>(
        std::partition_point(last.begin(), last.end(), dominated) - last.begin());
    if (k == last.size()) {
      last.push_back(q);
      fronts.emplace_back();
    }
    last[k] = q;
    fronts[first + k].push_back(q.i);
  }
  for (std::size_t k = first; k < fronts.size(); ++k) std::sort(fronts[k].begin(), fronts[k].end());
}

bool two_objectives_without_nan(const std::vector<const Vector*>& f) {
  for (const Vector* v : f)
    if (v->size() != 2 || std::isnan((*v)[0]) || std::isnan((*v)[1])) return false;
  return !f.empty();
}

}  // namespace

std::vector<Front> non_dominated_sort(const std::vector<Vector>& points) {
  std::vector<const Vector*> f;
  f.reserve(points.size());
  for (const Vector& p : points) f.push_back(&p);
  if (two_objectives_without_nan(f)) {
    std::vector<std::size_t> all(points.size());
    std::iota(all.begin(), all.end(), std::size_t{0});
    std::vector<Front> fronts;
    sort_fronts_2d(f, std::move(all), fronts);
    return fronts;
  }
  return sort_fronts(points, [](const Vector& a, const Vector& b) { return dominates(a, b); });
}

std::vector<Front> non_dominated_sort(const std::vector<Fitness>& points) {
  std::vector<const Vector*> f;
  f.reserve(points.size());
  for (const Fitness& p : points) f.push_back(&p.f);
  bool fast = true;
  for (const Fitness& p : points)
    fast = fast && !std::isnan(p.violation) && (!p.feasible || two_objectives_without_nan({&p.f}));
  if (!fast || points.empty())
    return sort_fronts(
        points, [](const Fitness& a, const Fitness& b) { return constraint_dominates(a, b); });
  // Feasible points by Pareto rank, then the infeasible ones, a front per violation value
  // (smaller violation dominates; equal ones do not dominate each other).
  std::vector<std::size_t> feasible, infeasible;
  for (std::size_t i = 0; i < points.size(); ++i)
    (points[i].feasible ? feasible : infeasible).push_back(i);
  std::vector<Front> fronts;
  if (!feasible.empty()) sort_fronts_2d(f, std::move(feasible), fronts);
  std::stable_sort(infeasible.begin(), infeasible.end(), [&](std::size_t a, std::size_t b) {
    return points[a].violation < points[b].violation;
  });
  for (std::size_t k = 0; k < infeasible.size(); ++k) {
    const std::size_t i = infeasible[k];
    if (k == 0 || points[infeasible[k - 1]].violation < points[i].violation) fronts.emplace_back();
    fronts.back().push_back(i);
  }
  return fronts;
}

std::vector<std::size_t> front_ranks(const std::vector<Front>& fronts, std::size_t n) {
  std::vector<std::size_t> rank(n, 0);
  for (std::size_t r = 0; r < fronts.size(); ++r)
    for (std::size_t i : fronts[r]) rank[i] = r;
  return rank;
}

std::vector<double> crowding_distance(const std::vector<Vector>& points, const Front& front) {
  const std::size_t k = front.size();
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (k <= 2) return std::vector<double>(k, inf);
  std::vector<double> distance(k, 0.0);
  const std::size_t m_count = points[front[0]].size();
  struct Entry {
    double value;
    std::size_t index, pos;  // index into points (the tie-break), position in `front`
  };
  std::vector<Entry> order(k);  // copied out: the sort touches no vector of the caller's
  for (std::size_t m = 0; m < m_count; ++m) {
    bool finite = true;
    for (std::size_t pos = 0; pos < k; ++pos) {
      order[pos] = {points[front[pos]][m], front[pos], pos};
      finite = finite && std::isfinite(order[pos].value);
    }
    if (!finite) continue;  // an infinite/NaN value has no meaningful spacing
    std::sort(order.begin(), order.end(), [](const Entry& a, const Entry& b) {
      return a.value != b.value ? a.value < b.value : a.index < b.index;
    });
    const double lo = order.front().value, hi = order.back().value;
    if (!(hi > lo)) continue;  // zero range: skip, no division by zero
    distance[order.front().pos] = inf;
    distance[order.back().pos] = inf;
    for (std::size_t i = 1; i + 1 < k; ++i)
      distance[order[i].pos] += (order[i + 1].value - order[i - 1].value) / (hi - lo);
  }
  return distance;
}

std::vector<double> crowding_distances(const std::vector<Vector>& points,
                                       const std::vector<Front>& fronts) {
  std::vector<double> out(points.size(), 0.0);
  for (const Front& front : fronts) {
    const std::vector<double> d = crowding_distance(points, front);
    for (std::size_t i = 0; i < front.size(); ++i) out[front[i]] = d[i];
  }
  return out;
}

Population non_dominated_feasible(const Population& population,
                                  const std::vector<ObjectiveInfo>& objectives) {
  const std::vector<Fitness> fit = fitness_of(population, objectives);
  std::vector<std::size_t> feasible;
  std::vector<Vector> points;
  for (std::size_t i = 0; i < fit.size(); ++i)
    if (fit[i].feasible) {
      feasible.push_back(i);
      points.push_back(fit[i].f);
    }
  Population out;
  if (points.empty()) return out;
  const std::vector<Front> fronts = non_dominated_sort(points);
  for (std::size_t j : fronts.front()) out.push_back(population[feasible[j]]);
  return out;
}

}  // namespace gaitlab
