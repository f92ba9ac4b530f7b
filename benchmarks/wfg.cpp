#include "benchmarks/wfg.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "analysis/hypervolume.hpp"
#include "benchmarks/benchmark_util.hpp"
#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/reference_directions.hpp"

namespace gaitlab {

namespace {

using bench_util::check_size;
using bench_util::dimensionless;
using bench_util::numbered;

constexpr double pi = std::numbers::pi;

// The toolkit clamps every transformation's value into [0, 1] (round-off pushes s_linear and
// r_nonsep a few ulps outside, and pow of a negative base is NaN).
double clamp01(double v) {
  return std::min(1.0, std::max(0.0, v));
}

// Transformations (Huband et al. 2006, Table X), y in [0, 1].
double b_poly(double y, double alpha) {
  return clamp01(std::pow(y, alpha));
}
// A y / B below B, A on [B, C], A + (1 - A)(y - C) / (1 - C) above: the paper's
// A + min(0, floor(y - B)) A (B - y) / B - min(0, floor(C - y)) (1 - A)(y - C) / (1 - C) on
// [0, 1], written piecewise so that y = 0 gives exactly 0 (the paper's form leaves 1e-16, which
// WFG1's b_poly(., 0.02) then raises to 0.48).
double b_flat(double y, double a, double b, double c) {
  if (y < b) return clamp01(a * y / b);
  if (y <= c) return a;
  return clamp01(a + (1.0 - a) * (y - c) / (1.0 - c));
}
// Exponent of b_param for the bias source u: B + (C - B)(A - (1 - 2u)|floor(0.5 - u) + A|).
double b_param_exponent(double u, double a, double b, double c) {
  return b + (c - b) * (a - (1.0 - 2.0 * u) * std::abs(std::floor(0.5 - u) + a));
}
double b_param(double y, double u, double a, double b, double c) {
  return clamp01(std::pow(y, b_param_exponent(u, a, b, c)));
}
// y within 1e-15 of A counts as A: z_i = 2i * 0.35 normalised by 2i is one ulp off 0.35 for some
// i (no double z gives exactly 0.35), and WFG1's b_poly(., 0.02) would raise that 1e-16 residue
// to 0.48, leaving its Pareto set unreachable in floating point.
double s_linear(double y, double a) {
  if (std::abs(y - a) <= 1e-15) return 0.0;
  return clamp01(std::abs(y - a) / std::abs(std::floor(a - y) + a));
}
double s_decept(double y, double a, double b, double c) {
  const double t1 = std::floor(y - a + b) * (1.0 - c + (a - b) / b) / (a - b);
  const double t2 = std::floor(a + b - y) * (1.0 - c + (1.0 - a - b) / b) / (1.0 - a - b);
  return clamp01(1.0 + (std::abs(y - a) - b) * (t1 + t2 + 1.0 / b));
}
double s_multi(double y, double a, double b, double c) {
  const double t1 = std::abs(y - c) / (2.0 * (std::floor(c - y) + c));
  const double t2 = (4.0 * a + 2.0) * pi * (0.5 - t1);
  return clamp01((1.0 + std::cos(t2) + 4.0 * b * t1 * t1) / (b + 2.0));
}
// r_sum over y[from, to) with weights w[from, to) (all 1 when w is empty).
double r_sum(const Vector& y, std::size_t from, std::size_t to, const Vector& w = {}) {
  double num = 0, den = 0;
  for (std::size_t i = from; i < to; ++i) {
    const double wi = w.empty() ? 1.0 : w[i];
    num += wi * y[i];
    den += wi;
  }
  return clamp01(num / den);
}
// r_nonsep over y[from, to) with degree a (a divides to - from).
double r_nonsep(const Vector& y, std::size_t from, std::size_t to, std::size_t a) {
  const std::size_t n = to - from;
  double num = 0;
  for (std::size_t j = 0; j < n; ++j) {
    num += y[from + j];
    for (std::size_t k = 0; k + 2 <= a; ++k)
      num += std::abs(y[from + j] - y[from + (j + k + 1) % n]);
  }
  const double half = std::ceil(static_cast<double>(a) / 2.0);
  const double ad = static_cast<double>(a);
  return clamp01(num / (static_cast<double>(n) * half * (1.0 + 2.0 * ad - 2.0 * half) / ad));
}

constexpr double kParamA = 0.98 / 49.98, kParamB = 0.02, kParamC = 50.0;  // WFG7-9's b_param

enum class Shape { convex_mixed, convex_disc, linear, concave };

Shape shape_of(int v) {
  if (v == 1) return Shape::convex_mixed;
  if (v == 2) return Shape::convex_disc;
  if (v == 3) return Shape::linear;
  return Shape::concave;
}

// h_1..h_M of a shape at x_1..x_{M-1} (Table IX; x has M - 1 entries), m the number of
// objectives. WFG1: mixed_M with alpha 1, A 5; WFG2: disc_M with alpha 1, beta 1, A 5.
Vector shape_values(Shape s, const Vector& x, std::size_t m) {
  Vector h(m);
  for (std::size_t j = 1; j <= m; ++j) {  // 1-based objective index, as in the paper
    double v = 1.0;
    if (s == Shape::linear) {
      for (std::size_t i = 0; i < m - j; ++i) v *= x[i];
      if (j > 1) v *= 1.0 - x[m - j];
    } else if (s == Shape::concave) {
      for (std::size_t i = 0; i < m - j; ++i) v *= std::sin(x[i] * pi / 2.0);
      if (j > 1) v *= std::cos(x[m - j] * pi / 2.0);
    } else if (j < m) {  // convex
      for (std::size_t i = 0; i < m - j; ++i) v *= 1.0 - std::cos(x[i] * pi / 2.0);
      if (j > 1) v *= 1.0 - std::sin(x[m - j] * pi / 2.0);
    } else if (s == Shape::convex_mixed) {
      const double a2pi = 2.0 * 5.0 * pi;
      v = 1.0 - x[0] - std::cos(a2pi * x[0] + pi / 2.0) / a2pi;
    } else {  // disc
      const double c = std::cos(5.0 * x[0] * pi);
      v = 1.0 - x[0] * c * c;
    }
    h[j - 1] = v;
  }
  return h;
}

// f_m = x_M + 2m h_m.
Vector scaled(const Vector& h, double x_m) {
  Vector f(h.size());
  for (std::size_t j = 0; j < h.size(); ++j) f[j] = x_m + 2.0 * static_cast<double>(j + 1) * h[j];
  return f;
}

// Every point of a regular grid over [0, 1]^dims with `per_axis` values per axis.
template <class Fn>
void for_grid(std::size_t dims, std::size_t per_axis, Fn fn) {
  std::vector<std::size_t> idx(dims, 0);
  Vector u(dims);
  while (true) {
    for (std::size_t i = 0; i < dims; ++i)
      u[i] = per_axis == 1 ? 0.0 : static_cast<double>(idx[i]) / static_cast<double>(per_axis - 1);
    fn(u);
    std::size_t i = 0;
    while (i < dims && ++idx[i] == per_axis) idx[i++] = 0;
    if (i == dims) return;
  }
}

// The non-dominated points of `sample(per_axis)` (a grid of `dims` axes), with per_axis the
// largest that keeps at most `points` of them (at least 2 per axis): the fronts that are
// parametric images with dominated parts (WFG2's disconnected, WFG3's) are sampled and filtered,
// as PlatEMO's WFG2 does. A coarse grid's survivors may still be dominated by points between
// its nodes, so each is then checked against a dense sample (about 40,000 points) of the same
// set and dropped when one dominates it.
template <class Sample>
std::vector<Vector> filtered_grid(std::size_t dims, std::size_t points, Sample sample) {
  const double d = static_cast<double>(dims);
  const double faces = static_cast<double>(sample(2).size()) / std::pow(2.0, d);
  const auto dense_axis = static_cast<std::size_t>(std::floor(std::pow(40000.0 / faces, 1.0 / d)));
  const std::vector<Vector> dense = sample(std::max<std::size_t>(dense_axis, 2));
  auto kept = [&](std::size_t per_axis) {
    std::vector<Vector> out;
    for (auto& p : nondominated(sample(per_axis)))
      if (std::none_of(dense.begin(), dense.end(),
                       [&](const Vector& q) { return dominates(q, p); }))
        out.push_back(p);
    return out;
  };
  std::size_t per_axis = std::max<std::size_t>(
      2, static_cast<std::size_t>(std::floor(std::pow(static_cast<double>(points), 1.0 / d))));
  std::vector<Vector> best = kept(per_axis);
  if (best.size() > points) {
    while (per_axis > 2 && best.size() > points) best = kept(--per_axis);
    return best;
  }
  // Grow while the filtered count stays within `points` (a dominated share is dropped).
  const double share =
      static_cast<double>(best.size()) / std::pow(static_cast<double>(per_axis), d);
  auto guess = static_cast<std::size_t>(
      std::floor(std::pow(static_cast<double>(points) / std::max(share, 1e-6), 1.0 / d)));
  for (; guess > per_axis; --guess) {
    std::vector<Vector> f = kept(guess);
    if (f.size() <= points) return f;
  }
  return best;
}

class Wfg final : public BenchmarkProblem {
 public:
  Wfg(int v, std::size_t m, std::size_t k, std::size_t l) : v_(v), m_(m), k_(k), l_(l) {}
  std::string name() const override { return "wfg" + std::to_string(v_); }
  std::size_t dimension() const override { return k_ + l_; }
  Vector lower() const override { return Vector(dimension(), 0.0); }
  Vector upper() const override {
    Vector hi(dimension());
    for (std::size_t i = 0; i < hi.size(); ++i) hi[i] = 2.0 * static_cast<double>(i + 1);
    return hi;
  }
  std::vector<std::string> variable_names() const override { return numbered('x', dimension(), 0); }
  std::vector<ObjectiveInfo> objectives() const override { return dimensionless(m_); }
  // 2m + 1 in objective m (the nadir 2m of the WFG fronts plus 1): the reference point of
  // Li, Deb, Zhang, Kwong (MOEA/DD, IEEE TEC 19(5) 2015) for WFG1-9.
  Vector default_reference() const override {
    Vector r(m_);
    for (std::size_t j = 0; j < m_; ++j) r[j] = 2.0 * static_cast<double>(j + 1) + 1.0;
    return r;
  }
  std::vector<std::pair<std::string, std::string>> settings() const override {
    return {{"position", std::to_string(k_)}, {"distance", std::to_string(l_)}};
  }

  Evaluation evaluate(const Vector& z) const override {
    check_size(name(), z, dimension());
    const std::size_t n = dimension();
    Vector y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = clamp01(z[i] / (2.0 * static_cast<double>(i + 1)));
    const Vector t = transform(y);
    // x_i = max(t_M, A_i)(t_i - 0.5) + 0.5; A_i = 1 except WFG3's A_2..A_{M-1} = 0.
    Vector x(m_ - 1);
    for (std::size_t i = 0; i + 1 < m_; ++i) {
      const double a = v_ == 3 && i > 0 ? 0.0 : 1.0;
      x[i] = std::max(t[m_ - 1], a) * (t[i] - 0.5) + 0.5;
    }
    Evaluation e;
    e.objectives = scaled(shape_values(shape_of(v_), x, m_), t[m_ - 1]);
    return e;
  }

  // The front is t_M = 0 (x_M = 0): f = 2m h_m(x) over x in [0, 1]^{M-1}.
  //  WFG4-9 (concave): a Das-Dennis lattice projected onto the unit sphere, scaled by 2m.
  //  WFG1 (convex, mixed): a grid over x, weakly dominated points (mixed's flat steps) dropped.
  //  WFG2 (convex, disconnected): with 2 objectives x1 on the exact non-dominated pieces of
  //   disc_M (as ZDT3); else a grid over x, dominated points dropped.
  //  WFG3: with 2 objectives the line x_1 in [0, 1]. With M >= 3 its front is not the
  //   degenerate line x_2..x_{M-1} = 0.5 alone (Ishibuchi, Masuda, Nojima, "Pareto fronts of
  //   many-objective degenerate test problems", IEEE TEC 20(5) 2016): A_i = 0 lets x_i move in
  //   [0.5 - t_M/2, 0.5 + t_M/2], and some points with t_M > 0 are non-dominated. A
  //   Pareto-optimal point with t_M > 0 has some x_i (i >= 2) at an end of its range (else
  //   lowering t_M improves every objective), so the sample is those faces (x_1, t_M and the
  //   other x_j free; t_M = 0 on them is the line), filtered.
  std::vector<Vector> true_front(std::size_t points) const override {
    const Shape s = shape_of(v_);
    if (s == Shape::concave) {
      std::size_t h = 1;
      while (das_dennis_count(m_, h + 1) <= points) ++h;
      std::vector<Vector> front = das_dennis(m_, h);
      for (auto& w : front) {
        double norm = 0;
        for (double c : w) norm += c * c;
        for (std::size_t j = 0; j < m_; ++j)
          w[j] *= 2.0 * static_cast<double>(j + 1) / std::sqrt(norm);
      }
      return front;
    }
    if (s == Shape::linear) return wfg3_front(points);
    if (s == Shape::convex_disc && m_ == 2) {
      // f1 rises with x1, so the front is x1 where disc_M is below all its earlier values.
      static const std::vector<bench_util::Piece> pieces = bench_util::nondominated_pieces(
          [](double x1) { return shape_values(Shape::convex_disc, {x1}, 2)[1]; });
      std::vector<Vector> front;
      for (double x1 : bench_util::sample_pieces(pieces, points))
        front.push_back(scaled(shape_values(s, {x1}, m_), 0.0));
      return front;
    }
    return filtered_grid(m_ - 1, points, [&](std::size_t per_axis) {
      std::vector<Vector> out;
      for_grid(m_ - 1, per_axis,
               [&](const Vector& x) { out.push_back(scaled(shape_values(s, x, m_), 0.0)); });
      return out;
    });
  }

 private:
  std::vector<Vector> wfg3_front(std::size_t points) const {
    if (m_ == 2) {
      std::vector<Vector> front;
      for (double x1 : bench_util::linspace(0.0, 1.0, points))
        front.push_back(scaled(shape_values(Shape::linear, {x1}, m_), 0.0));
      return front;
    }
    // u = (x_1, t_M, the free x_j's in order); face (i, side): x_i = 0.5 +- t_M/2.
    return filtered_grid(m_ - 1, points, [&](std::size_t per_axis) {
      std::vector<Vector> out;
      for (std::size_t fixed = 1; fixed + 1 < m_; ++fixed)
        for (double side : {-0.5, 0.5})
          for_grid(m_ - 1, per_axis, [&](const Vector& u) {
            const double d = u[1];
            Vector x(m_ - 1);
            x[0] = u[0];
            std::size_t free = 2;
            for (std::size_t i = 1; i + 1 < m_; ++i)
              x[i] = i == fixed ? 0.5 + side * d : 0.5 + d * (u[free++] - 0.5);
            out.push_back(scaled(shape_values(Shape::linear, x, m_), d));
          });
      return out;
    });
  }

  // t_1..t_M from the normalised y (Table XIV), WFG-by-WFG.
  Vector transform(Vector y) const {
    const std::size_t n = y.size(), k = k_, m = m_;
    const std::size_t group = k / (m - 1);
    Vector t(m);
    auto sum_groups = [&](const Vector& w, std::size_t distance_end) {
      for (std::size_t i = 0; i + 1 < m; ++i) t[i] = r_sum(y, i * group, (i + 1) * group, w);
      t[m - 1] = r_sum(y, k, distance_end, w);
    };
    auto nonsep_groups = [&] {
      for (std::size_t i = 0; i + 1 < m; ++i) t[i] = r_nonsep(y, i * group, (i + 1) * group, group);
      t[m - 1] = r_nonsep(y, k, n, n - k);
    };
    auto linear_distance = [&] {
      for (std::size_t i = k; i < n; ++i) y[i] = s_linear(y[i], 0.35);
    };
    switch (v_) {
      case 1: {
        linear_distance();
        for (std::size_t i = k; i < n; ++i) y[i] = b_flat(y[i], 0.8, 0.75, 0.85);
        for (double& v : y) v = b_poly(v, 0.02);
        Vector w(n);
        for (std::size_t i = 0; i < n; ++i) w[i] = 2.0 * static_cast<double>(i + 1);
        sum_groups(w, n);
        break;
      }
      case 2:
      case 3: {
        linear_distance();
        // Distance pairs (y_{k+2j-1}, y_{k+2j}) reduced by r_nonsep of degree 2, stored from k on.
        Vector r = y;
        for (std::size_t j = 0; j < (n - k) / 2; ++j)
          r[k + j] = r_nonsep(y, k + 2 * j, k + 2 * j + 2, 2);
        y = std::move(r);
        sum_groups({}, k + (n - k) / 2);
        break;
      }
      case 4:
        for (double& v : y) v = s_multi(v, 30, 10, 0.35);
        sum_groups({}, n);
        break;
      case 5:
        for (double& v : y) v = s_decept(v, 0.35, 0.001, 0.05);
        sum_groups({}, n);
        break;
      case 6:
        linear_distance();
        nonsep_groups();
        break;
      case 7: {
        const Vector in = y;  // each bias reads the untransformed later variables
        for (std::size_t i = 0; i < k; ++i)
          y[i] = b_param(in[i], r_sum(in, i + 1, n), kParamA, kParamB, kParamC);
        linear_distance();
        sum_groups({}, n);
        break;
      }
      case 8: {
        const Vector in = y;  // each bias reads the untransformed earlier variables
        for (std::size_t i = k; i < n; ++i)
          y[i] = b_param(in[i], r_sum(in, 0, i), kParamA, kParamB, kParamC);
        linear_distance();
        sum_groups({}, n);
        break;
      }
      default: {  // 9
        const Vector in = y;
        for (std::size_t i = 0; i + 1 < n; ++i)
          y[i] = b_param(in[i], r_sum(in, i + 1, n), kParamA, kParamB, kParamC);
        for (std::size_t i = 0; i < k; ++i) y[i] = s_decept(y[i], 0.35, 0.001, 0.05);
        for (std::size_t i = k; i < n; ++i) y[i] = s_multi(y[i], 30, 95, 0.35);
        nonsep_groups();
      }
    }
    return t;
  }

  int v_;
  std::size_t m_, k_, l_;
};

void check_parameters(int variant, std::size_t m, std::size_t k, std::size_t l) {
  const std::string name = "wfg" + std::to_string(variant);
  if (variant < 1 || variant > 9) throw InputError("unknown WFG variant " + name);
  if (m < 2) throw InputError(name + " needs at least 2 objectives, got " + std::to_string(m));
  if (k == 0 || k % (m - 1) != 0)
    throw InputError(name + ": the position parameter k must be a positive multiple of M - 1 = " +
                     std::to_string(m - 1) + ", got " + std::to_string(k));
  if (l == 0) throw InputError(name + ": the distance parameter l must be at least 1, got 0");
  if ((variant == 2 || variant == 3) && l % 2 != 0)
    throw InputError(name + ": the distance parameter l must be even, got " + std::to_string(l));
}

}  // namespace

std::unique_ptr<BenchmarkProblem> make_wfg(int variant, std::size_t objectives,
                                           std::size_t position, std::size_t distance) {
  const std::size_t m = objectives == 0 ? 3 : objectives;
  const std::size_t k = position == 0 && m >= 2 ? 2 * (m - 1) : position;
  const std::size_t l = distance == 0 ? 20 : distance;
  check_parameters(variant, m, k, l);
  return std::make_unique<Wfg>(variant, m, k, l);
}

Vector wfg_optimal_point(int variant, std::size_t objectives, const Vector& position,
                         std::size_t distance) {
  const std::size_t k = position.size(), n = k + distance;
  check_parameters(variant, objectives, k, distance);
  Vector y(n, 0.35);
  for (std::size_t i = 0; i < k; ++i)
    y[i] = clamp01(position[i] / (2.0 * static_cast<double>(i + 1)));
  // b_param(y, u) = 0.35 solved for y: y = 0.35^(1 / exponent(u)).
  auto unbias = [](double u) {
    return std::pow(0.35, 1.0 / b_param_exponent(u, kParamA, kParamB, kParamC));
  };
  if (variant == 8)
    for (std::size_t i = k; i < n; ++i) y[i] = unbias(r_sum(y, 0, i));
  if (variant == 9)  // y_n is not biased; the others read the later ones, so go backwards
    for (std::size_t i = n - 1; i-- > k;) y[i] = unbias(r_sum(y, i + 1, n));
  Vector z(position);
  for (std::size_t i = k; i < n; ++i) z.push_back(2.0 * static_cast<double>(i + 1) * y[i]);
  return z;
}

}  // namespace gaitlab
