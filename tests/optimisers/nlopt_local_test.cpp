// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/nlopt_local.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/constrained_problem.hpp"
#include "core/error.hpp"
#include "test_problems.hpp"

namespace gaitlab {
namespace {

using ::testing::HasSubstr;

NloptOptions with(const std::string& algorithm) {
  NloptOptions o;
  o.algorithm = algorithm;
  return o;
}

double dist2(const Individual& ind) {
  return ind.eval.objectives[0];
}

// The run's best point (the population holds the whole NLopt run, start first).
const Individual& top(const NloptLocal& opt, const Problem& problem, const Population& pop) {
  return pop.at(opt.best(problem, pop));
}

TEST(NloptLocal, BobyqaConvergesFromTheDefaultPointAndNeverGetsWorse) {
  const test::Bowl problem({1.0, -2.0, 0.5}, {4.0, 3.0, -4.0});
  const NloptLocal opt(with("LN_BOBYQA"));
  Evaluator ev(1);
  Rng rng(1);
  Population pop = opt.initialise(problem, {}, ev, rng);
  ASSERT_EQ(pop.size(), 1u);
  EXPECT_EQ(pop[0].x, (Vector{4.0, 3.0, -4.0}));
  double previous = dist2(pop[0]);
  const double start = previous;
  int generations = 0;
  for (; generations < 20 && !opt.done(problem, pop); ++generations) {
    const std::size_t before = ev.count();
    const Population previous_pop = pop;
    pop = opt.evolve(problem, pop, ev, rng);
    EXPECT_LE(ev.count() - before, 50u);  // the generation's budget
    EXPECT_EQ(pop.size(), ev.count());    // the start + every evaluated point, in order
    EXPECT_TRUE(test::identical(Population(pop.begin(), pop.begin() + previous_pop.size()),
                                previous_pop));          // the run so far is kept as it was
    EXPECT_LE(dist2(top(opt, problem, pop)), previous);  // never worse
    for (const Individual& ind : pop) EXPECT_LE(dist2(top(opt, problem, pop)), dist2(ind));
    previous = dist2(top(opt, problem, pop));
  }
  const Individual& best = top(opt, problem, pop);
  std::cout << "[ info ] BOBYQA: " << start << " -> " << dist2(best) << " in " << generations
            << " generations, " << ev.count() << " evaluations\n";
  EXPECT_LT(dist2(best), 1e-8);
  EXPECT_NEAR(best.x[0], 1.0, 1e-4);
  EXPECT_NEAR(best.x[1], -2.0, 1e-4);
  EXPECT_NEAR(best.x[2], 0.5, 1e-4);
  EXPECT_TRUE(opt.done(problem, pop));  // stopped on its tolerance before the budget
}

TEST(NloptLocal, BobyqaConvergesOnRosenbrockOverSeveralGenerations) {
  const test::Rosenbrock problem;
  const NloptLocal opt(with("LN_BOBYQA"));
  Evaluator ev(1);
  Rng rng(1);
  Population pop = opt.initialise(problem, {}, ev, rng);
  const double start = dist2(pop[0]);
  double previous = start;
  int generations = 0;
  for (; generations < 100 && !opt.done(problem, pop); ++generations) {
    pop = opt.evolve(problem, pop, ev, rng);
    EXPECT_LE(dist2(top(opt, problem, pop)), previous);
    previous = dist2(top(opt, problem, pop));
  }
  const Individual& best = top(opt, problem, pop);
  std::cout << "[ info ] BOBYQA on Rosenbrock: " << start << " -> " << dist2(best) << " in "
            << generations << " generations, " << ev.count() << " evaluations\n";
  EXPECT_GT(generations, 1);  // needed more than one 50-evaluation generation
  EXPECT_NEAR(best.x[0], 1.0, 1e-4);
  EXPECT_NEAR(best.x[1], 1.0, 1e-4);
}

TEST(NloptLocal, BudgetLimitedRunIsNotDone) {
  const test::Rosenbrock problem;
  for (const std::string& a : NloptLocal::algorithms()) {
    NloptOptions o = with(a);
    o.evaluations_per_generation = 5;
    const NloptLocal opt(o);
    Evaluator ev(1);
    Rng rng(1);
    Population pop = opt.initialise(problem, {}, ev, rng);
    pop = opt.evolve(problem, pop, ev, rng);
    EXPECT_EQ(ev.count(), 1u + 5u) << a;  // start + exactly the budget
    EXPECT_EQ(pop.size(), 6u) << a;
    EXPECT_FALSE(opt.done(problem, pop)) << a;
  }
}

TEST(NloptLocal, EveryAlgorithmImprovesOnTheBowl) {
  const test::Bowl problem({1.0, -2.0}, {4.0, 3.0});
  for (const std::string& a : NloptLocal::algorithms()) {
    const NloptLocal opt(with(a));
    const Population pop = test::drive(opt, problem, 10, 1, 1);
    EXPECT_LT(dist2(top(opt, problem, pop)), 1e-4) << a;
  }
}

TEST(NloptLocal, StartsFromGivenStartElseDefaultElseCentre) {
  Evaluator ev(1);
  Rng rng(1);
  const NloptLocal opt;
  EXPECT_EQ(opt.initialise(test::Bowl({0, 0}, {1, 2}), {3, -1}, ev, rng)[0].x, (Vector{3, -1}));
  EXPECT_EQ(opt.initialise(test::Bowl({0, 0}, {1, 2}), {}, ev, rng)[0].x, (Vector{1, 2}));
  EXPECT_EQ(opt.initialise(test::Bowl({0, 0}, {}), {}, ev, rng)[0].x, (Vector{0, 0}));
  EXPECT_EQ(opt.initialise(test::Schaffer(), {}, ev, rng)[0].x, (Vector{0}));
}

TEST(NloptLocal, MaximisedObjectiveIsNegated) {
  // Objective 1 is "height" = x0, maximised: the refiner pushes x0 to its upper bound 5.
  NloptOptions o = with("LN_SBPLX");
  o.objective = 1;
  const NloptLocal opt(o);
  const test::Bowl problem({0, 0}, {0, 0});
  const Population pop = test::drive(opt, problem, 5, 1, 1);
  EXPECT_NEAR(top(opt, problem, pop).x[0], 5.0, 1e-6);
}

TEST(NloptLocal, WeightedSumOfMinimisedObjectives) {
  // minimise (x0 - 1)^2 + x1^2 - 2 x0  ->  x0 = 2, x1 = 0.
  NloptOptions o = with("LN_BOBYQA");
  o.scalarisation = Scalarisation::weighted_sum;
  o.weights = {1.0, 2.0};
  const NloptLocal opt(o);
  const test::Bowl problem({1, 0}, {-3, 3});
  const Population pop = test::drive(opt, problem, 10, 1, 1);
  EXPECT_NEAR(top(opt, problem, pop).x[0], 2.0, 1e-4);
  EXPECT_NEAR(top(opt, problem, pop).x[1], 0.0, 1e-4);
}

TEST(NloptLocal, CobylaRespectsObjectiveConstraints) {
  // minimise (x0^2 + x1^2) subject to height = x0 >= 1.5  ->  (1.5, 0), value 2.25.
  NloptOptions o = with("LN_COBYLA");
  o.objective = 0;
  const NloptLocal opt(o);
  const ConstrainedProblem problem(std::make_shared<test::Bowl>(Vector{0, 0}, Vector{4, 4}),
                                   {{"height", false, 1, false, 1.5}});
  const Population pop = test::drive(opt, problem, 20, 1, 1);
  const Individual& best = top(opt, problem, pop);
  EXPECT_TRUE(best.eval.feasible);
  EXPECT_NEAR(best.x[0], 1.5, 1e-4);
  EXPECT_NEAR(best.x[1], 0.0, 1e-4);
  EXPECT_GE(best.x[0], 1.5);
  // Points that break the constraint carry a violation; those that meet it carry none.
  bool broke = false;
  for (const Individual& ind : pop) {
    EXPECT_EQ(ind.eval.feasible, ind.x[0] >= 1.5);
    EXPECT_EQ(ind.eval.violation > 0, ind.x[0] < 1.5);
    broke = broke || ind.x[0] < 1.5;
  }
  EXPECT_TRUE(broke);  // the unconstrained optimum (0, 0) pulls it across the bound
}

TEST(NloptLocal, OnlyCobylaAcceptsConstraints) {
  const ConstrainedProblem problem(std::make_shared<test::Bowl>(Vector{0, 0}, Vector{4, 4}),
                                   {{"height", false, 1, false, 1.5}});
  Evaluator ev(1);
  Rng rng(1);
  try {
    NloptLocal(with("LN_BOBYQA")).initialise(problem, {}, ev, rng);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nlopt:LN_BOBYQA does not support constraints; use "
                                    "nlopt:LN_COBYLA"));
  }
}

// One NLopt run, not a restart per generation: BOBYQA needs 2n+1 evaluations to build its model,
// so a restart every few evaluations (the old behaviour: each generation a new run from the best
// point, with its initial step) never gets past that, and on ZDT1 lowered f1 by exactly the initial
// step (0.1 of the range) per restart. One run of the same budget goes much further.
TEST(NloptLocal, GenerationsContinueOneRunOnZdt1) {
  const test::Zdt1 problem(10);
  NloptOptions o = with("LN_BOBYQA");
  o.evaluations_per_generation = 10;  // < 2n + 1 = 21: a restarting refiner would never model
  const NloptLocal opt(o);
  Evaluator ev(1);
  Rng rng(1);
  Population pop = opt.initialise(problem, {}, ev, rng);  // the centre, f1 = 0.5
  for (int g = 0; g < 3 && !opt.done(problem, pop); ++g) pop = opt.evolve(problem, pop, ev, rng);
  EXPECT_EQ(ev.count(), 31u);
  const double f1 = top(opt, problem, pop).eval.objectives[0];
  // Three restarts reach 0.5 - 3 * 0.1 = 0.2 (each probes +-0.1 and stops before modelling).
  std::cout << "[ info ] BOBYQA on ZDT1 f1: 0.5 -> " << f1 << " in " << ev.count()
            << " evaluations\n";
  EXPECT_LT(f1, 0.5 - 0.1 * 3 - 0.05);
  // Same points as one evolve() with the whole budget: generations only checkpoint the run.
  NloptOptions whole = o;
  whole.evaluations_per_generation = 30;
  const NloptLocal one(whole);
  Evaluator ev2(1);
  Population once = one.initialise(problem, {}, ev2, rng);
  once = one.evolve(problem, once, ev2, rng);
  ASSERT_EQ(once.size(), pop.size());
  EXPECT_TRUE(test::identical(once, pop));
}

TEST(NloptLocal, IntegerGenesAreHeldAtTheirStartValues) {
  const test::Bowl problem({1.0, 2.3, -1.0}, {4.0, 3.0, 2.0}, {false, true, false});
  const NloptLocal opt;
  const Population pop = test::drive(opt, problem, 10, 1, 1);
  for (const Individual& ind : pop) EXPECT_EQ(ind.x[1], 3.0);
  EXPECT_NEAR(top(opt, problem, pop).x[0], 1.0, 1e-4);
  EXPECT_NEAR(top(opt, problem, pop).x[2], -1.0, 1e-4);
}

// Infeasible for x0 < 0.5: the unconstrained optimum x0 = 0 is off limits.
class Walled : public test::Bowl {
 public:
  Walled() : Bowl({0.0, 0.0}, {3.0, 3.0}) {}
  Evaluation evaluate(const Vector& x) const override {
    Evaluation e = Bowl::evaluate(x);
    if (x[0] < 0.5) {
      e.feasible = false;
      e.reason = "behind the wall";
      e.violation = 0.5 - x[0];
      e.objectives = {std::nan(""), std::nan("")};
    }
    return e;
  }
};

TEST(NloptLocal, InfeasiblePointsArePenalisedAndNeverBest) {
  const Walled problem;
  const NloptLocal opt(with("LN_NELDERMEAD"));
  const Population pop = test::drive(opt, problem, 10, 1, 1);
  const Individual& best = top(opt, problem, pop);
  EXPECT_TRUE(best.eval.feasible);
  EXPECT_GE(best.x[0], 0.5);
  EXPECT_LT(best.eval.objectives[0], 0.25 + 1e-3);  // near (0.5, 0)
  EXPECT_EQ(NloptLocal().scalarise(problem, problem.evaluate({0.0, 0.0})), 1e10 + 0.5);
}

TEST(NloptLocal, SameSeedSamePopulationWithOneOrTwoThreads) {
  const test::Bowl problem({1.0, -2.0, 0.5}, {4.0, 3.0, -4.0});
  NloptOptions o = with("LN_SBPLX");
  o.evaluations_per_generation = 20;
  const Population a = test::drive(NloptLocal(o), problem, 5, 1, 1);
  const Population b = test::drive(NloptLocal(o), problem, 5, 2, 1);
  EXPECT_TRUE(test::identical(a, b));
}

TEST(NloptLocal, OptionErrorsNameTheProblem) {
  std::string why;
  NloptOptions o = with("LN_FOO");
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why,
            "nlopt: unknown algorithm 'LN_FOO'; valid: LN_BOBYQA, LN_COBYLA, LN_NELDERMEAD, "
            "LN_SBPLX");
  o = with("LN_COBYLA");
  o.evaluations_per_generation = 0;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_EQ(why, "nlopt:LN_COBYLA: evaluations_per_generation must be >= 1, got 0");
  o = with("LN_SBPLX");
  o.scalarisation = Scalarisation::weighted_sum;
  EXPECT_FALSE(o.valid(&why));
  EXPECT_THAT(why, HasSubstr("weighted_sum needs one weight per objective"));
  EXPECT_THROW(NloptLocal{o}, InputError);

  Evaluator ev(1);
  Rng rng(1);
  o.weights = {1, 2, 3};
  try {
    NloptLocal(o).initialise(test::Bowl({0}, {0}), {}, ev, rng);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "nlopt:LN_SBPLX: 3 weight(s) given; 'bowl' has 2 objective(s)");
  }
  NloptOptions far = with("LN_SBPLX");
  far.objective = 4;
  try {
    NloptLocal(far).initialise(test::Bowl({0}, {0}), {}, ev, rng);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "nlopt:LN_SBPLX: objective index 4 out of range; 'bowl' has 2 objective(s)");
  }
  try {
    NloptLocal().initialise(test::Bowl({0, 0}, {1, 1}, {true, true}), {}, ev, rng);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "nlopt:LN_BOBYQA: 'bowl' has no continuous gene with lower < upper to refine");
  }
}

}  // namespace
}  // namespace gaitlab
