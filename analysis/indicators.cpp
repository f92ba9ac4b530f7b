#include "analysis/indicators.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "core/error.hpp"

namespace gaitlab {

namespace {

double distance(const Vector& a, const Vector& b) {
  double s = 0;
  for (std::size_t c = 0; c < a.size(); ++c) s += (a[c] - b[c]) * (a[c] - b[c]);
  return std::sqrt(s);
}

// d+(z, a): only the amounts by which a is worse than z count.
double distance_plus(const Vector& z, const Vector& a) {
  double s = 0;
  for (std::size_t c = 0; c < a.size(); ++c) {
    const double w = std::max(a[c] - z[c], 0.0);
    s += w * w;
  }
  return std::sqrt(s);
}

template <class Dist>
double nearest(const Vector& p, const std::vector<Vector>& set, Dist dist) {
  double best = std::numeric_limits<double>::infinity();
  for (auto& q : set) best = std::min(best, dist(p, q));
  return best;
}

// The Euclidean nearest distance to a set of finite 2-D points, for many queries: the set sorted
// by its first coordinate, each query searched outward from its own until the gap in that
// coordinate alone exceeds the best distance so far. The distances compared are distance()'s,
// and the stop leaves a margin over floating-point rounding, so every query gets the brute
// force's value bit for bit, in O(log N) per query on a front (issue 34: 1e6 rows).
class Nearest2d {
 public:
  explicit Nearest2d(const std::vector<Vector>& set) : set_(set) {
    order_.resize(set.size());
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::sort(order_.begin(), order_.end(),
              [&](std::size_t a, std::size_t b) { return set[a][0] < set[b][0]; });
  }
  // Whether the index serves `set` and these queries: 2-D and finite throughout.
  static bool applies(const std::vector<Vector>& set, const std::vector<Vector>& queries) {
    for (const auto* v : {&set, &queries})
      for (const Vector& p : *v)
        if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1])) return false;
    return !set.empty();
  }
  double operator()(const Vector& p) const {
    double best = std::numeric_limits<double>::infinity();
    const auto mid = std::lower_bound(order_.begin(), order_.end(), p[0],
                                      [&](std::size_t i, double x) { return set_[i][0] < x; });
    const double margin = 1 + 1e-9;  // a gap this much over best cannot round below it
    for (auto it = mid; it != order_.end(); ++it) {
      if (set_[*it][0] - p[0] > best * margin) break;
      best = std::min(best, distance(p, set_[*it]));
    }
    for (auto it = mid; it != order_.begin();) {
      --it;
      if (p[0] - set_[*it][0] > best * margin) break;
      best = std::min(best, distance(p, set_[*it]));
    }
    return best;
  }

 private:
  const std::vector<Vector>& set_;
  std::vector<std::size_t> order_;
};

// Euclidean nearest distances of every query to `set`, in query order.
std::vector<double> nearest_all(const std::vector<Vector>& queries,
                                const std::vector<Vector>& set) {
  std::vector<double> d;
  d.reserve(queries.size());
  if (Nearest2d::applies(set, queries)) {
    const Nearest2d index(set);
    for (const Vector& q : queries) d.push_back(index(q));
  } else {
    for (const Vector& q : queries) d.push_back(nearest(q, set, distance));
  }
  return d;
}

void check_pair(const std::vector<Vector>& front, const std::vector<Vector>& truth,
                const char* what) {
  if (truth.empty()) throw InputError(std::string(what) + ": the true-front sample is empty");
  check_dims(truth, truth[0].size(), what);
  check_dims(front, truth[0].size(), what);
}

}  // namespace

std::optional<std::size_t> point_not_dominating(const std::vector<Vector>& front,
                                                const Vector& reference) {
  check_dims(front, reference.size(), "reference check");
  for (std::size_t i = 0; i < front.size(); ++i)
    for (std::size_t c = 0; c < reference.size(); ++c)
      if (!(front[i][c] < reference[c])) return i;
  return std::nullopt;
}

double igd(const std::vector<Vector>& front, const std::vector<Vector>& truth) {
  check_pair(front, truth, "igd");
  double sum = 0;
  for (double d : nearest_all(truth, front)) sum += d;
  return sum / static_cast<double>(truth.size());
}

double igd_plus(const std::vector<Vector>& front, const std::vector<Vector>& truth) {
  check_pair(front, truth, "igd+");
  double sum = 0;
  for (auto& z : truth) sum += nearest(z, front, distance_plus);
  return sum / static_cast<double>(truth.size());
}

double gd(const std::vector<Vector>& front, const std::vector<Vector>& truth) {
  check_pair(front, truth, "gd");
  if (front.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (double da : nearest_all(front, truth)) sum += da * da;
  return std::sqrt(sum) / static_cast<double>(front.size());
}

double convergence(const std::vector<Vector>& front, const std::vector<Vector>& truth) {
  check_pair(front, truth, "convergence");
  if (front.empty()) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (double d : nearest_all(front, truth)) sum += d;
  return sum / static_cast<double>(front.size());
}

double spread(const std::vector<Vector>& front, const std::vector<Vector>& truth) {
  check_pair(front, truth, "spread");
  if (truth[0].size() != 2)
    throw InputError("spread (Deb's Delta) is defined for 2 objectives, got " +
                     std::to_string(truth[0].size()));
  if (front.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  std::vector<Vector> s = front;
  std::sort(s.begin(), s.end());
  const auto [lo, hi] = std::minmax_element(truth.begin(), truth.end());  // lexicographic
  const double df = distance(s.front(), *lo), dl = distance(s.back(), *hi);
  std::vector<double> gaps;
  for (std::size_t i = 0; i + 1 < s.size(); ++i) gaps.push_back(distance(s[i], s[i + 1]));
  const double mean =
      std::accumulate(gaps.begin(), gaps.end(), 0.0) / static_cast<double>(gaps.size());
  double dev = 0;
  for (double g : gaps) dev += std::abs(g - mean);
  const double denom = df + dl + static_cast<double>(gaps.size()) * mean;
  return denom > 0 ? (df + dl + dev) / denom : 0.0;
}

Vector Normalisation::apply(const Vector& f) const {
  if (f.size() != ideal.size())
    throw InputError("normalisation: point has " + std::to_string(f.size()) +
                     " objectives, expected " + std::to_string(ideal.size()));
  Vector out(f.size());
  for (std::size_t c = 0; c < f.size(); ++c) {
    const double range = nadir[c] - ideal[c];
    out[c] = (f[c] - ideal[c]) / (range > 0 ? range : 1.0);
  }
  return out;
}

std::vector<Vector> Normalisation::apply(const std::vector<Vector>& points) const {
  std::vector<Vector> out;
  for (auto& p : points) out.push_back(apply(p));
  return out;
}

Normalisation normalisation_of(const std::vector<Vector>& front) {
  if (front.empty()) throw InputError("normalisation: the front is empty");
  check_dims(front, front[0].size(), "normalisation");
  Normalisation n{front[0], front[0]};
  for (auto& p : front)
    for (std::size_t c = 0; c < p.size(); ++c) {
      n.ideal[c] = std::min(n.ideal[c], p[c]);
      n.nadir[c] = std::max(n.nadir[c], p[c]);
    }
  return n;
}

Vector nadir_reference(const std::vector<Vector>& points) {
  const Normalisation box = normalisation_of(points);
  Vector ref = box.nadir;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double range = box.nadir[i] - box.ideal[i];
    ref[i] += 0.1 * (range > 0 ? range : std::max(1.0, std::abs(box.nadir[i])));
  }
  return ref;
}

}  // namespace gaitlab
