#pragma once
// Small analytic problems for the optimiser tests.
// GCC 12 -O2 false positive (cf. GCC PR 105329) in core/problem.hpp's inline variable_names(),
// emitted with Problem's vtable in every file that defines a Problem.
#pragma GCC diagnostic ignored "-Wrestrict"
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "core/problem.hpp"

namespace gaitlab::test {

// Schaffer N.1: f1 = x^2, f2 = (x - 2)^2, x in [-10, 10]; Pareto set x in [0, 2]. With
// `min_x` set, points with x < min_x are infeasible (violation min_x - x): Pareto set [min_x, 2].
class Schaffer : public Problem {
 public:
  explicit Schaffer(double min_x = -1e300) : min_x_(min_x) {}
  std::string name() const override { return "schaffer"; }
  std::size_t dimension() const override { return 1; }
  Vector lower() const override { return {-10.0}; }
  Vector upper() const override { return {10.0}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"f1", Sense::minimise, "1"}, {"f2", Sense::minimise, "1"}};
  }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {x[0] * x[0], (x[0] - 2.0) * (x[0] - 2.0)};
    if (x[0] < min_x_) {
      e.feasible = false;
      e.reason = "x below min_x";
      e.violation = min_x_ - x[0];
    }
    return e;
  }

 private:
  double min_x_;
};

// ZDT1 (Zitzler, Deb, Thiele 2000) with n variables in [0, 1]; front f2 = 1 - sqrt(f1).
class Zdt1 : public Problem {
 public:
  explicit Zdt1(std::size_t n) : n_(n) {}
  std::string name() const override { return "zdt1"; }
  std::size_t dimension() const override { return n_; }
  Vector lower() const override { return Vector(n_, 0.0); }
  Vector upper() const override { return Vector(n_, 1.0); }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"f1", Sense::minimise, "1"}, {"f2", Sense::minimise, "1"}};
  }
  Evaluation evaluate(const Vector& x) const override {
    double g = 0.0;
    for (std::size_t i = 1; i < n_; ++i) g += x[i];
    g = 1.0 + 9.0 * g / double(n_ - 1);
    Evaluation e;
    e.objectives = {x[0], g * (1.0 - std::sqrt(x[0] / g))};
    return e;
  }

 private:
  std::size_t n_;
};

// Smooth bowl: f = sum (x_i - c_i)^2 on [-5, 5]^n, minimum 0 at c; default point given.
// Optionally a second objective "height" = x_0 (maximised) and integer genes.
class Bowl : public Problem {
 public:
  Bowl(Vector centre, Vector start, std::vector<bool> integer = {})
      : c_(std::move(centre)), start_(std::move(start)), integer_(std::move(integer)) {
    if (integer_.empty()) integer_.assign(c_.size(), false);
  }
  std::string name() const override { return "bowl"; }
  std::size_t dimension() const override { return c_.size(); }
  Vector lower() const override { return Vector(c_.size(), -5.0); }
  Vector upper() const override { return Vector(c_.size(), 5.0); }
  std::vector<bool> integer() const override { return integer_; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"distance2", Sense::minimise, "m^2"}, {"height", Sense::maximise, "m"}};
  }
  Vector default_point() const override { return start_; }
  Evaluation evaluate(const Vector& x) const override {
    if (x.size() != c_.size()) throw std::invalid_argument("bowl: wrong dimension");
    double f = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) f += (x[i] - c_[i]) * (x[i] - c_[i]);
    Evaluation e;
    e.objectives = {f, x[0]};
    return e;
  }

 private:
  Vector c_, start_;
  std::vector<bool> integer_;
};

// Rosenbrock's banana on [-5, 5]^2: minimum 0 at (1, 1); default point (-1.2, 1).
class Rosenbrock : public Problem {
 public:
  std::string name() const override { return "rosenbrock"; }
  std::size_t dimension() const override { return 2; }
  Vector lower() const override { return {-5.0, -5.0}; }
  Vector upper() const override { return {5.0, 5.0}; }
  std::vector<ObjectiveInfo> objectives() const override { return {{"f", Sense::minimise, "1"}}; }
  Vector default_point() const override { return {-1.2, 1.0}; }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2)};
    return e;
  }
};

// Mixed integer/real, two objectives: f1 = sum x, f2 = sum (10 - x); genes 0 and 2 integer.
class Mixed : public Problem {
 public:
  std::string name() const override { return "mixed"; }
  std::size_t dimension() const override { return 4; }
  Vector lower() const override { return {0, 0, -3, 0}; }
  Vector upper() const override { return {10, 10, 3.5, 1}; }
  std::vector<bool> integer() const override { return {true, false, true, false}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"f1", Sense::minimise, "1"}, {"f2", Sense::minimise, "1"}};
  }
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e;
    e.objectives = {x[0] + x[1] + x[2] * x[2] + x[3], (10 - x[0]) * (10 - x[1]) + x[3]};
    return e;
  }
};

// Bit-for-bit equality of doubles (distinguishes -0.0 from 0.0, equates identical NaNs).
inline bool same_bits(const Vector& a, const Vector& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

inline bool identical(const Population& a, const Population& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i].x, b[i].x) || !same_bits(a[i].eval.objectives, b[i].eval.objectives) ||
        a[i].eval.feasible != b[i].eval.feasible ||
        !same_bits({a[i].eval.violation}, {b[i].eval.violation}))
      return false;
  }
  return true;
}

}  // namespace gaitlab::test

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "driver/run.hpp"
#include "optimisers/optimiser.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab::test {

// Drive an optimiser for `generations` evolve() calls (stopping early when done()).
inline Population drive(const Optimiser& opt, const Problem& problem, std::size_t generations,
                        unsigned threads, std::uint64_t seed, const Vector& start = {},
                        std::size_t* used = nullptr) {
  Evaluator evaluator(threads);
  Rng rng(seed);
  Population pop = opt.initialise(problem, start, evaluator, rng);
  std::size_t g = 0;
  for (; g < generations && !opt.done(problem, pop); ++g)
    pop = opt.evolve(problem, pop, evaluator, rng);
  if (used) *used = g;
  return pop;
}

// The resume contract through the run driver (driver/run): a run of `total` generations on one
// thread against one of `first` generations on two threads resumed to `total` on one. front.csv
// and checkpoint/population.csv must be byte-identical (history.csv differs in wall time only).
inline void expect_resume_byte_identical(const Optimiser& opt, const Problem& problem,
                                         std::size_t first, std::size_t total, std::uint64_t seed) {
  namespace fs = std::filesystem;
  auto run = [&](const fs::path& dir, std::size_t generations, bool resume, unsigned threads) {
    RunOptions o;
    o.generations = generations;
    o.out_dir = dir.string();
    o.quiet = true;
    o.resume = resume;
    o.seed = seed;
    Evaluator evaluator(threads);
    (void)run_optimisation(opt, problem, evaluator, o);
  };
  const fs::path whole = gaitlab::testing::temp_path("resume_whole"),
                 part = gaitlab::testing::temp_path("resume_part");
  fs::remove_all(whole);
  fs::remove_all(part);
  run(whole, total, false, 1);
  run(part, first, false, 2);
  run(part, total, true, 1);
  auto bytes = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  EXPECT_FALSE(bytes(whole / "history.csv").empty());
  for (const char* file : {"front.csv", "checkpoint/population.csv"}) {
    EXPECT_FALSE(bytes(whole / file).empty()) << file;
    EXPECT_EQ(bytes(whole / file), bytes(part / file)) << file;
  }
  fs::remove_all(whole);
  fs::remove_all(part);
}

}  // namespace gaitlab::test
