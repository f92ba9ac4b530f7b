#include "core/pareto.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.hpp"

namespace gaitlab {
namespace {

using ::testing::ElementsAre;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Dominates, StrictInOneNoWorseInAll) {
  EXPECT_TRUE(dominates({1, 2}, {1, 3}));
  EXPECT_TRUE(dominates({0, 0, 0}, {1, 1, 1}));
  EXPECT_FALSE(dominates({1, 3}, {1, 2}));
  EXPECT_FALSE(dominates({1, 2}, {1, 2}));  // equal points: neither
  EXPECT_FALSE(dominates({1, 3}, {2, 2}));  // trade-off: neither
  EXPECT_FALSE(dominates({2, 2}, {1, 3}));
}

TEST(ConstraintDominates, Deb2002Rules) {
  const Fitness feasible_bad{{10, 10}, true, 0.0};
  const Fitness feasible_good{{1, 1}, true, 0.0};
  const Fitness infeasible_small{{0, 0}, false, 0.5};
  const Fitness infeasible_large{{-5, -5}, false, 2.0};
  const Fitness infeasible_small_twin{{-9, 9}, false, 0.5};
  // Feasible beats infeasible whatever the objectives.
  EXPECT_TRUE(constraint_dominates(feasible_bad, infeasible_small));
  EXPECT_FALSE(constraint_dominates(infeasible_small, feasible_bad));
  // Among infeasible, the smaller violation wins; objectives are ignored.
  EXPECT_TRUE(constraint_dominates(infeasible_small, infeasible_large));
  EXPECT_FALSE(constraint_dominates(infeasible_large, infeasible_small));
  EXPECT_FALSE(constraint_dominates(infeasible_small, infeasible_small_twin));
  EXPECT_FALSE(constraint_dominates(infeasible_small_twin, infeasible_small));
  // Among feasible, Pareto dominance.
  EXPECT_TRUE(constraint_dominates(feasible_good, feasible_bad));
  EXPECT_FALSE(constraint_dominates(feasible_bad, feasible_good));
}

TEST(NonDominatedSort, HandComputedWithDuplicates) {
  const std::vector<Vector> p = {{1, 5}, {2, 3}, {3, 1}, {2, 4}, {4, 4}, {2, 3}, {5, 5}};
  // 1 and 5 are duplicates: they share front 0. 3 is dominated by 1 and 5 only; 4 by 1,2,3,5;
  // 6 by everything.
  const std::vector<Front> fronts = non_dominated_sort(p);
  ASSERT_EQ(fronts.size(), 4u);
  EXPECT_THAT(fronts[0], ElementsAre(0, 1, 2, 5));
  EXPECT_THAT(fronts[1], ElementsAre(3));
  EXPECT_THAT(fronts[2], ElementsAre(4));
  EXPECT_THAT(fronts[3], ElementsAre(6));
  EXPECT_THAT(front_ranks(fronts, p.size()), ElementsAre(0, 0, 0, 1, 2, 0, 3));
}

TEST(NonDominatedSort, AllIdenticalIsOneFront) {
  const std::vector<Vector> p(5, Vector{3, 3, 3});
  const std::vector<Front> fronts = non_dominated_sort(p);
  ASSERT_EQ(fronts.size(), 1u);
  EXPECT_THAT(fronts[0], ElementsAre(0, 1, 2, 3, 4));
}

TEST(NonDominatedSort, EmptyInput) {
  EXPECT_TRUE(non_dominated_sort(std::vector<Vector>{}).empty());
}

TEST(NonDominatedSort, ConstraintDominationOrdersInfeasibleByViolation) {
  const std::vector<Fitness> p = {
      {{5, 5}, true, 0.0},   // 0: feasible, dominated by 3
      {{0, 0}, false, 1.0},  // 1: infeasible, best objectives but violation 1
      {{0, 0}, false, 0.2},  // 2: infeasible, smaller violation
      {{1, 1}, true, 0.0},   // 3: feasible, non-dominated
      {{9, 0}, false, 0.2},  // 4: same violation as 2: same front
  };
  const std::vector<Front> fronts = non_dominated_sort(p);
  ASSERT_EQ(fronts.size(), 4u);
  EXPECT_THAT(fronts[0], ElementsAre(3));
  EXPECT_THAT(fronts[1], ElementsAre(0));
  EXPECT_THAT(fronts[2], ElementsAre(2, 4));
  EXPECT_THAT(fronts[3], ElementsAre(1));
}

// Reference: peel the non-dominated set by the definition, O(N^3).
std::vector<std::size_t> naive_ranks(const std::vector<Vector>& p) {
  std::vector<std::size_t> rank(p.size(), SIZE_MAX);
  std::size_t assigned = 0;
  for (std::size_t r = 0; assigned < p.size(); ++r) {
    std::vector<std::size_t> now;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (rank[i] != SIZE_MAX) continue;
      bool dominated = false;
      for (std::size_t j = 0; j < p.size() && !dominated; ++j)
        dominated = rank[j] == SIZE_MAX && dominates(p[j], p[i]);
      if (!dominated) now.push_back(i);
    }
    for (std::size_t i : now) rank[i] = r;
    assigned += now.size();
  }
  return rank;
}

TEST(NonDominatedSort, MatchesDefinitionOnRandomGridPoints) {
  Rng rng(7);
  for (std::size_t m : {2u, 3u, 4u}) {
    std::vector<Vector> p(120, Vector(m));
    for (Vector& v : p)
      for (double& x : v) x = static_cast<double>(rng.below(6));  // many ties and duplicates
    const std::vector<Front> fronts = non_dominated_sort(p);
    EXPECT_EQ(front_ranks(fronts, p.size()), naive_ranks(p)) << "M = " << m;
    std::size_t total = 0;
    for (const Front& f : fronts) {
      EXPECT_TRUE(std::is_sorted(f.begin(), f.end()));
      total += f.size();
    }
    EXPECT_EQ(total, p.size());
  }
}

// The two-objective sweep against the definition under constraint-domination: grid values (ties,
// duplicates, -0.0 beside 0.0, infinities), infeasible points with tied violations, every size.
TEST(NonDominatedSort, TwoObjectiveSweepMatchesTheDefinitionWithConstraints) {
  Rng rng(21);
  const double values[] = {-0.0, 0.0, 1, 2, 3, kInf};
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t n = rng.below(40);
    std::vector<Fitness> p(n);
    for (Fitness& q : p) {
      q.f = {values[rng.below(6)], values[rng.below(6)]};
      q.feasible = rng.below(4) != 0;
      q.violation = q.feasible ? 0.0 : static_cast<double>(rng.below(3)) * 0.5;
    }
    std::vector<std::size_t> naive(n, SIZE_MAX);
    std::size_t assigned = 0;
    for (std::size_t r = 0; assigned < n; ++r) {
      std::vector<std::size_t> now;
      for (std::size_t i = 0; i < n; ++i) {
        if (naive[i] != SIZE_MAX) continue;
        bool dominated = false;
        for (std::size_t j = 0; j < n && !dominated; ++j)
          dominated = naive[j] == SIZE_MAX && constraint_dominates(p[j], p[i]);
        if (!dominated) now.push_back(i);
      }
      for (std::size_t i : now) naive[i] = r;
      assigned += now.size();
    }
    const std::vector<Front> fronts = non_dominated_sort(p);
    EXPECT_EQ(front_ranks(fronts, n), naive) << "trial " << trial;
    std::size_t total = 0;
    for (const Front& f : fronts) {
      EXPECT_FALSE(f.empty());
      EXPECT_TRUE(std::is_sorted(f.begin(), f.end()));
      total += f.size();
    }
    EXPECT_EQ(total, n);
    std::vector<Vector> plain;
    for (const Fitness& q : p) plain.push_back(q.f);
    EXPECT_EQ(front_ranks(non_dominated_sort(plain), n), naive_ranks(plain)) << "trial " << trial;
  }
}

TEST(NonDominatedSort, TwoObjectiveSweepOnContinuousPointsMatchesTheDefinition) {
  Rng rng(22);
  std::vector<Vector> p(400, Vector(2));
  for (Vector& v : p) {
    v[0] = rng.uniform();
    v[1] = 1 - v[0] + 0.3 * rng.uniform();  // many fronts, few ties
  }
  EXPECT_EQ(front_ranks(non_dominated_sort(p), p.size()), naive_ranks(p));
}

TEST(CrowdingDistance, HandComputedWithDuplicateTies) {
  // a=(0,4) b=(1,2) c=(1,2) d=(3,1) e=(4,0); ranges 4 and 4.
  // f0 order a,b,c,d,e (b before c by index): b (1-0)/4, c (3-1)/4, d (4-1)/4.
  // f1 order e,d,b,c,a: d (2-0)/4, b (2-1)/4, c (4-2)/4.
  const std::vector<Vector> p = {{0, 4}, {1, 2}, {1, 2}, {3, 1}, {4, 0}};
  const std::vector<double> d = crowding_distance(p, {0, 1, 2, 3, 4});
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], 0.25 + 0.25);
  EXPECT_DOUBLE_EQ(d[2], 0.5 + 0.5);
  EXPECT_DOUBLE_EQ(d[3], 0.75 + 0.5);
  EXPECT_EQ(d[4], kInf);
}

TEST(CrowdingDistance, ZeroRangeObjectiveIsSkipped) {
  const std::vector<Vector> p = {{0, 7}, {1, 7}, {3, 7}, {6, 7}};
  const std::vector<double> d = crowding_distance(p, {0, 1, 2, 3});
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(d[2], 5.0 / 6.0);
  EXPECT_EQ(d[3], kInf);
  for (double v : d) EXPECT_FALSE(std::isnan(v));
}

TEST(CrowdingDistance, IdenticalPointsGetZeroNotNaN) {
  const std::vector<Vector> p(4, Vector{2, 2});
  EXPECT_THAT(crowding_distance(p, {0, 1, 2, 3}), ElementsAre(0.0, 0.0, 0.0, 0.0));
}

TEST(CrowdingDistance, SmallFrontsAreAllInfinite) {
  const std::vector<Vector> p = {{0, 1}, {1, 0}};
  EXPECT_THAT(crowding_distance(p, {0, 1}), ElementsAre(kInf, kInf));
  EXPECT_THAT(crowding_distance(p, {1}), ElementsAre(kInf));
  EXPECT_TRUE(crowding_distance(p, {}).empty());
}

TEST(CrowdingDistance, SubsetFrontUsesOnlyItsOwnPoints) {
  // Front {1, 2, 4} of a larger set: point 3 lies between them but is not in the front.
  const std::vector<Vector> p = {{9, 9}, {0, 2}, {1, 1}, {1.5, 0.5}, {2, 0}};
  const std::vector<double> d = crowding_distance(p, {1, 2, 4});
  EXPECT_EQ(d[0], kInf);
  EXPECT_DOUBLE_EQ(d[1], (2.0 - 0.0) / 2.0 + (2.0 - 0.0) / 2.0);
  EXPECT_EQ(d[2], kInf);
}

TEST(CrowdingDistances, ComputedOnEveryFront) {
  // Front 0: {0}; front 1: {1, 2, 3} whose middle point has distance 2 (not left at 0).
  const std::vector<Vector> p = {{0, 0}, {1, 3}, {2, 2}, {3, 1}};
  const std::vector<Front> fronts = non_dominated_sort(p);
  ASSERT_EQ(fronts.size(), 2u);
  EXPECT_THAT(crowding_distances(p, fronts), ElementsAre(kInf, kInf, 2.0, kInf));
}

TEST(CrowdingDistance, InfiniteValuesDoNotProduceNaN) {
  const std::vector<Vector> p = {{0, kInf}, {1, 1}, {2, 0}, {3, -1}};
  const std::vector<double> d = crowding_distance(p, {0, 1, 2, 3});
  // Objective 1 holds an infinity and is skipped; objective 0 alone decides.
  EXPECT_THAT(d, ElementsAre(kInf, 2.0 / 3.0, 2.0 / 3.0, kInf));
}

Individual make(Vector x, Vector f, bool feasible = true, double violation = 0.0) {
  Individual ind;
  ind.x = std::move(x);
  ind.eval.objectives = std::move(f);
  ind.eval.feasible = feasible;
  ind.eval.violation = violation;
  return ind;
}

TEST(FitnessOf, NegatesMaximisedAndMapsNaNToWorst) {
  const std::vector<ObjectiveInfo> info = {{"cost", Sense::minimise, "J"},
                                           {"speed", Sense::maximise, "m/s"}};
  const Population pop = {make({0}, {1.0, 2.0}), make({1}, {std::nan(""), 3.0}, false, 0.5)};
  const std::vector<Fitness> fit = fitness_of(pop, info);
  EXPECT_THAT(fit[0].f, ElementsAre(1.0, -2.0));
  EXPECT_TRUE(fit[0].feasible);
  EXPECT_THAT(fit[1].f, ElementsAre(kInf, -3.0));
  EXPECT_FALSE(fit[1].feasible);
  EXPECT_EQ(fit[1].violation, 0.5);
}

TEST(NonDominatedFeasible, ExcludesInfeasibleKeepsDuplicatesInOrder) {
  const std::vector<ObjectiveInfo> info = {{"cost", Sense::minimise, "J"},
                                           {"speed", Sense::maximise, "m/s"}};
  const Population pop = {
      make({0}, {1.0, 1.0}),               // dominated by 2 (cost 1 vs 0.5, speed 1 vs 2)
      make({1}, {-100, 100}, false, 0.1),  // infeasible: excluded although "best"
      make({2}, {0.5, 2.0}),               // non-dominated
      make({3}, {2.0, 5.0}),               // non-dominated (faster, costlier)
      make({4}, {0.5, 2.0}),               // duplicate of 2: kept
  };
  const Population nd = non_dominated_feasible(pop, info);
  ASSERT_EQ(nd.size(), 3u);
  EXPECT_EQ(nd[0].x[0], 2);
  EXPECT_EQ(nd[1].x[0], 3);
  EXPECT_EQ(nd[2].x[0], 4);
  EXPECT_TRUE(non_dominated_feasible({make({1}, {0, 0}, false, 1)}, info).empty());
}

}  // namespace
}  // namespace gaitlab
