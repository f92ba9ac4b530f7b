// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/moead.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "benchmarks/problems.hpp"
#include "core/error.hpp"
#include "driver/run.hpp"
#include "test_problems.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab {
namespace {

TEST(Moead, DecompositionsByHand) {
  // Tchebycheff: max(0.3 * 0.5, 0.7 * 0.2) = 0.15; a zero weight counts as 1e-6.
  EXPECT_DOUBLE_EQ(decomposed({0.5, 0.2}, {0.3, 0.7}, {0, 0}, Decomposition::tchebycheff, 5), 0.15);
  EXPECT_DOUBLE_EQ(decomposed({0.5, 0.2}, {0, 1}, {0, 0}, Decomposition::tchebycheff, 5), 0.2);
  EXPECT_DOUBLE_EQ(decomposed({0.5, 0.2}, {1, 0}, {0.1, 0}, Decomposition::tchebycheff, 5), 0.4);
  // PBI: f - z = (1, 1) against w = (1, 0): d1 = 1 along, d2 = 1 across, g = 1 + theta.
  EXPECT_DOUBLE_EQ(decomposed({1, 1}, {1, 0}, {0, 0}, Decomposition::pbi, 5), 6.0);
  EXPECT_NEAR(decomposed({1, 1}, {0.5, 0.5}, {0, 0}, Decomposition::pbi, 5), std::sqrt(2.0), 1e-15);
}

TEST(Moead, WeightsAndPopulation) {
  const Moead m;
  EXPECT_EQ(m.weights(2).size(), 100u);
  EXPECT_EQ(m.weights(3).size(), 91u);
  MoeadOptions o;
  o.population = 50;
  EXPECT_EQ(Moead(o).weights(3).size(), 45u);  // p = 8: C(10, 2), the largest lattice <= 50
  EXPECT_EQ(Moead(o).weights(2).size(), 50u);
  o.population = 3;
  EXPECT_THROW(Moead(o).weights(4), InputError);  // 4 weights at least
}

double zdt1_gap(const Population& pop) {
  double worst = 0;
  for (const Individual& ind : pop)
    worst = std::max(worst, ind.eval.objectives[1] - (1 - std::sqrt(ind.eval.objectives[0])));
  return worst;
}

TEST(Moead, ConvergesOnZdt1AndDtlz2WithEitherVariationOrDecomposition) {
  const test::Zdt1 zdt1(10);
  for (auto variation : {MoeadVariation::sbx, MoeadVariation::de}) {
    MoeadOptions o;
    o.variation = variation;
    const Population pop = test::drive(Moead(o), zdt1, 250, 1, 3);
    const double gap = zdt1_gap(pop);
    std::cout << "[ info ] ZDT1 (n = 10, 250 generations) "
              << (variation == MoeadVariation::sbx ? "sbx" : "de") << ": worst f2 above the front "
              << gap << "\n";
    EXPECT_LT(gap, 0.05);
  }
  const auto dtlz2 = make_benchmark("dtlz2", 3);
  for (auto d : {Decomposition::tchebycheff, Decomposition::pbi}) {
    MoeadOptions o;
    o.decomposition = d;
    const Population pop = test::drive(Moead(o), *dtlz2, 250, 1, 1);
    double worst = 0;
    for (const Individual& ind : pop) {
      double r = 0;
      for (double v : ind.eval.objectives) r += v * v;
      worst = std::max(worst, std::abs(std::sqrt(r) - 1));
    }
    std::cout << "[ info ] DTLZ2 (M = 3, 250 generations) "
              << (d == Decomposition::pbi ? "pbi" : "tchebycheff") << ": worst |r - 1| " << worst
              << "\n";
    EXPECT_LT(worst, 0.02);
  }
}

TEST(Moead, ReplacementLimitBoundsHowOftenOneChildIsKept) {
  // From a random start most children improve many neighbours: with no limit some child takes
  // three or more slots; with n_r = 2 none takes more than two.
  const test::Zdt1 zdt1(10);
  for (std::size_t nr : {0u, 2u}) {
    MoeadOptions o;
    o.replacements = nr;
    const Moead m(o);
    Evaluator ev(1);
    Rng rng(11);
    const Population start = m.initialise(zdt1, {}, ev, rng);
    const Population next = m.evolve(zdt1, start, ev, rng);
    std::map<Vector, int> copies;
    for (std::size_t i = 0; i < next.size(); ++i)
      if (next[i].x != start[i].x) ++copies[next[i].x];
    int most = 0;
    for (auto& [x, k] : copies) most = std::max(most, k);
    if (nr == 2)
      EXPECT_LE(most, 2);
    else
      EXPECT_GE(most, 3);
  }
}

TEST(Moead, ConstraintDominationKeepsTheFeasibleFront) {
  const test::Schaffer problem(1.0);  // x < 1 infeasible
  MoeadOptions o;
  o.population = 40;
  const Population pop = test::drive(Moead(o), problem, 100, 1, 2);
  for (const Individual& ind : pop) {
    EXPECT_TRUE(ind.eval.feasible) << "x = " << ind.x[0];
    EXPECT_GE(ind.x[0], 1.0);
    EXPECT_LE(ind.x[0], 2.0 + 1e-3);
  }
}

TEST(Moead, SameSeedSamePopulationWithOneOrTwoThreadsAndResumeIsExact) {
  const test::Mixed problem;
  MoeadOptions o;
  o.population = 20;
  const Population a = test::drive(Moead(o), problem, 20, 1, 5);
  const Population b = test::drive(Moead(o), problem, 20, 2, 5);
  const Population c = test::drive(Moead(o), problem, 20, 2, 6);
  EXPECT_TRUE(test::identical(a, b));
  EXPECT_FALSE(test::identical(a, c));

  test::expect_resume_byte_identical(Moead(), *make_benchmark("dtlz2", 3), 5, 12, 4);
}

TEST(Moead, BudgetIsMetExactly) {
  const test::Zdt1 zdt1(10);
  Evaluator ev(1);
  ev.set_limit(150);  // the initial 100 and 50 children
  Rng rng(1);
  const Moead m;
  Population pop = m.initialise(zdt1, {}, ev, rng);
  pop = m.evolve(zdt1, pop, ev, rng);
  EXPECT_EQ(ev.count(), 150u);
  EXPECT_EQ(pop.size(), 100u);
}

TEST(Moead, OptionErrorsNameTheValues) {
  MoeadOptions o;
  o.neighbours = 1;
  EXPECT_THROW(Moead{o}, InputError);
  o = {};
  o.delta = 2;
  try {
    Moead{o};
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "moead: delta must be in [0, 1], got 2.000000");
  }
  o = {};
  o.f = 0;
  EXPECT_THROW(Moead{o}, InputError);
}

}  // namespace
}  // namespace gaitlab
