#include "analysis/hypervolume.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace gaitlab {

void check_dims(const std::vector<Vector>& points, std::size_t d, const char* what) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].size() != d)
      throw InputError(std::string(what) + ": point " + std::to_string(i + 1) + " has " +
                       std::to_string(points[i].size()) + " objectives, expected " +
                       std::to_string(d));
}

namespace {

// Points stored flat, row-major, `d` coordinates each: the recursion builds many small sets.
struct Flat {
  std::size_t d = 0;
  std::vector<double> v;
  std::size_t size() const { return d ? v.size() / d : 0; }
  const double* at(std::size_t i) const { return v.data() + i * d; }
};

// Weak dominance a <= b in every coordinate.
bool weakly_dominates(const double* a, const double* b, std::size_t d) {
  for (std::size_t c = 0; c < d; ++c)
    if (a[c] > b[c]) return false;
  return true;
}

// Non-dominated filter: after a lexicographic sort a point can only be weakly dominated by one
// before it, so each point is checked against the kept ones only.
Flat filter_nondominated(const Flat& in) {
  const std::size_t n = in.size(), d = in.d;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(in.at(a), in.at(a) + d, in.at(b), in.at(b) + d);
  });
  Flat out{d, {}};
  bool finite = true;
  for (double x : in.v) finite = finite && !std::isnan(x);
  if (finite && d == 2) {
    // Every kept point has f0 <= p's, so one weakly dominates p exactly when the smallest kept
    // f1 is <= p's: O(N log N).
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i : order) {
      const double* p = in.at(i);
      if (!out.v.empty() && least <= p[1]) continue;
      least = std::min(least, p[1]);
      out.v.insert(out.v.end(), p, p + d);
    }
    return out;
  }
  if (finite && d == 3) {
    // Kept points' (f1, f2) as a staircase (f2 falling as f1 rises): the step at or left of p's
    // f1 holds the least f2 of every kept point with f1 <= p's. O(N log N), the same points in
    // the same order as the scan below.
    std::map<double, double> stairs;
    for (std::size_t i : order) {
      const double* p = in.at(i);
      auto it = stairs.upper_bound(p[1]);
      if (it != stairs.begin() && std::prev(it)->second <= p[2]) continue;
      // p's step removes the steps it dominates in (f1, f2): f1 >= p's with f2 >= p's.
      it = stairs.lower_bound(p[1]);
      while (it != stairs.end() && it->second >= p[2]) it = stairs.erase(it);
      stairs[p[1]] = p[2];
      out.v.insert(out.v.end(), p, p + d);
    }
    return out;
  }
  for (std::size_t i : order) {
    const double* p = in.at(i);
    bool dominated = false;
    for (std::size_t k = out.size(); k-- > 0;)
      if (weakly_dominates(out.at(k), p, d)) {
        dominated = true;
        break;
      }
    if (!dominated) out.v.insert(out.v.end(), p, p + d);
  }
  return out;
}

double hv2(const Flat& s, const double* ref) {
  std::vector<std::pair<double, double>> p;
  for (std::size_t i = 0; i < s.size(); ++i) p.push_back({s.at(i)[0], s.at(i)[1]});
  std::sort(p.begin(), p.end());
  double area = 0, ymin = ref[1];
  for (auto [x, y] : p)
    if (y < ymin) {
      area += (ref[0] - x) * (ymin - y);
      ymin = y;
    }
  return area;
}

// 3-D: sweep up in f3; after each point joins, the (f1, f2) staircase of the points seen so far is
// updated and its area multiplies the slab height up to the next point.
double hv3(const Flat& s, const double* ref) {
  std::vector<std::size_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return s.at(a)[2] < s.at(b)[2]; });
  std::map<double, double> stair;  // x -> y, x increasing, y strictly decreasing
  double area = 0, volume = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const double* p = s.at(order[k]);
    const double px = p[0], py = p[1];
    auto after = stair.upper_bound(px);
    const bool dominated = after != stair.begin() && std::prev(after)->second <= py;
    if (!dominated) {
      auto it = stair.lower_bound(px);  // first x >= px
      double y_up = it == stair.begin() ? ref[1] : std::prev(it)->second;
      double x = px;
      // Area newly covered: integral over x of max(0, old height - py), old height a step function.
      while (it != stair.end() && it->second >= py) {  // dominated by p: removed
        area += (it->first - x) * (y_up - py);
        x = it->first;
        y_up = it->second;
        it = stair.erase(it);
      }
      area += ((it == stair.end() ? ref[0] : it->first) - x) * (y_up - py);
      stair.emplace_hint(it, px, py);
    }
    const double next_z = k + 1 < order.size() ? s.at(order[k + 1])[2] : ref[2];
    volume += area * (next_z - p[2]);
  }
  return volume;
}

double hv_rec(const Flat& s, const double* ref, bool use3d);

// Adds the (f1, f2) box [q, ref] to a staircase (x -> y, x increasing, y strictly decreasing) and
// returns the area it newly covers (0 when a step already covers q): hv3's update.
double stair_insert(std::map<double, double>& stair, double qx, double qy, const double* ref) {
  auto after = stair.upper_bound(qx);
  if (after != stair.begin() && std::prev(after)->second <= qy) return 0;
  auto it = stair.lower_bound(qx);  // first x >= qx
  double y_up = it == stair.begin() ? ref[1] : std::prev(it)->second;
  double x = qx, area = 0;
  while (it != stair.end() && it->second >= qy) {  // steps q dominates: removed
    area += (it->first - x) * (y_up - qy);
    x = it->first;
    y_up = it->second;
    it = stair.erase(it);
  }
  area += ((it == stair.end() ? ref[0] : it->first) - x) * (y_up - qy);
  stair.emplace_hint(it, qx, qy);
  return area;
}

// stair_insert on a sorted vector: the same steps and sums, no node allocations (the staircases
// of contributions3 hold at most the front's size).
double stair_insert(std::vector<std::pair<double, double>>& stair, double qx, double qy,
                    const double* ref) {
  using Step = std::pair<double, double>;
  const auto after = std::upper_bound(stair.begin(), stair.end(), qx,
                                      [](double x, const Step& e) { return x < e.first; });
  if (after != stair.begin() && std::prev(after)->second <= qy) return 0;
  const auto it = std::lower_bound(stair.begin(), stair.end(), qx,
                                   [](const Step& e, double x) { return e.first < x; });
  double y_up = it == stair.begin() ? ref[1] : std::prev(it)->second;
  double x = qx, area = 0;
  auto end = it;
  for (; end != stair.end() && end->second >= qy; ++end) {  // steps q dominates: removed
    area += (end->first - x) * (y_up - qy);
    x = end->first;
    y_up = end->second;
  }
  area += ((end == stair.end() ? ref[0] : end->first) - x) * (y_up - qy);
  if (it == end) {
    stair.insert(it, {qx, qy});
  } else {
    *it = {qx, qy};
    stair.erase(it + 1, end);
  }
  return area;
}

// The 3-D volume of p's box [p, ref] that the points of s not skipped leave uncovered: up in f3
// over them in the presorted f3 order `by3` (max(p3, r3) keeps it), the uncovered part of p's
// (f1, f2) box times each slab's height, stopping once one covers p's corner. `stair` is scratch
// (either stair_insert staircase); skip(j) leaves point j out.
template <class Stair, class Skip>
double exclusive3(const Flat& s, const std::vector<std::size_t>& by3, const double* p,
                  const double* ref, Stair& stair, Skip skip) {
  const double box = (ref[0] - p[0]) * (ref[1] - p[1]);
  stair.clear();
  double covered = 0, z = p[2], excl = 0;
  bool full = false;
  for (std::size_t k = 0; k < by3.size() && !full; ++k) {
    if (skip(by3[k])) continue;
    const double* r = s.at(by3[k]);
    const double qz = std::max(p[2], r[2]);
    if (qz >= ref[2]) break;
    excl += (box - covered) * (qz - z);
    z = qz;
    const double qx = std::max(p[0], r[0]), qy = std::max(p[1], r[1]);
    covered += stair_insert(stair, qx, qy, ref);
    full = qx == p[0] && qy == p[1];  // r covers p's whole (f1, f2) box from here up
  }
  if (!full) excl += (box - covered) * (ref[2] - z);
  return excl;
}

// WFG with 4 objectives left (the 3-D base case), the points given in f4 order (`by4`) and in f3
// order (`by3`), ascending, as indices into s: the exclusive 3-D volume of each point p over the
// points before it in f4 is swept directly (HV4D's scheme, Guerreiro, Fonseca, Emmerich 2012):
// up in f3 over the earlier points in the one f3 order (max(p3, r3) keeps it), the uncovered part
// of p's (f1, f2) box times each slab's height, stopping once an earlier point covers p's corner.
// No limit set is built, filtered or sorted. Dominated points and duplicates add nothing.
double wfg4_sorted(const Flat& s, const std::vector<std::size_t>& by4,
                   const std::vector<std::size_t>& by3, const double* ref) {
  const std::size_t n = by4.size();
  std::vector<std::size_t> rank4(s.size());
  for (std::size_t i = 0; i < n; ++i) rank4[by4[i]] = i;
  std::map<double, double> stair;
  double volume = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = s.at(by4[i]);
    const double height = ref[3] - p[3];
    if (height <= 0) continue;
    volume +=
        height * exclusive3(s, by3, p, ref, stair, [&](std::size_t j) { return rank4[j] >= i; });
  }
  return volume;
}

std::vector<std::size_t> order_by(const Flat& s, std::size_t c) {
  std::vector<std::size_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return s.at(a)[c] < s.at(b)[c]; });
  return order;
}

double wfg4(const Flat& s, const double* ref) {
  return wfg4_sorted(s, order_by(s, 3), order_by(s, 2), ref);
}

// WFG with 5 objectives: slices on f5 as wfg() does, each slice's exclusive 4-D volume over the
// limit set of the earlier points, with three savings, all exact:
// - the limit set is built only from an archive of the earlier points' 4-D projections that no
//   other earlier one weakly dominates (max(p, r') <= max(p, r) when r' <= r, so a dominated r
//   adds nothing to any later slice); on 2,000 points of the 5-D sphere it holds about half;
// - the limit set is filtered without a sort: the live point q of largest box [q, ref] cannot be
//   strictly dominated by another live one, so it is kept and every live point it weakly
//   dominates dropped, in one pass that also finds the next largest box (a tie in the product
//   can keep a dominated point, which adds nothing in wfg4);
// - the points are held by coordinate (struct of arrays) and reused across slices: the loops
//   allocate nothing and the compiler vectorises them.
double wfg5(const Flat& s, const double* ref) {
  const std::size_t n = s.size();
  const std::vector<std::size_t> by5 = order_by(s, 4);
  std::vector<double> a0(n), a1(n), a2(n), a3(n);         // the archive
  std::vector<double> q0(n), q1(n), q2(n), q3(n), qv(n);  // the limit set, qv = -box volume
  std::size_t na = 0;
  Flat kept{4, {}};
  kept.v.reserve(4 * n);
  double volume = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = s.at(by5[i]);
    const double height = ref[4] - p[4];
    if (height <= 0) continue;
    const double p0 = p[0], p1 = p[1], p2 = p[2], p3 = p[3];
    int covered = 0;  // an earlier point covers p's whole 4-D box: p adds nothing, now or later
    for (std::size_t j = 0; j < na; ++j) {
      const double a = std::max(p0, a0[j]), b = std::max(p1, a1[j]), c = std::max(p2, a2[j]),
                   d = std::max(p3, a3[j]);
      q0[j] = a, q1[j] = b, q2[j] = c, q3[j] = d;
      qv[j] = -((ref[0] - a) * (ref[1] - b)) * ((ref[2] - c) * (ref[3] - d));
      covered |= int(a == p0) & int(b == p1) & int(c == p2) & int(d == p3);
    }
    if (covered) continue;
    double excl = (ref[0] - p0) * (ref[1] - p1) * (ref[2] - p2) * (ref[3] - p3);
    if (na > 0) {
      double least = std::numeric_limits<double>::infinity();
      std::size_t at = 0;
      for (std::size_t j = 0; j < na; ++j)
        if (qv[j] < least) least = qv[j], at = j;
      kept.v.clear();
      for (std::size_t live = na; live > 0;) {
        const double m0 = q0[at], m1 = q1[at], m2 = q2[at], m3 = q3[at];
        kept.v.insert(kept.v.end(), {m0, m1, m2, m3});
        least = std::numeric_limits<double>::infinity();
        std::size_t w = 0;
        for (std::size_t k = 0; k < live; ++k) {
          const double a = q0[k], b = q1[k], c = q2[k], d = q3[k], e = qv[k];
          const bool dominated = (m0 <= a) & (m1 <= b) & (m2 <= c) & (m3 <= d);
          q0[w] = a, q1[w] = b, q2[w] = c, q3[w] = d, qv[w] = e;
          if (!dominated && e < least) least = e, at = w;
          w += !dominated;
        }
        live = w;
      }
      excl -= wfg4(kept, ref);
    }
    volume += height * excl;
    // p joins the archive; the archived points it dominates leave it.
    std::size_t w = 0;
    for (std::size_t j = 0; j < na; ++j) {
      const double a = a0[j], b = a1[j], c = a2[j], d = a3[j];
      a0[w] = a, a1[w] = b, a2[w] = c, a3[w] = d;
      w += !((p0 <= a) & (p1 <= b) & (p2 <= c) & (p3 <= d));
    }
    a0[w] = p0, a1[w] = p1, a2[w] = p2, a3[w] = p3;
    na = w + 1;
  }
  return volume;
}

// Slices on the last objective (WFG reference code): sorted by f_d ascending, point i owns the
// part of its (d-1)-box not covered by the points before it, for a height ref_d - f_d(i). That
// exclusive part is the inclusive box minus the hypervolume of the limit set
// {max(p_i, p_j) : j < i} (While et al. 2012, eq. for exclhv).
double wfg(const Flat& s, const double* ref, bool use3d) {
  const std::size_t n = s.size(), d = s.d, e = d - 1;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return s.at(a)[e] < s.at(b)[e]; });
  double volume = 0;
  Flat limit{e, {}};
  std::vector<double> q(e);
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = s.at(order[i]);
    const double height = ref[e] - p[e];
    if (height <= 0) continue;
    double incl = 1;
    for (std::size_t c = 0; c < e; ++c) incl *= ref[c] - p[c];
    limit.v.clear();
    bool covered = false;
    for (std::size_t j = 0; j < i && !covered; ++j) {
      const double* r = s.at(order[j]);
      bool same = true;
      for (std::size_t c = 0; c < e; ++c) {
        q[c] = std::max(p[c], r[c]);
        same = same && q[c] == p[c];
      }
      covered = same;  // an earlier point covers p's whole (d-1)-box
      limit.v.insert(limit.v.end(), q.begin(), q.end());
    }
    if (covered) continue;
    const double excl =
        limit.v.empty() ? incl : incl - hv_rec(filter_nondominated(limit), ref, use3d);
    volume += height * excl;
  }
  return volume;
}

double hv_rec(const Flat& s, const double* ref, bool use3d) {
  if (s.size() == 0) return 0;
  if (s.d == 1) {
    double best = ref[0];
    for (std::size_t i = 0; i < s.size(); ++i) best = std::min(best, s.at(i)[0]);
    return ref[0] - best;
  }
  if (s.d == 2) return hv2(s, ref);
  if (s.d == 3 && use3d) return hv3(s, ref);
  if (s.d == 4 && use3d) return wfg4(s, ref);
  if (s.d == 5 && use3d) return wfg5(s, ref);
  return wfg(s, ref, use3d);
}

double hypervolume_impl(const std::vector<Vector>& points, const Vector& reference, bool use3d) {
  const std::size_t d = reference.size();
  if (d == 0) throw InputError("hypervolume: the reference point has no objectives");
  check_dims(points, d, "hypervolume");
  Flat s{d, {}};
  for (auto& p : points) {
    bool inside = true;
    for (std::size_t c = 0; c < d; ++c) inside = inside && p[c] < reference[c];
    if (inside) s.v.insert(s.v.end(), p.begin(), p.end());
  }
  return hv_rec(filter_nondominated(s), reference.data(), use3d);
}

// Each point's exclusive 3-D contribution, one sweep per point (the inner loop of wfg4_sorted,
// over all other points): up in f3 over the others in one presorted f3 order (max(p3, r3) keeps
// it), the uncovered part of p's (f1, f2) box times each slab's height, stopping once another
// point covers p's corner. Exact for any points (a weakly dominating one stops the sweep at once);
// O(n^2 log n) at worst, much less when, as on a front, a few points soon cover p's corner.
void contributions3(const Flat& s, const double* ref, std::vector<double>& out) {
  const std::size_t n = s.size();
  const std::vector<std::size_t> by3 = order_by(s, 2);
  std::vector<std::pair<double, double>> stair;
  stair.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = exclusive3(s, by3, s.at(i), ref, stair, [&](std::size_t j) { return j == i; });
}

// The points of `q` that no other weakly dominates (and, when two boxes tie in volume, possibly a
// dominated one, which adds nothing to a hypervolume), without a sort: the live point of largest
// box [q, ref] has no live strict dominator but on such a tie, so it is kept and every live point
// it weakly dominates dropped, in one pass that also finds the next largest box. Reorders q.
// D: the dimension when known at compile time (the loops then unroll), 0 otherwise.
template <std::size_t D>
Flat filter_by_pivots_d(Flat& q, const double* ref) {
  const std::size_t d = D ? D : q.d;
  std::size_t live = q.size(), at = 0;
  std::vector<double> vol(live);  // minus the box volume: the least goes first
  for (std::size_t k = 0; k < live; ++k) {
    double v = -1;
    for (std::size_t c = 0; c < d; ++c) v *= ref[c] - q.at(k)[c];
    vol[k] = v;
    if (v < vol[at]) at = k;
  }
  Flat kept{d, {}};
  std::vector<double> m(d);
  double* const v = q.v.data();
  while (live > 0) {
    std::copy(v + at * d, v + at * d + d, m.begin());
    kept.v.insert(kept.v.end(), m.begin(), m.end());
    double least = std::numeric_limits<double>::infinity();
    std::size_t w = 0;
    for (std::size_t k = 0; k < live; ++k) {
      bool dominated = true;
      for (std::size_t c = 0; c < d; ++c) {
        const double x = v[k * d + c];
        dominated &= m[c] <= x;
        v[w * d + c] = x;
      }
      vol[w] = vol[k];
      if (!dominated && vol[w] < least) least = vol[w], at = w;
      w += !dominated;
    }
    live = w;
  }
  return kept;
}

Flat filter_by_pivots(Flat& q, const double* ref) {
  return q.d == 4 ? filter_by_pivots_d<4>(q, ref) : filter_by_pivots_d<0>(q, ref);
}

// One point's exclusive contribution among `s` (index `i`): its box less the hypervolume of the
// limit set {max(p, q) : q != p}, 0 when another point weakly dominates it.
double contribution_by_limit_set(const Flat& s, std::size_t i, const double* ref) {
  const std::size_t d = s.d;
  const double* p = s.at(i);
  Flat limit{d, {}};
  limit.v.reserve(s.v.size());
  for (std::size_t j = 0; j < s.size(); ++j) {
    if (j == i) continue;
    const double* r = s.at(j);
    bool same = true;
    for (std::size_t c = 0; c < d; ++c) {
      const double q = std::max(p[c], r[c]);
      same = same && q == p[c];
      limit.v.push_back(q);
    }
    if (same) return 0;
  }
  double box = 1;
  for (std::size_t c = 0; c < d; ++c) box *= ref[c] - p[c];
  return limit.v.empty() ? box
                         : std::max(0.0, box - hv_rec(filter_by_pivots(limit, ref), ref, true));
}

}  // namespace

std::vector<double> exclusive_contributions(const std::vector<Vector>& points,
                                            const Vector& reference) {
  const std::size_t d = reference.size();
  if (d == 0) throw InputError("exclusive_contributions: the reference point has no objectives");
  check_dims(points, d, "exclusive_contributions");
  // Only the points strictly inside the reference box: one outside adds nothing and covers
  // nothing inside.
  Flat s{d, {}};
  std::vector<std::size_t> owner;  // owner[k]: the index in `points` of s's point k
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool inside = true;
    for (std::size_t c = 0; c < d; ++c) inside = inside && points[i][c] < reference[c];
    if (!inside) continue;
    s.v.insert(s.v.end(), points[i].begin(), points[i].end());
    owner.push_back(i);
  }
  std::vector<double> c(s.size(), 0.0);
  if (d == 3) {
    contributions3(s, reference.data(), c);
  } else {
    for (std::size_t k = 0; k < s.size(); ++k)
      c[k] = contribution_by_limit_set(s, k, reference.data());
  }
  std::vector<double> out(points.size(), 0.0);
  for (std::size_t k = 0; k < s.size(); ++k) out[owner[k]] = c[k];
  return out;
}

std::vector<Vector> nondominated(const std::vector<Vector>& points) {
  if (points.empty()) return {};
  const std::size_t d = points[0].size();
  check_dims(points, d, "nondominated");
  Flat s{d, {}};
  for (auto& p : points) s.v.insert(s.v.end(), p.begin(), p.end());
  const Flat f = filter_nondominated(s);
  std::vector<Vector> out;
  for (std::size_t i = 0; i < f.size(); ++i) out.emplace_back(f.at(i), f.at(i) + d);
  return out;
}

double hypervolume(const std::vector<Vector>& points, const Vector& reference) {
  return hypervolume_impl(points, reference, true);
}

double hypervolume_wfg(const std::vector<Vector>& points, const Vector& reference) {
  return hypervolume_impl(points, reference, false);
}

}  // namespace gaitlab
