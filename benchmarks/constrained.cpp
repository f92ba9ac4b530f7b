#include "benchmarks/constrained.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "analysis/hypervolume.hpp"
#include "benchmarks/benchmark_util.hpp"
#include "core/constrained_problem.hpp"
#include "core/error.hpp"
#include "core/reference_directions.hpp"

namespace gaitlab {

namespace {

using bench_util::check_size;
using bench_util::dimensionless;
using bench_util::linspace;
using bench_util::numbered;

// A problem's raw evaluation: objectives plus the constraint functions g_j as metrics, always
// "feasible" (the judging is ConstrainedProblem's).
class Raw : public Problem {
 public:
  virtual std::vector<Vector> true_front(std::size_t points) const = 0;
  virtual Vector default_reference() const = 0;
  virtual std::size_t constraint_count() const = 0;
  std::vector<std::string> metric_names() const override {
    return numbered('g', constraint_count(), 1);
  }
  std::vector<Constraint> g_constraints() const {
    std::vector<Constraint> out;
    const auto names = metric_names();
    for (std::size_t j = 0; j < names.size(); ++j) out.push_back({names[j], true, j, true, 0.0});
    return out;
  }
};

// The public problem: Raw's values judged by its g_j <= 0.
class Judged final : public BenchmarkProblem {
 public:
  explicit Judged(std::shared_ptr<const Raw> raw) : raw_(raw), judged_(raw, raw->g_constraints()) {}
  std::string name() const override { return raw_->name(); }
  std::size_t dimension() const override { return raw_->dimension(); }
  Vector lower() const override { return raw_->lower(); }
  Vector upper() const override { return raw_->upper(); }
  std::vector<std::string> variable_names() const override { return raw_->variable_names(); }
  std::vector<ObjectiveInfo> objectives() const override { return raw_->objectives(); }
  std::vector<std::string> metric_names() const override { return raw_->metric_names(); }
  std::vector<Constraint> constraints() const override { return judged_.constraints(); }
  Vector default_reference() const override { return raw_->default_reference(); }
  // The size is checked here: ConstrainedProblem turns the raw problem's exceptions into failed
  // evaluations, and a wrong-sized vector is the caller's error.
  Evaluation evaluate(const Vector& x) const override {
    check_size(name(), x, dimension());
    return judged_.evaluate(x);
  }
  std::vector<Vector> true_front(std::size_t points) const override {
    return raw_->true_front(points);
  }

 private:
  std::shared_ptr<const Raw> raw_;
  ConstrainedProblem judged_;
};

// C1-DTLZ1 and C2-DTLZ2: DTLZ1 / DTLZ2 (benchmarks/problems.cpp, k = 5 / 10) plus one
// constraint on the objectives.
class CDtlz final : public Raw {
 public:
  CDtlz(int type, std::size_t m)
      : type_(type), m_(m), base_(make_benchmark(type == 1 ? "dtlz1" : "dtlz2", m)) {}
  std::string name() const override { return type_ == 1 ? "c1-dtlz1" : "c2-dtlz2"; }
  std::size_t dimension() const override { return base_->dimension(); }
  Vector lower() const override { return base_->lower(); }
  Vector upper() const override { return base_->upper(); }
  std::vector<std::string> variable_names() const override { return base_->variable_names(); }
  std::vector<ObjectiveInfo> objectives() const override { return base_->objectives(); }
  std::size_t constraint_count() const override { return 1; }
  Vector default_reference() const override { return base_->default_reference(); }
  // C2-DTLZ2's radius: 0.4 for M = 3, 0.5 above (Jain & Deb 2014); 0.2 for M = 2 (pymoo).
  double radius() const { return m_ == 2 ? 0.2 : m_ == 3 ? 0.4 : 0.5; }

  // C1-DTLZ1: c = 1 - f_M / 0.6 - sum_{i<M} f_i / 0.5 >= 0, so g = -c. C2-DTLZ2: c = -min(
  // min_i [(f_i - 1)^2 + sum_{j != i} f_j^2 - r^2], sum_i (f_i - 1/sqrt(M))^2 - r^2) >= 0.
  double g(const Vector& f) const {
    if (type_ == 1) {
      double s = f[m_ - 1] / 0.6;
      for (std::size_t i = 0; i + 1 < m_; ++i) s += f[i] / 0.5;
      return s - 1.0;
    }
    const double r2 = radius() * radius();
    double sq = 0;
    for (double v : f) sq += v * v;
    double best = INFINITY;
    for (std::size_t i = 0; i < m_; ++i) best = std::min(best, sq - 2.0 * f[i] + 1.0 - r2);
    const double c = 1.0 / std::sqrt(static_cast<double>(m_));
    double centre = 0;
    for (double v : f) centre += (v - c) * (v - c);
    return std::min(best, centre - r2);
  }

  Evaluation evaluate(const Vector& x) const override {
    Evaluation e = base_->evaluate(x);
    e.metrics = {g(e.objectives)};
    return e;
  }

  // C1-DTLZ1: the whole DTLZ1 front is feasible (there sum f = 0.5, so c >= 0). C2-DTLZ2: the
  // feasible part of the DTLZ2 sphere (M corner caps and the centre), a projected lattice
  // filtered, its step the finest that keeps at most `points`.
  std::vector<Vector> true_front(std::size_t points) const override {
    if (type_ == 1) return base_->true_front(points);
    std::vector<Vector> best;
    for (std::size_t h = 1;; ++h) {
      if (das_dennis_count(m_, h) > 50 * points + 1000) break;
      std::vector<Vector> front;
      for (Vector w : das_dennis(m_, h)) {
        double norm = 0;
        for (double c : w) norm += c * c;
        for (double& c : w) c /= std::sqrt(norm);
        if (g(w) <= 0) front.push_back(w);
      }
      if (front.size() > points) break;
      best = std::move(front);
    }
    return best;
  }

 private:
  int type_;
  std::size_t m_;
  std::unique_ptr<BenchmarkProblem> base_;
};

// BNH (Deb 2001): x1 in [0, 5], x2 in [0, 3]; f1 = 4 x1^2 + 4 x2^2, f2 = (x1 - 5)^2 + (x2 - 5)^2;
// (x1 - 5)^2 + x2^2 <= 25, (x1 - 8)^2 + (x2 + 3)^2 >= 7.7.
class Bnh final : public Raw {
 public:
  std::string name() const override { return "bnh"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {0.0, 0.0}; }
  Vector upper() const override { return {5.0, 3.0}; }
  std::vector<std::string> variable_names() const override { return numbered('x', 2, 0); }
  std::vector<ObjectiveInfo> objectives() const override { return dimensionless(2); }
  std::size_t constraint_count() const override { return 2; }
  // The front spans f1 in [0, 136], f2 in [4, 50]: its nadir + 10% of its range.
  Vector default_reference() const override { return {136.0 + 13.6, 50.0 + 4.6}; }
  Evaluation evaluate(const Vector& x) const override {
    check_size(name(), x, 2);
    Evaluation e;
    const double a = x[0], b = x[1];
    e.objectives = {4 * a * a + 4 * b * b, (a - 5) * (a - 5) + (b - 5) * (b - 5)};
    e.metrics = {((a - 5) * (a - 5) + b * b - 25) / 25,
                 -((a - 8) * (a - 8) + (b + 3) * (b + 3) - 7.7) / 7.7};
    return e;
  }
  // Pareto-optimal set (Deb 2001): x1 = x2 in [0, 3], then x2 = 3 with x1 in [3, 5]; neither
  // constraint is active there. Sampled uniformly in f1, which rises along it (f1 = 8 x^2 to 72,
  // then 4 x1^2 + 36 to 136).
  std::vector<Vector> true_front(std::size_t points) const override {
    std::vector<Vector> front;
    for (double f1 : linspace(0.0, 136.0, points)) {
      const Vector x = f1 <= 72.0 ? Vector{std::sqrt(f1 / 8), std::sqrt(f1 / 8)}
                                  : Vector{std::sqrt((f1 - 36) / 4), 3.0};
      front.push_back(evaluate(x).objectives);
    }
    return front;
  }
};

// OSY (Deb 2001): six variables, x1, x2, x6 in [0, 10], x3, x5 in [1, 5], x4 in [0, 6];
// f1 = -[25 (x1 - 2)^2 + (x2 - 2)^2 + (x3 - 1)^2 + (x4 - 4)^2 + (x5 - 1)^2], f2 = sum x_i^2;
// six constraints (each divided by its constant).
class Osy final : public Raw {
 public:
  std::string name() const override { return "osy"; }
  std::size_t dimension() const override { return 6; }
  Vector lower() const override { return {0, 0, 1, 0, 1, 0}; }
  Vector upper() const override { return {10, 10, 5, 6, 5, 10}; }
  std::vector<std::string> variable_names() const override { return numbered('x', 6, 0); }
  std::vector<ObjectiveInfo> objectives() const override { return dimensionless(2); }
  std::size_t constraint_count() const override { return 6; }
  // The front spans f1 in [-274, -42], f2 in [4, 76]: its nadir + 10% of its range.
  Vector default_reference() const override { return {-42.0 + 23.2, 76.0 + 7.2}; }
  Evaluation evaluate(const Vector& v) const override {
    check_size(name(), v, 6);
    const double x1 = v[0], x2 = v[1], x3 = v[2], x4 = v[3], x5 = v[4], x6 = v[5];
    auto sq = [](double a) { return a * a; };
    Evaluation e;
    e.objectives = {-(25 * sq(x1 - 2) + sq(x2 - 2) + sq(x3 - 1) + sq(x4 - 4) + sq(x5 - 1)),
                    sq(x1) + sq(x2) + sq(x3) + sq(x4) + sq(x5) + sq(x6)};
    e.metrics = {-(x1 + x2 - 2) / 2,     -(6 - x1 - x2) / 6,         -(2 - x2 + x1) / 2,
                 -(2 - x1 + 3 * x2) / 2, -(4 - sq(x3 - 3) - x4) / 4, -(sq(x5 - 3) + x4 - 4) / 4};
    return e;
  }
  // Deb 2001's five Pareto-optimal regions, all with x4 = x6 = 0: x1 = 5, x2 = 1, x3 in [1, 5]
  // with x5 = 5 or x5 = 1; x1 in [4.056, 5], x2 = (x1 - 2)/3, x3 = x5 = 1; x1 = 0, x2 = 2,
  // x3 in [1, 3.732], x5 = 1; x1 in [0, 1], x2 = 2 - x1, x3 = x5 = 1. Each gets an equal share,
  // and the union is filtered (the regions meet at their ends).
  std::vector<Vector> true_front(std::size_t points) const override {
    const std::size_t share = std::max<std::size_t>(2, points / 5);
    std::vector<Vector> all;
    auto add = [&](const Vector& x) { all.push_back(evaluate(x).objectives); };
    for (double t : linspace(1.0, 5.0, share)) add({5, 1, t, 0, 5, 0});
    for (double t : linspace(1.0, 5.0, share)) add({5, 1, t, 0, 1, 0});
    for (double t : linspace(4.056, 5.0, share)) add({t, (t - 2) / 3, 1, 0, 1, 0});
    for (double t : linspace(1.0, 3.732, share)) add({0, 2, t, 0, 1, 0});
    for (double t : linspace(0.0, 1.0, share)) add({t, 2 - t, 1, 0, 1, 0});
    return nondominated(all);
  }
};

}  // namespace

std::vector<std::string> constrained_names() {
  return {"c1-dtlz1", "c2-dtlz2", "bnh", "osy"};
}

std::unique_ptr<BenchmarkProblem> make_constrained(const std::string& key, std::size_t objectives) {
  std::shared_ptr<const Raw> raw;
  if (key == "bnh" || key == "osy") {
    if (objectives != 0 && objectives != 2)
      throw InputError(key + " has exactly 2 objectives, not " + std::to_string(objectives));
    if (key == "bnh")
      raw = std::make_shared<Bnh>();
    else
      raw = std::make_shared<Osy>();
  } else if (key == "c1-dtlz1" || key == "c2-dtlz2") {
    if (objectives == 1) throw InputError(key + " needs at least 2 objectives, got 1");
    raw = std::make_shared<CDtlz>(key[1] - '0', objectives == 0 ? 3 : objectives);
  } else {
    throw InputError("unknown constrained benchmark '" + key + "'");
  }
  return std::make_unique<Judged>(raw);
}

}  // namespace gaitlab
