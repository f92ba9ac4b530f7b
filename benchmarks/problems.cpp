#include "benchmarks/problems.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <numbers>

#include "analysis/indicators.hpp"
#include "benchmarks/benchmark_util.hpp"
#include "benchmarks/constrained.hpp"
#include "benchmarks/wfg.hpp"
#include "core/error.hpp"
#include "core/reference_directions.hpp"

namespace gaitlab {

namespace {

constexpr double pi = std::numbers::pi;

// Minimiser of a unimodal function on [lo, hi] by golden-section search (to machine precision).
double golden_min(const std::function<double(double)>& f, double lo, double hi) {
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = lo, b = hi;
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  return (a + b) / 2.0;
}

using bench_util::check_size;
using bench_util::dimensionless;
using bench_util::linspace;
using bench_util::nondominated_pieces;
using bench_util::numbered;
using bench_util::Piece;
using bench_util::sample_pieces;

// ---------------------------------------------------------------------------------------------
// ZDT (Zitzler, Deb, Thiele 2000): f1 = f1(x1), f2 = g(x2..xn) h(f1, g); front at g = 1.
class Zdt final : public BenchmarkProblem {
 public:
  explicit Zdt(int variant) : v_(variant), n_(variant == 4 || variant == 6 ? 10 : 30) {}
  std::string name() const override { return "zdt" + std::to_string(v_); }
  std::size_t dimension() const override { return n_; }
  Vector lower() const override {
    Vector lo(n_, v_ == 4 ? -5.0 : 0.0);
    lo[0] = 0.0;
    return lo;
  }
  Vector upper() const override {
    Vector hi(n_, v_ == 4 ? 5.0 : 1.0);
    hi[0] = 1.0;
    return hi;
  }
  std::vector<std::string> variable_names() const override { return numbered('x', n_, 0); }
  std::vector<ObjectiveInfo> objectives() const override { return dimensionless(2); }

  Evaluation evaluate(const Vector& x) const override {
    check_size(name(), x, n_);
    const double rest = static_cast<double>(n_ - 1);
    double f1 = x[0], g = 0;
    if (v_ == 4) {
      g = 1.0 + 10.0 * rest;
      for (std::size_t i = 1; i < n_; ++i) g += x[i] * x[i] - 10.0 * std::cos(4.0 * pi * x[i]);
    } else {
      double s = 0;
      for (std::size_t i = 1; i < n_; ++i) s += x[i];
      g = v_ == 6 ? 1.0 + 9.0 * std::pow(s / rest, 0.25) : 1.0 + 9.0 * s / rest;
    }
    if (v_ == 6) f1 = 1.0 - std::exp(-4.0 * x[0]) * std::pow(std::sin(6.0 * pi * x[0]), 6);
    Evaluation e;
    e.objectives = {f1, g * h(f1, g)};
    return e;
  }

  std::vector<Vector> true_front(std::size_t points) const override {
    std::vector<double> f1;
    if (v_ == 3) {
      static const std::vector<Piece> pieces =
          nondominated_pieces([](double t) { return h3(t, 1.0); });
      f1 = sample_pieces(pieces, points);
    } else if (v_ == 6) {
      f1 = linspace(zdt6_f1_min(), 1.0, points);
    } else {
      f1 = linspace(0.0, 1.0, points);
    }
    std::vector<Vector> front;
    for (double t : f1) front.push_back({t, h(t, 1.0)});
    return front;
  }

  // Smallest f1 ZDT6 reaches: exp(-4 x) sin^6(6 pi x) peaks on its first hump, x in [0, 1/6].
  static double zdt6_f1_min() {
    auto f = [](double x) {
      return 1.0 - std::exp(-4.0 * x) * std::pow(std::sin(6.0 * pi * x), 6);
    };
    static const double value = f(golden_min(f, 0.0, 1.0 / 6.0));
    return value;
  }

 private:
  static double h3(double f1, double g) {
    return 1.0 - std::sqrt(f1 / g) - (f1 / g) * std::sin(10.0 * pi * f1);
  }
  double h(double f1, double g) const {
    switch (v_) {
      case 2:
      case 6:
        return 1.0 - (f1 / g) * (f1 / g);
      case 3:
        return h3(f1, g);
      default:  // 1, 4
        return 1.0 - std::sqrt(f1 / g);
    }
  }
  int v_;
  std::size_t n_;
};

// ---------------------------------------------------------------------------------------------
// DTLZ (Deb, Thiele, Laumanns, Zitzler 2005), M objectives, n = M + k - 1 variables in [0, 1];
// the last k variables x_M feed g, the first M - 1 place the point on the front.
class Dtlz final : public BenchmarkProblem {
 public:
  Dtlz(int variant, std::size_t m)
      : v_(variant),
        m_(m),
        k_(variant == 1   ? 5
           : variant == 7 ? 20
                          : 10) {}
  std::string name() const override { return "dtlz" + std::to_string(v_); }
  std::size_t dimension() const override { return m_ + k_ - 1; }
  Vector lower() const override { return Vector(dimension(), 0.0); }
  Vector upper() const override { return Vector(dimension(), 1.0); }
  std::vector<std::string> variable_names() const override { return numbered('x', dimension(), 0); }
  std::vector<ObjectiveInfo> objectives() const override { return dimensionless(m_); }
  Vector default_reference() const override {
    Vector r(m_, 1.1);
    if (v_ == 7) r.back() = 2.0 * static_cast<double>(m_) + 0.1;
    return r;
  }

  Evaluation evaluate(const Vector& x) const override {
    check_size(name(), x, dimension());
    const std::size_t first = m_ - 1;  // index of the first x_M variable
    double g = 0;
    for (std::size_t i = first; i < x.size(); ++i) {
      const double y = x[i] - 0.5;
      switch (v_) {
        case 1:
        case 3:
          g += y * y - std::cos(20.0 * pi * y);
          break;
        case 6:
          g += std::pow(x[i], 0.1);
          break;
        case 7:
          g += x[i];
          break;
        default:  // 2, 4, 5
          g += y * y;
      }
    }
    if (v_ == 1 || v_ == 3) g = 100.0 * (static_cast<double>(k_) + g);
    if (v_ == 7) g = 1.0 + 9.0 * g / static_cast<double>(k_);

    Evaluation e;
    e.objectives.assign(m_, 0.0);
    if (v_ == 1) {
      for (std::size_t j = 0; j < m_; ++j) {
        double f = 0.5 * (1.0 + g);
        for (std::size_t i = 0; i + 1 + j < m_; ++i) f *= x[i];
        if (j > 0) f *= 1.0 - x[m_ - 1 - j];
        e.objectives[j] = f;
      }
    } else if (v_ == 7) {
      double hsum = 0;
      for (std::size_t j = 0; j + 1 < m_; ++j) {
        e.objectives[j] = x[j];
        hsum += x[j] / (1.0 + g) * (1.0 + std::sin(3.0 * pi * x[j]));
      }
      e.objectives[m_ - 1] = (1.0 + g) * (static_cast<double>(m_) - hsum);
    } else {
      Vector theta(m_ - 1);
      for (std::size_t i = 0; i + 1 < m_; ++i) {
        if (v_ == 4)
          theta[i] = std::pow(x[i], 100.0) * pi / 2.0;
        else if ((v_ == 5 || v_ == 6) && i > 0)
          theta[i] = pi / (4.0 * (1.0 + g)) * (1.0 + 2.0 * g * x[i]);
        else
          theta[i] = x[i] * pi / 2.0;
      }
      e.objectives = spherical(theta, g);
    }
    return e;
  }

  std::vector<Vector> true_front(std::size_t points) const override {
    std::vector<Vector> front;
    if (v_ <= 4) {
      std::size_t h = 1;
      while (das_dennis_count(m_, h + 1) <= points) ++h;
      front = das_dennis(m_, h);
      for (auto& w : front) {
        double scale = 0.5;  // DTLZ1: the plane sum f = 0.5
        if (v_ > 1) {
          double norm = 0;
          for (double c : w) norm += c * c;
          scale = 1.0 / std::sqrt(norm);  // DTLZ2-4: the unit sphere
        }
        for (double& c : w) c *= scale;
      }
    } else if (v_ <= 6) {
      // Degenerate curve: g = 0 makes theta_i = pi/4 for i >= 1; theta_0 sweeps [0, pi/2].
      for (double t : linspace(0.0, 1.0, points)) {
        Vector theta(m_ - 1, pi / 4.0);
        theta[0] = t * pi / 2.0;
        front.push_back(spherical(theta, 0.0));
      }
    } else {
      // g = 1 at x_M = 0, so f_M = 2M - sum u(f_i) with u(t) = t (1 + sin 3 pi t). Separable, so
      // the front is the product of the 1-D non-dominated set of (t, -u(t)) (two pieces).
      static const std::vector<Piece> pieces =
          nondominated_pieces([](double t) { return -t * (1.0 + std::sin(3.0 * pi * t)); });
      const std::size_t d = m_ - 1;
      auto per_axis = static_cast<std::size_t>(
          std::floor(std::pow(static_cast<double>(points), 1.0 / static_cast<double>(d)) + 1e-9));
      const std::vector<double> axis = sample_pieces(pieces, std::max<std::size_t>(per_axis, 1));
      std::vector<std::size_t> idx(d, 0);
      while (true) {
        Vector f(m_);
        double usum = 0;
        for (std::size_t i = 0; i < d; ++i) {
          f[i] = axis[idx[i]];
          usum += f[i] * (1.0 + std::sin(3.0 * pi * f[i]));
        }
        f[d] = 2.0 * static_cast<double>(m_) - usum;
        front.push_back(f);
        std::size_t i = 0;
        while (i < d && ++idx[i] == axis.size()) idx[i++] = 0;
        if (i == d) break;
      }
      front = nondominated(front);
    }
    return front;
  }

 private:
  // f_j = (1 + g) prod_{i < M-1-j} cos(theta_i) * (j > 0 ? sin(theta_{M-1-j}) : 1).
  Vector spherical(const Vector& theta, double g) const {
    Vector f(m_);
    for (std::size_t j = 0; j < m_; ++j) {
      double v = 1.0 + g;
      for (std::size_t i = 0; i + 1 + j < m_; ++i) v *= std::cos(theta[i]);
      if (j > 0) v *= std::sin(theta[m_ - 1 - j]);
      f[j] = v;
    }
    return f;
  }
  int v_;
  std::size_t m_, k_;
};

}  // namespace

namespace bench_util {

std::vector<Piece> nondominated_pieces(const std::function<double(double)>& phi) {
  const std::size_t grid = 200000;
  auto t_at = [&](std::size_t k) { return static_cast<double>(k) / grid; };
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // grid index ranges, inclusive
  double run_min = phi(0.0);
  runs.push_back({0, 0});
  for (std::size_t k = 1; k <= grid; ++k) {
    const double v = phi(t_at(k));
    if (v < run_min) {
      run_min = v;
      if (runs.back().second == k - 1)
        runs.back().second = k;
      else
        runs.push_back({k, k});
    }
  }
  std::vector<Piece> pieces;
  for (auto [k0, k1] : runs) {
    const double b = k1 == grid ? 1.0 : golden_min(phi, t_at(k1 == 0 ? 0 : k1 - 1), t_at(k1 + 1));
    if (pieces.empty()) {
      pieces.push_back({0.0, b});
      continue;
    }
    const double level = phi(pieces.back().b);
    if (!(phi(b) < level)) continue;  // grid artefact: the exact previous minimum dominates it
    // Bracket the crossing phi(t) = level: phi >= level before the run starts, < level at b.
    double lo = t_at(k0 - 1), hi = b;
    for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
      const double mid = (lo + hi) / 2.0;
      (phi(mid) < level ? hi : lo) = mid;
    }
    pieces.push_back({hi, b});
  }
  return pieces;
}

std::vector<double> sample_pieces(const std::vector<Piece>& pieces, std::size_t n) {
  double total = 0;
  for (auto& p : pieces) total += p.b - p.a;
  std::vector<std::size_t> share(pieces.size(), 0);
  std::vector<std::pair<double, std::size_t>> remainder;
  std::size_t given = 0;
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    const double exact = static_cast<double>(n) * (pieces[j].b - pieces[j].a) / total;
    share[j] = static_cast<std::size_t>(std::floor(exact));
    given += share[j];
    remainder.push_back({exact - std::floor(exact), j});
  }
  std::stable_sort(remainder.begin(), remainder.end(),
                   [](auto& x, auto& y) { return x.first > y.first; });
  for (std::size_t i = 0; given < n; ++i, ++given) ++share[remainder[i % remainder.size()].second];
  std::vector<double> t;
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    const std::size_t m = share[j];
    const double a = pieces[j].a, len = pieces[j].b - pieces[j].a;
    for (std::size_t i = 0; i < m; ++i) {
      if (j == 0)
        t.push_back(m == 1 ? a : a + len * static_cast<double>(i) / static_cast<double>(m - 1));
      else
        t.push_back(a + len * static_cast<double>(i + 1) / static_cast<double>(m));
    }
  }
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace bench_util

std::vector<std::string> benchmark_names() {
  std::vector<std::string> names{"zdt1",  "zdt2",  "zdt3",  "zdt4",  "zdt6",  "dtlz1",
                                 "dtlz2", "dtlz3", "dtlz4", "dtlz5", "dtlz6", "dtlz7"};
  for (int v = 1; v <= 9; ++v) names.push_back("wfg" + std::to_string(v));
  for (auto& n : constrained_names()) names.push_back(n);
  return names;
}

std::pair<std::string, std::size_t> split_problem_spec(const std::string& spec) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos) return {spec, 0};
  const std::string count = spec.substr(colon + 1);
  std::size_t m = 0;
  if (count.empty() || count.size() > 4 ||
      count.find_first_not_of("0123456789") != std::string::npos || (m = std::stoul(count)) < 2)
    throw InputError("problem '" + spec + "': expected NAME:M with M >= 2 objectives");
  return {spec.substr(0, colon), m};
}

std::unique_ptr<BenchmarkProblem> make_benchmark(const std::string& spec, std::size_t objectives,
                                                 std::size_t position, std::size_t distance) {
  const auto [name, m] = split_problem_spec(spec);
  if (m != 0 && objectives != 0 && objectives != m)
    throw InputError("problem '" + spec + "': " + std::to_string(m) + " objectives in its name, " +
                     std::to_string(objectives) + " given besides");
  if (m != 0) objectives = m;
  std::string key = name;
  for (char& ch : key) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const auto names = benchmark_names();
  if (std::find(names.begin(), names.end(), key) == names.end()) {
    std::string list;
    for (auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown benchmark problem '" + name + "' (valid: " + list + ")");
  }
  if (key.rfind("wfg", 0) == 0) return make_wfg(key[3] - '0', objectives, position, distance);
  if (position != 0 || distance != 0)
    throw InputError(
        "the position and distance parameters (k, l) apply only to WFG problems, not " + key);
  if (key.rfind("zdt", 0) != 0 && key.rfind("dtlz", 0) != 0)
    return make_constrained(key, objectives);
  if (key.rfind("zdt", 0) == 0) {
    if (objectives != 0 && objectives != 2)
      throw InputError(key + " has exactly 2 objectives, not " + std::to_string(objectives));
    return std::make_unique<Zdt>(key[3] - '0');
  }
  if (objectives == 1)
    throw InputError(key + " needs at least 2 objectives, got " + std::to_string(objectives));
  return std::make_unique<Dtlz>(key[4] - '0', objectives == 0 ? 3 : objectives);
}

}  // namespace gaitlab
