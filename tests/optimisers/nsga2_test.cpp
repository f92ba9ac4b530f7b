// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/nsga2.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "optimisers/operators.hpp"
#include "test_problems.hpp"

namespace gaitlab {
namespace {

// Largest gap between consecutive sorted values, including the ends lo and hi.
double largest_gap(std::vector<double> v, double lo, double hi) {
  std::sort(v.begin(), v.end());
  double gap = v.front() - lo;
  for (std::size_t i = 1; i < v.size(); ++i) gap = std::max(gap, v[i] - v[i - 1]);
  return std::max(gap, hi - v.back());
}

TEST(Nsga2, SchafferFrontMatchesTheAnalyticOne) {
  const test::Schaffer problem;
  const Population pop = test::drive(Nsga2(), problem, 100, 1, 1);
  ASSERT_EQ(pop.size(), 100u);
  std::vector<double> xs;
  for (const Individual& ind : pop) {
    // Pareto set x in [0, 2] (start was uniform on [-10, 10]).
    EXPECT_GE(ind.x[0], -1e-3);
    EXPECT_LE(ind.x[0], 2.0 + 1e-3);
    xs.push_back(ind.x[0]);
  }
  // Spread along the whole front: no hole wider than 0.1 in x (100 points on a length of 2).
  EXPECT_LT(largest_gap(xs, 0.0, 2.0), 0.1);
  // All of them mutually non-dominated.
  EXPECT_EQ(non_dominated_feasible(pop, problem.objectives()).size(), pop.size());
}

TEST(Nsga2, Zdt1ConvergesToTheFront) {
  const test::Zdt1 problem(10);
  const Population pop = test::drive(Nsga2(), problem, 200, 1, 3);
  double worst = 0.0, mean = 0.0;
  std::vector<double> f1;
  for (const Individual& ind : pop) {
    const double d = ind.eval.objectives[1] - (1.0 - std::sqrt(ind.eval.objectives[0]));
    worst = std::max(worst, d);
    mean += d / double(pop.size());
    f1.push_back(ind.eval.objectives[0]);
  }
  std::cout << "[ info ] ZDT1 (n=10, 200 generations): f2 above the front by mean " << mean
            << ", worst " << worst << "; widest f1 gap " << largest_gap(f1, 0, 1) << "\n";
  EXPECT_LT(worst, 0.05);
  EXPECT_LT(largest_gap(f1, 0.0, 1.0), 0.1);
}

TEST(Nsga2, ConstraintDominationFindsTheFeasibleFront) {
  // x < 1 infeasible: the constrained front is x in [1, 2].
  const test::Schaffer problem(1.0);
  const Population pop = test::drive(Nsga2(), problem, 100, 1, 2);
  std::vector<double> xs;
  for (const Individual& ind : pop) {
    EXPECT_TRUE(ind.eval.feasible) << "x = " << ind.x[0];
    EXPECT_GE(ind.x[0], 1.0);
    EXPECT_LE(ind.x[0], 2.0 + 1e-3);
    xs.push_back(ind.x[0]);
  }
  EXPECT_LT(largest_gap(xs, 1.0, 2.0), 0.05);
}

TEST(Nsga2, IntegerGenesStayIntegralAndInBounds) {
  const test::Mixed problem;
  const Population pop = test::drive(Nsga2(), problem, 30, 1, 4);
  const Vector lo = problem.lower(), hi = problem.upper();
  for (const Individual& ind : pop) {
    EXPECT_EQ(ind.x[0], std::round(ind.x[0]));
    EXPECT_EQ(ind.x[2], std::round(ind.x[2]));
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_GE(ind.x[i], lo[i]);
      EXPECT_LE(ind.x[i], hi[i]);
    }
    EXPECT_LE(ind.x[2], 3.0);  // the integral part of [-3, 3.5]
  }
}

TEST(Nsga2, ElitistSurvivalNeverLosesTheBestFront) {
  // (mu + lambda): every non-dominated parent either survives or is dominated by a survivor.
  const test::Zdt1 problem(5);
  Evaluator ev(1);
  Rng rng(9);
  const Nsga2 nsga2;
  Population pop = nsga2.initialise(problem, {}, ev, rng);
  for (int g = 0; g < 10; ++g) {
    const Population next = nsga2.evolve(problem, pop, ev, rng);
    ASSERT_EQ(next.size(), 100u);
    const std::vector<Fitness> after = fitness_of(next, problem.objectives());
    for (const Individual& parent : non_dominated_feasible(pop, problem.objectives())) {
      const Vector f = minimised(parent.eval, problem.objectives());
      bool kept_or_beaten = false;
      for (const Fitness& s : after)
        kept_or_beaten = kept_or_beaten || s.f == f || dominates(s.f, f);
      EXPECT_TRUE(kept_or_beaten) << "generation " << g;
    }
    pop = next;
  }
  EXPECT_EQ(ev.count(), 100u * 11u);
}

TEST(Nsga2, StartPointIsTheFirstIndividual) {
  const test::Bowl problem({0, 0}, {1.5, -2.0});
  Evaluator ev(1);
  Rng rng(1);
  EXPECT_EQ(Nsga2().initialise(problem, {}, ev, rng)[0].x, (Vector{1.5, -2.0}));
  EXPECT_EQ(Nsga2().initialise(problem, {3, 4}, ev, rng)[0].x, (Vector{3, 4}));
}

TEST(Nsga2, SameSeedSamePopulationWithOneOrTwoThreads) {
  const test::Mixed problem;
  const Population a = test::drive(Nsga2(), problem, 20, 1, 5);
  const Population b = test::drive(Nsga2(), problem, 20, 2, 5);
  const Population c = test::drive(Nsga2(), problem, 20, 2, 6);
  EXPECT_TRUE(test::identical(a, b));
  EXPECT_FALSE(test::identical(a, c));
}

// f = (x, x) on [0, 1]: every distinct point is its own front, so a tournament is won by the
// smaller x. Records the points it evaluates, to see the offspring.
class Chain : public Problem {
 public:
  std::string name() const override { return "chain"; }
  std::size_t dimension() const override { return 1; }
  Vector lower() const override { return {0.0}; }
  Vector upper() const override { return {1.0}; }
  std::vector<ObjectiveInfo> objectives() const override {
    return {{"f1", Sense::minimise, "1"}, {"f2", Sense::minimise, "1"}};
  }
  Evaluation evaluate(const Vector& x) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    seen_.push_back(x[0]);
    Evaluation e;
    e.objectives = {x[0], x[0]};
    return e;
  }
  std::vector<double> take() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(seen_, {});
  }

 private:
  mutable std::mutex mutex_;
  mutable std::vector<double> seen_;
};

TEST(Nsga2, EveryIndividualEntersExactlyTwoTournaments) {
  // No crossover, (practically) no mutation: each child is a copy of a tournament winner, so a
  // parent's copies among the children count the tournaments it won. Entering exactly two, the
  // best wins exactly two and the worst none; drawn with replacement, the best's count varies.
  for (std::size_t n : {100u, 6u, 10u}) {  // 6 and 10: the N % 4 == 2 extension
    Nsga2Options o;
    o.population = n;
    o.p_c = 0.0;
    o.p_m = 1e-300;
    const Nsga2 nsga2(o);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const Chain problem;
      Evaluator ev(1);
      Rng rng(seed);
      const Population parents = nsga2.initialise(problem, {}, ev, rng);
      (void)problem.take();
      const Population next = nsga2.evolve(problem, parents, ev, rng);
      ASSERT_EQ(next.size(), n);
      const std::vector<double> children = problem.take();
      ASSERT_EQ(children.size(), n);
      std::map<double, int> copies;
      for (const Individual& p : parents) copies[p.x[0]] = 0;
      ASSERT_EQ(copies.size(), n) << "parents must be distinct";
      for (double c : children) {
        ASSERT_TRUE(copies.count(c)) << "child " << c << " is no parent's copy";
        ++copies[c];
      }
      EXPECT_EQ(copies.begin()->second, 2) << "best, n " << n << " seed " << seed;
      EXPECT_EQ(copies.rbegin()->second, 0) << "worst, n " << n << " seed " << seed;
      for (auto [x, k] : copies) EXPECT_LE(k, 2) << "x " << x << ", n " << n << " seed " << seed;
    }
  }
}

TEST(Nsga2, EvolveRefusesAPopulationOfAnotherSize) {
  const test::Zdt1 problem(3);
  Evaluator ev(1);
  Rng rng(1);
  Nsga2Options o;
  o.population = 8;
  const Population pop = Nsga2(o).initialise(problem, {}, ev, rng);
  try {
    (void)Nsga2().evolve(problem, pop, ev, rng);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "nsga2: population has 8 individuals, options.population is 100");
  }
}

TEST(Nsga2, OptionErrorsNameTheValues) {
  std::string why;
  Nsga2Options o;
  o.population = 7;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "nsga2: population must be even and >= 4, got 7");
  o.population = 2;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "nsga2: population must be even and >= 4, got 2");
  o = {};
  o.p_c = 1.5;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "nsga2: p_c must be in [0, 1], got 1.500000");
  o = {};
  o.eta_m = -1;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "nsga2: eta_m must be finite and >= 0, got -1.000000");
  EXPECT_TRUE(Nsga2Options{}.valid(&why));
  o = {};
  o.population = 6;  // not a multiple of 4: the defined extension (nsga2.hpp)
  EXPECT_TRUE(o.valid(&why));
  o.population = 5;
  EXPECT_THROW(Nsga2{o}, InputError);
}

}  // namespace
}  // namespace gaitlab
