// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/sum_of_values.hpp"
#include "core/error.hpp"
#include "optimisers/ga.hpp"
#include "optimisers/nsga2.hpp"
#include "optimisers/random_search.hpp"
#include "test_problems.hpp"

namespace gaitlab {
namespace {

using ::testing::ElementsAre;

TEST(Registry, Names) {
  EXPECT_THAT(optimiser_names(),
              ElementsAre("ga", "nsga2", "nsga3", "moead", "smsemoa", "random", "nlopt:LN_BOBYQA",
                          "nlopt:LN_COBYLA", "nlopt:LN_NELDERMEAD", "nlopt:LN_SBPLX"));
  for (const std::string& name : optimiser_names())
    EXPECT_EQ(make_optimiser(name, {})->name(), name);
}

TEST(Registry, UnknownNameListsTheValidOnes) {
  const std::string expected =
      "unknown optimiser 'nsga4'; valid names: ga, nsga2, nsga3, moead, smsemoa, random, "
      "nlopt:LN_BOBYQA, "
      "nlopt:LN_COBYLA, nlopt:LN_NELDERMEAD, nlopt:LN_SBPLX";
  try {
    make_optimiser("nsga4", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), expected);
  }
  EXPECT_THROW(make_optimiser("nlopt:LN_PRAXIS", {}), InputError);
  EXPECT_THROW(make_optimiser("", {}), InputError);
}

TEST(Registry, ConfigReachesTheOptimisers) {
  OptimiserConfig c;
  c.population = 12;
  c.objective = 0;
  c.target = 3.0;
  auto ga = make_optimiser("ga", c);
  EXPECT_EQ(dynamic_cast<Ga&>(*ga).options().population, 12u);
  EXPECT_EQ(dynamic_cast<Ga&>(*ga).options().target, 3.0);
  EXPECT_EQ(dynamic_cast<Nsga2&>(*make_optimiser("nsga2", c)).options().population, 12u);
  EXPECT_EQ(dynamic_cast<RandomSearch&>(*make_optimiser("random", c)).options().population, 12u);
  EXPECT_EQ(dynamic_cast<Nsga2&>(*make_optimiser("nsga2", {})).options().population, 100u);
  EXPECT_EQ(dynamic_cast<Ga&>(*make_optimiser("ga", {})).options().population, 10u);

  c.evaluations_per_generation = 7;
  c.scalarisation = Scalarisation::weighted_sum;
  c.weights = {1, 2};
  const auto nlopt = make_optimiser("nlopt:LN_SBPLX", c);
  const NloptOptions& nl = dynamic_cast<NloptLocal&>(*nlopt).options();
  EXPECT_EQ(nl.algorithm, "LN_SBPLX");
  EXPECT_EQ(nl.evaluations_per_generation, 7u);
  EXPECT_EQ(nl.weights, (std::vector<double>{1, 2}));

  // The registry's GA solves the thesis test problem.
  c = {};
  c.target = 0.0;
  const Population pop = test::drive(*make_optimiser("ga", c), SumOfValues(), 2000, 1, 1);
  double best = 1e9;
  for (const Individual& i : pop) best = std::min(best, i.eval.objectives[0]);
  EXPECT_EQ(best, 0.0);
}

TEST(Registry, InvalidOptionsAreInputErrorsWithTheOptimisersMessage) {
  OptimiserConfig c;
  c.population = 7;
  try {
    make_optimiser("nsga2", c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "nsga2: population must be even and >= 4, got 7");
  }
  c = {};
  c.population = 3;  // ga: elites 4 >= population 3
  try {
    make_optimiser("ga", c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ga: elites must be < population (3), got 4");
  }
}

TEST(Registry, EveryOptimiserNamesTheOptionsItReads) {
  for (const auto& name : optimiser_names()) EXPECT_FALSE(optimiser_options(name).empty()) << name;
  EXPECT_THAT(optimiser_options("ga"), ElementsAre("population", "objective", "target"));
  EXPECT_THAT(optimiser_options("nsga2"), ElementsAre("population", "around_start"));
  EXPECT_THAT(optimiser_options("random"), ElementsAre("population", "archive"));
  EXPECT_THAT(optimiser_options("nlopt:LN_COBYLA"),
              ElementsAre("evaluations_per_generation", "objective", "weights"));
  EXPECT_THAT(optimiser_options("nsga3"), ElementsAre("population"));
  EXPECT_THROW(optimiser_options("nsga4"), InputError);
}

}  // namespace
}  // namespace gaitlab
