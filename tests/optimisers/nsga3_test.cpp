// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/nsga3.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "benchmarks/problems.hpp"
#include "core/error.hpp"
#include "core/reference_directions.hpp"
#include "driver/run.hpp"
#include "optimisers/nsga2.hpp"
#include "test_problems.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab {
namespace {

Fitness point(double a, double b) {
  Fitness f;
  f.f = {a, b};
  return f;
}

TEST(Nsga3, PopulationSizesFromThePaper) {
  // Deb & Jain 2014, Table I: N is the smallest multiple of 4 >= H.
  const Nsga3 n3;
  EXPECT_EQ(n3.reference_points(3).size(), 91u);
  EXPECT_EQ(n3.population_for(3), 92u);
  EXPECT_EQ(n3.population_for(5), 212u);
  EXPECT_EQ(n3.population_for(8), 156u);
  EXPECT_EQ(n3.population_for(10), 276u);
  EXPECT_EQ(n3.population_for(15), 136u);
  Nsga3Options o;
  o.population = 40;
  o.divisions = 4;
  EXPECT_EQ(Nsga3(o).population_for(3), 40u);
  EXPECT_EQ(Nsga3(o).reference_points(3).size(), 15u);
  EXPECT_THROW(n3.reference_points(1), InputError);
  Nsga3Options given;
  given.population = 20;
  EXPECT_EQ(Nsga3(given).reference_points(2).size(), 20u);  // p = 19
  EXPECT_EQ(Nsga3(given).reference_points(3).size(), 15u);  // p = 4: C(6, 2) <= 20 < C(7, 2)
  EXPECT_EQ(Nsga3(given).population_for(3), 20u);
  given.population = 4;
  EXPECT_THROW(Nsga3(given).reference_points(5), InputError);
}

TEST(Nsga3, SelectionByHand) {
  // One front A(0,1) B(0.1,0.9) C(0.5,0.5) D(1,0) and a dominated E(0.6,0.6); keep 3 against
  // the references (0,1), (0.5,0.5), (1,0). Extremes D and A give intercepts 1, 1; A, B go to
  // (0,1) at distances 0 and 0.1, C and D to their own lines at 0. Every niche starts empty, so
  // each reference takes its closest member: A, C, D, whatever the random order; B and E never.
  const std::vector<Fitness> f = {point(0, 1), point(0.1, 0.9), point(0.5, 0.5), point(1, 0),
                                  point(0.6, 0.6)};
  const std::vector<Vector> refs = {{0, 1}, {0.5, 0.5}, {1, 0}};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    auto keep = nsga3_select(f, refs, 3, rng);
    std::sort(keep.begin(), keep.end());
    EXPECT_EQ(keep, (std::vector<std::size_t>{0, 2, 3})) << "seed " << seed;
  }
  // Whole fronts that fit are kept without niching: the front plus E for n = 5.
  Rng rng(1);
  auto all = nsga3_select(f, refs, 5, rng);
  std::sort(all.begin(), all.end());
  EXPECT_EQ(all, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(Nsga3, DegenerateFrontsFallBackAndStillChooseDistinctMembers) {
  // Identical points: the extreme points coincide (a singular plane), so the intercepts fall
  // back; the selection must still return n distinct candidates.
  const std::vector<Fitness> same(6, point(0.3, 0.3));
  Rng rng(4);
  auto keep = nsga3_select(same, das_dennis(2, 4), 4, rng);
  EXPECT_EQ(std::set<std::size_t>(keep.begin(), keep.end()).size(), 4u);
  // Infeasible only, equal violation: the first by index.
  std::vector<Fitness> bad(5, point(std::nan(""), std::nan("")));
  for (auto& b : bad) b.feasible = false, b.violation = 2.0;
  EXPECT_EQ(nsga3_select(bad, das_dennis(2, 4), 3, rng), (std::vector<std::size_t>{0, 1, 2}));
}

// Inverted generational distance from the reference directions projected on the unit sphere
// (the points NSGA-III aims at on DTLZ2) to the population.
double igd_to_targets(const Population& pop, const std::vector<Vector>& refs) {
  double sum = 0;
  for (const Vector& w : refs) {
    double norm = 0;
    for (double c : w) norm += c * c;
    norm = std::sqrt(norm);
    double best = 1e300;
    for (const Individual& ind : pop) {
      double d2 = 0;
      for (std::size_t j = 0; j < w.size(); ++j)
        d2 += std::pow(ind.eval.objectives[j] - w[j] / norm, 2);
      best = std::min(best, d2);
    }
    sum += std::sqrt(best);
  }
  return sum / double(refs.size());
}

TEST(Nsga3, Dtlz2ThreeObjectivesConvergesAndSpreadsOverTheReferencePoints) {
  // Deb & Jain's DTLZ2 case: 3 objectives, 12 variables, N = 92, 250 generations.
  const auto problem = make_benchmark("dtlz2", 3);
  const Nsga3 n3;
  const Population pop = test::drive(n3, *problem, 250, 1, 1);
  ASSERT_EQ(pop.size(), 92u);
  double worst = 0;
  for (const Individual& ind : pop) {
    double r = 0;
    for (double v : ind.eval.objectives) r += v * v;
    worst = std::max(worst, std::abs(std::sqrt(r) - 1.0));
  }
  const auto refs = n3.reference_points(3);
  const double igd3 = igd_to_targets(pop, refs);
  // NSGA-II with the same budget (population 92, same operators' defaults) spreads by crowding.
  Nsga2Options o2;
  o2.population = 92;
  const double igd2 = igd_to_targets(test::drive(Nsga2(o2), *problem, 250, 1, 1), refs);
  std::cout << "[ info ] DTLZ2 (M = 3, 250 generations): NSGA-III worst |r - 1| " << worst
            << ", IGD to the 91 targets " << igd3 << " (NSGA-II: " << igd2 << ")\n";
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(igd3, 0.01);
  EXPECT_LT(igd3, igd2 / 2);
}

TEST(Nsga3, ConstraintDominationKeepsTheFeasibleFront) {
  // x < 1 infeasible: the constrained front is x in [1, 2].
  const test::Schaffer problem(1.0);
  Nsga3Options o;
  o.population = 40;
  o.divisions = 39;
  const Population pop = test::drive(Nsga3(o), problem, 100, 1, 2);
  for (const Individual& ind : pop) {
    EXPECT_TRUE(ind.eval.feasible) << "x = " << ind.x[0];
    EXPECT_GE(ind.x[0], 1.0);
    EXPECT_LE(ind.x[0], 2.0 + 1e-3);
  }
}

TEST(Nsga3, SameSeedSamePopulationWithOneOrTwoThreads) {
  const test::Mixed problem;
  Nsga3Options o;
  o.population = 20;
  o.divisions = 19;
  const Population a = test::drive(Nsga3(o), problem, 20, 1, 5);
  const Population b = test::drive(Nsga3(o), problem, 20, 2, 5);
  const Population c = test::drive(Nsga3(o), problem, 20, 2, 6);
  EXPECT_TRUE(test::identical(a, b));
  EXPECT_FALSE(test::identical(a, c));
  for (const Individual& ind : a) {
    EXPECT_EQ(ind.x[0], std::round(ind.x[0]));  // integer genes stay integral
    EXPECT_EQ(ind.x[2], std::round(ind.x[2]));
  }
}

TEST(Nsga3, ResumedRunEndsByteIdentical) {
  test::expect_resume_byte_identical(Nsga3(), *make_benchmark("dtlz2", 3), 5, 12, 9);
}

TEST(Nsga3, OptionErrorsNameTheValues) {
  Nsga3Options o;
  o.population = 7;
  EXPECT_THROW(Nsga3{o}, InputError);
  o = {};
  o.inner_divisions = 2;
  EXPECT_THROW(Nsga3{o}, InputError);
  o = {};
  o.p_c = 1.5;
  try {
    Nsga3{o};
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "nsga3: p_c must be in [0, 1], got 1.500000");
  }
  o = {};
  o.divisions = 200;  // 10 objectives: C(209, 200) points
  EXPECT_THROW(Nsga3(o).reference_points(10), InputError);
}

}  // namespace
}  // namespace gaitlab
