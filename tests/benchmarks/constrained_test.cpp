#include "benchmarks/constrained.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "analysis/indicators.hpp"
#include "core/constrained_problem.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/pareto.hpp"
#include "core/rng.hpp"
#include "optimisers/nsga2.hpp"

namespace gaitlab {
namespace {

// Deb's violation on this house's scale (core/constrained_problem.hpp): each broken g_j > 0
// adds g_j / (g_j + 1) (bound 0, scale 1).
double house_violation(const Vector& g) {
  double v = 0;
  for (double x : g)
    if (x > 0) v += x / (x + 1);
  return v;
}

TEST(Constrained, NamesConstraintsAndErrors) {
  for (const std::string name : {"c1-dtlz1", "c2-dtlz2", "bnh", "osy"}) {
    auto p = make_benchmark(name);
    EXPECT_EQ(p->name(), name);
    const auto c = p->constraints();
    ASSERT_EQ(c.size(), p->metric_names().size());
    for (std::size_t j = 0; j < c.size(); ++j) {
      EXPECT_EQ(c[j].name, p->metric_names()[j]);
      EXPECT_EQ(c[j].name.front(), 'g');
      EXPECT_TRUE(c[j].on_metric);
      EXPECT_EQ(c[j].index, j);
      EXPECT_TRUE(c[j].upper);
      EXPECT_EQ(c[j].bound, 0.0);
    }
  }
  EXPECT_EQ(make_benchmark("C1-DTLZ1")->dimension(), 7u);  // DTLZ1's M + 4
  EXPECT_EQ(make_benchmark("c2-dtlz2", 5)->dimension(), 14u);
  EXPECT_EQ(make_benchmark("osy")->constraints().size(), 6u);
  EXPECT_EQ(make_benchmark("bnh")->constraints().size(), 2u);
  EXPECT_THROW(make_benchmark("bnh", 3), InputError);
  EXPECT_THROW(make_benchmark("osy")->evaluate(Vector(5, 1.0)), InputError);
  EXPECT_THROW(make_benchmark("c2-dtlz2")->evaluate(Vector(11, 0.5)), InputError);
  EXPECT_THROW(make_benchmark("c2-dtlz2", 1), InputError);
  EXPECT_THROW(make_benchmark("osy", 0, 4), InputError);  // k is WFG's
}

TEST(Constrained, BnhHandWorked) {
  auto p = make_benchmark("bnh");
  // x = (0, 0): f = (0, 50); g1 = ((0 - 5)^2 + 0 - 25) / 25 = 0 (active, met), g2 = -((0 - 8)^2 +
  // 3^2 - 7.7) / 7.7 = -65.3 / 7.7.
  Evaluation e = p->evaluate({0, 0});
  EXPECT_THAT(e.objectives, ::testing::ElementsAre(0.0, 50.0));
  EXPECT_DOUBLE_EQ(e.metrics[0], 0.0);
  EXPECT_DOUBLE_EQ(e.metrics[1], -65.3 / 7.7);
  EXPECT_TRUE(e.feasible);
  EXPECT_EQ(e.violation, 0.0);
  // x = (0, 3): f = (36, 29); g1 = (25 + 9 - 25) / 25 = 0.36 broken: violation 0.36 / 1.36.
  e = p->evaluate({0, 3});
  EXPECT_THAT(e.objectives, ::testing::ElementsAre(36.0, 29.0));
  EXPECT_DOUBLE_EQ(e.metrics[0], 0.36);
  EXPECT_FALSE(e.feasible);
  EXPECT_DOUBLE_EQ(e.violation, 0.36 / 1.36);
  EXPECT_THAT(e.reason, ::testing::HasSubstr("breaks g1<=0"));
  // The ends of the Pareto set: (0, 0) -> (0, 50) and (5, 3) -> (136, 4); (3, 3) joins its two
  // pieces at (72, 8).
  EXPECT_THAT(p->evaluate({5, 3}).objectives, ::testing::ElementsAre(136.0, 4.0));
  const auto front = p->true_front(137);
  EXPECT_EQ(front.size(), 137u);
  EXPECT_THAT(front.front(), ::testing::ElementsAre(0.0, 50.0));
  EXPECT_NEAR(front.back()[0], 136.0, 1e-12);
  EXPECT_NEAR(front.back()[1], 4.0, 1e-12);
  EXPECT_NEAR(front[72][0], 72.0, 1e-12);  // f1 spaced by 1
  EXPECT_NEAR(front[72][1], 8.0, 1e-12);
}

TEST(Constrained, OsyHandWorked) {
  auto p = make_benchmark("osy");
  // x = (5, 1, 1, 0, 1, 0), the B/C corner of Deb's regions: f1 = -(25*9 + 1 + 0 + 16 + 0) =
  // -242, f2 = 25 + 1 + 1 + 0 + 1 + 0 = 28. g = (-(5+1-2)/2, -(6-6)/6, -(2-1+5)/2, -(2-5+3)/2,
  // -(4-4-0)/4, -(4+0-4)/4) = (-2, 0, -3, 0, 0, 0): four constraints active, all met.
  Evaluation e = p->evaluate({5, 1, 1, 0, 1, 0});
  EXPECT_THAT(e.objectives, ::testing::ElementsAre(-242.0, 28.0));
  EXPECT_THAT(e.metrics, ::testing::ElementsAre(-2.0, 0.0, -3.0, 0.0, 0.0, 0.0));
  EXPECT_TRUE(e.feasible);
  // x = (0, 0, 1, 0, 1, 0): g1 = -(0 + 0 - 2) / 2 = 1 broken (the others: g4 = -1, g6 = 0 ...).
  e = p->evaluate({0, 0, 1, 0, 1, 0});
  EXPECT_DOUBLE_EQ(e.metrics[0], 1.0);
  EXPECT_FALSE(e.feasible);
  EXPECT_DOUBLE_EQ(e.violation, house_violation(e.metrics));
  EXPECT_DOUBLE_EQ(e.violation, 0.5);
  // Two broken constraints sum: x = (0, 10, 5, 6, 1, 0): g2 = -(6 - 10)/6 = 2/3, g3 = -(2 - 10)/2
  // = 4, g5 = -(4 - 4 - 6)/4 = 1.5, g1 met (-4).
  e = p->evaluate({0, 10, 5, 6, 1, 0});
  EXPECT_NEAR(e.metrics[1], 2.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(e.metrics[2], 4.0);
  EXPECT_DOUBLE_EQ(e.metrics[4], 1.5);
  EXPECT_NEAR(e.violation, (2.0 / 3.0) / (5.0 / 3.0) + 4.0 / 5.0 + 1.5 / 2.5, 1e-15);
  // The front runs from (-274, 76) (x3 = x5 = 5 at x1 = 5) to (-42, 4) (x1 = 1, x2 = 1).
  const auto front = p->true_front(500);
  EXPECT_GE(front.size(), 450u);
  EXPECT_EQ(nondominated(front).size(), front.size());
  EXPECT_THAT(front.front(), ::testing::ElementsAre(-274.0, 76.0));
  EXPECT_THAT(front.back(), ::testing::ElementsAre(-42.0, 4.0));
}

TEST(Constrained, CDtlzHandWorked) {
  // C1-DTLZ1, M = 3, x = 0.5 everywhere: g_DTLZ = 100 (5 + 5 (0 - cos 0)) = 0, so f = 0.5 (0.25,
  // 0.25, 0.5) = (0.125, 0.125, 0.25) on the plane; g = 0.25/0.6 + 0.125/0.5 + 0.125/0.5 - 1.
  auto c1 = make_benchmark("c1-dtlz1", 3);
  Evaluation e = c1->evaluate(Vector(7, 0.5));
  EXPECT_THAT(e.objectives, ::testing::ElementsAre(0.125, 0.125, 0.25));
  EXPECT_NEAR(e.metrics[0], 0.25 / 0.6 + 0.5 - 1, 1e-15);
  EXPECT_TRUE(e.feasible);
  // x_M = 0: g_DTLZ = 100 (5 + 5 (0.25 - cos(-10 pi))) = 125: far above the plane, infeasible.
  Vector far(7, 0.5);
  for (std::size_t i = 2; i < 7; ++i) far[i] = 0.0;
  e = c1->evaluate(far);
  const double g = 126 * 0.25 / 0.6 + 126 * 0.125 / 0.5 * 2 - 1;
  EXPECT_NEAR(e.metrics[0], g, 1e-9);
  EXPECT_FALSE(e.feasible);
  EXPECT_NEAR(e.violation, g / (g + 1), 1e-12);
  // C2-DTLZ2, M = 3, r = 0.4: the corner f = (1, 0, 0) (x = 0, x_M = 0.5) is in its cap,
  // min_i [(f_i - 1)^2 + sum_{j != i} f_j^2 - r^2] = -0.16; the mid-edge (1/sqrt 2, 1/sqrt 2, 0)
  // (x = (0, 0.5), theta_1 = pi/4) is in neither a cap nor the centre: min(1 - sqrt 2 + 1 - 0.16,
  // 2 (1/sqrt 2 - 1/sqrt 3)^2 + 1/3 - 0.16) > 0.
  auto c2 = make_benchmark("c2-dtlz2", 3);
  Vector corner(12, 0.5);
  corner[0] = corner[1] = 0.0;
  e = c2->evaluate(corner);
  EXPECT_NEAR(e.metrics[0], -0.16, 1e-15);
  EXPECT_TRUE(e.feasible);
  Vector edge(12, 0.5);
  edge[0] = 0.0;
  e = c2->evaluate(edge);
  const double s2 = 1 / std::sqrt(2.0), s3 = 1 / std::sqrt(3.0);
  const double want =
      std::min(2 - std::sqrt(2.0) - 0.16, 2 * (s2 - s3) * (s2 - s3) + 1.0 / 3 - 0.16);
  EXPECT_NEAR(e.metrics[0], want, 1e-12);
  EXPECT_FALSE(e.feasible);
  // The centre point (1, 1, 1)/sqrt 3 is feasible, its centre term -0.16.
  Vector centre(12, 0.5);
  centre[0] = std::atan(1 / std::sqrt(2.0)) * 2 / std::numbers::pi;  // sin(theta_0) = 1/sqrt 3
  EXPECT_NEAR(c2->evaluate(centre).metrics[0], -0.16, 1e-12);
}

// Every true-front point is feasible and lies where the base front is, and random feasible
// points never dominate one: the fronts are the constrained problems' true fronts.
TEST(Constrained, TrueFrontsAreFeasibleAndUnbeaten) {
  Rng rng(5);
  for (const std::string name : {"c1-dtlz1", "c2-dtlz2", "bnh", "osy"}) {
    for (std::size_t m : {2u, 3u}) {
      if ((name == "bnh" || name == "osy") && m == 3) continue;
      auto p = make_benchmark(name, m);
      const auto front = p->true_front(200);
      ASSERT_GE(front.size(), 50u) << name;
      ASSERT_LE(front.size(), 200u) << name;
      if (name == "c2-dtlz2")
        for (auto& f : front) {
          double s = 0;
          for (double v : f) s += v * v;
          EXPECT_NEAR(s, 1.0, 1e-12);
        }
      if (name == "c1-dtlz1")
        for (auto& f : front) {
          double s = 0;
          for (double v : f) s += v;
          EXPECT_NEAR(s, 0.5, 1e-12);
        }
      const auto lo = p->lower(), hi = p->upper();
      std::size_t feasible = 0;
      for (int trial = 0; trial < 20000; ++trial) {
        Vector x(p->dimension());
        for (std::size_t i = 0; i < x.size(); ++i) x[i] = rng.uniform(lo[i], hi[i]);
        // C1-DTLZ1's constraint admits only points near the plane: every other trial draws
        // the distance variables near their optimum 0.5.
        if (name == "c1-dtlz1" && trial % 2)
          for (std::size_t i = m - 1; i < x.size(); ++i) x[i] = rng.uniform(0.4999, 0.5001);
        const Evaluation e = p->evaluate(x);
        if (!e.feasible) continue;
        ++feasible;
        for (auto& t : front) {
          Vector shifted = e.objectives;
          for (std::size_t i = 0; i < shifted.size(); ++i)
            shifted[i] += 1e-9 * (1 + std::abs(t[i]));
          ASSERT_FALSE(dominates(shifted, t)) << name << ": a feasible point beats the true front";
        }
      }
      EXPECT_GT(feasible, 0u) << name;
    }
  }
}

// Constraint-domination finds the known fronts: NSGA-II (Deb's settings, population 100) on
// C2-DTLZ2 (3 objectives) and OSY ends with only feasible points, close to the true front.
TEST(Constrained, Nsga2FindsTheConstrainedFronts) {
  struct Case {
    std::string name;
    std::size_t generations;
    double igd;  // bound on IGD to a 500-point true front
  };
  // Measured (seed 1): IGD 0.060 on C2-DTLZ2 (front radius 1), 0.98 on OSY (f1 spans 232).
  for (const Case& c : {Case{"c2-dtlz2", 200, 0.08}, Case{"osy", 300, 2.0}}) {
    auto p = make_benchmark(c.name, c.name == "osy" ? 2 : 3);
    Nsga2Options o;
    o.population = 100;
    const Nsga2 nsga2(o);
    Evaluator evaluator(2);
    Rng rng(1);
    Population pop = nsga2.initialise(*p, {}, evaluator, rng);
    for (std::size_t g = 0; g < c.generations; ++g) pop = nsga2.evolve(*p, pop, evaluator, rng);
    std::vector<Vector> found;
    for (const Individual& ind : pop) {
      EXPECT_TRUE(ind.eval.feasible) << c.name << ": " << ind.eval.reason;
      found.push_back(ind.eval.objectives);
    }
    const double d = igd(nondominated(found), p->true_front(500));
    std::cout << "[ info ] nsga2 on " << c.name << ", " << c.generations
              << " generations of 100: IGD " << d << "\n";
    EXPECT_LT(d, c.igd) << c.name;
  }
}

}  // namespace
}  // namespace gaitlab
