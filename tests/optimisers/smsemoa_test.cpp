// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/smsemoa.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "analysis/hypervolume.hpp"
#include "benchmarks/problems.hpp"
#include "core/error.hpp"
#include "driver/run.hpp"
#include "optimisers/nsga2.hpp"
#include "test_problems.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab {
namespace {

TEST(SmsEmoa, ContributionsByHandIn2D) {
  // (1,3) (2,2) (3,1) against (4,4): each owns a unit square; a dominated (3,3) owns nothing.
  Rng rng(1);
  const auto c = hypervolume_contributions({{1, 3}, {2, 2}, {3, 1}, {3, 3}}, {4, 4}, 100, rng);
  EXPECT_EQ(c, (std::vector<double>{1, 1, 1, 0}));
  // Ends reach the reference: (1,2) (3,1) against (5,5): (3-1)(5-2) = 6 and (5-3)(2-1) = 2.
  EXPECT_EQ(hypervolume_contributions({{3, 1}, {1, 2}}, {5, 5}, 100, rng),
            (std::vector<double>{2, 6}));
  // Duplicates own nothing exclusively.
  EXPECT_EQ(hypervolume_contributions({{1, 1}, {1, 1}}, {2, 2}, 100, rng),
            (std::vector<double>{0, 0}));
}

TEST(SmsEmoa, ContributionsAgreeWithHypervolumeDifferences) {
  // 2 to 4 objectives exactly; 5 by Monte Carlo within its sampling error.
  Rng rng(7);
  for (std::size_t m : {2u, 3u, 4u, 5u}) {
    std::vector<Vector> pts;
    for (int i = 0; i < 12; ++i) {
      Vector p(m);
      double r = 0;
      for (double& v : p) v = rng.uniform(0.05, 1.0), r += v * v;
      for (double& v : p) v /= std::sqrt(r);  // on the unit sphere: mutually non-dominated
      pts.push_back(p);
    }
    const Vector ref(m, 1.2);
    const double all = hypervolume(pts, ref);
    Rng sampler(3);
    const auto c = hypervolume_contributions(pts, ref, 400000, sampler);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      auto others = pts;
      others.erase(others.begin() + long(i));
      const double exact = all - hypervolume(others, ref);
      if (m <= kExactObjectives)
        EXPECT_NEAR(c[i], exact, 1e-12) << "m " << m << " point " << i;
      else
        EXPECT_NEAR(c[i], exact, 4 * std::sqrt(exact * 0.6 / 400000) + 1e-4) << "point " << i;
    }
  }
}

// 3 objectives, one front or not (smsemoa_worst skips the sort for one front): the least
// contributor goes from one front; a dominated child goes; a member a child dominates goes; of
// two copies (both 0) the higher index goes.
TEST(SmsEmoa, RemovesTheWorstIn3DWithAndWithoutOneFront) {
  auto fit = [](std::vector<Vector> v) {
    std::vector<Fitness> f;
    for (auto& p : v) f.push_back({p, true, 0.0});
    return f;
  };
  Rng rng(1);
  const std::vector<Vector> front = {
      {0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0.5, 0.5, 0}, {0.45, 0.5, 0.05}};
  // (0.5, 0.5, 0) owns 0.5 x 0.5 x 0.05 below (0.45, 0.5, 0.05), which owns 0.05 x 0.5 x 0.95.
  EXPECT_EQ(smsemoa_worst(fit(front), 100, rng), 3u);
  auto with = [&](Vector child) {
    auto v = front;
    v.insert(v.begin() + 2, child);
    return fit(v);
  };
  EXPECT_EQ(smsemoa_worst(with({0.6, 0.6, 0.1}), 100, rng), 2u);    // dominated by (0.5, 0.5, 0)
  EXPECT_EQ(smsemoa_worst(with({0.4, 0.45, 0.05}), 100, rng), 5u);  // dominates (0.45, 0.5, 0.05)
  EXPECT_EQ(smsemoa_worst(with({0.5, 0.5, 0}), 100, rng), 4u);      // the higher copy
}

// A contribution far below the front volume's rounding: (0.5, 0.5, z) owns 0.5 x 0.5 x (1 - z)
// under the three unit corners, about 2.5e-16 of a volume of 7. HV(front) - HV(front without
// it), the 3-objective method before 2026-12-16, can only give 0 or a multiple of 8.9e-16 there
// (the spacing of doubles near 7; here 0), so it tied such a member with a copy.
TEST(SmsEmoa, ContributionsBelowTheFrontVolumesRoundingAreKept) {
  const double z = 1 - 1e-15;
  Rng rng(1);
  const auto c = hypervolume_contributions({{0, 0, 1}, {0, 1, 0}, {1, 0, 0}, {0.5, 0.5, z}},
                                           {2, 2, 2}, 100, rng);
  EXPECT_GT(c[3], 0.0);
  EXPECT_NEAR(c[3], 0.25 * (1 - z), 1e-30);
}

TEST(SmsEmoa, RemovesTheWorstFrontsLeastContributor) {
  // A dominated point is the only member of the worst front: it goes.
  auto fit = [](std::vector<Vector> v) {
    std::vector<Fitness> f;
    for (auto& p : v) f.push_back({p, true, 0.0});
    return f;
  };
  Rng rng(1);
  EXPECT_EQ(smsemoa_worst(fit({{0, 1}, {1, 0}, {2, 2}}), 100, rng), 2u);
  // One front: (0.45, 0.55) crowds (0.5, 0.5) and owns the least; the ends are safe.
  EXPECT_EQ(smsemoa_worst(fit({{0, 1}, {0.5, 0.5}, {1, 0}, {0.45, 0.55}}), 100, rng), 3u);
  // Infeasible members lose first, the larger violation before the smaller.
  std::vector<Fitness> f = fit({{0, 1}, {1, 0}, {0.5, 0.5}});
  f[0].feasible = false, f[0].violation = 1;
  f[2].feasible = false, f[2].violation = 3;
  EXPECT_EQ(smsemoa_worst(f, 100, rng), 2u);
}

TEST(SmsEmoa, Zdt1ConvergesWithAHypervolumeAtLeastNsga2s) {
  // The same 20,100 evaluations: SMS-EMOA's front should cover at least NSGA-II's hypervolume.
  const test::Zdt1 zdt1(10);
  const Population s = test::drive(SmsEmoa(), zdt1, 200, 1, 3);
  const Population n = test::drive(Nsga2(), zdt1, 200, 1, 3);
  auto hv = [](const Population& p) {
    std::vector<Vector> f;
    for (auto& i : p) f.push_back(i.eval.objectives);
    return hypervolume(f, {1.1, 1.1});
  };
  double worst = 0;
  for (const Individual& ind : s)
    worst = std::max(worst, ind.eval.objectives[1] - (1 - std::sqrt(ind.eval.objectives[0])));
  std::cout << "[ info ] ZDT1 (n = 10, 200 generations): SMS-EMOA hypervolume " << hv(s)
            << ", worst f2 above the front " << worst << "; NSGA-II " << hv(n)
            << " (the true front: 0.8767)\n";
  EXPECT_LT(worst, 0.02);
  EXPECT_GE(hv(s), hv(n));
}

TEST(SmsEmoa, OffspringBatchesThreadsAndResume) {
  const test::Mixed problem;
  SmsEmoaOptions o;
  o.population = 20;
  o.offspring = 4;
  const Population a = test::drive(SmsEmoa(o), problem, 10, 1, 5);
  const Population b = test::drive(SmsEmoa(o), problem, 10, 2, 5);
  EXPECT_TRUE(test::identical(a, b));
  EXPECT_FALSE(test::identical(a, test::drive(SmsEmoa(o), problem, 10, 2, 6)));

  SmsEmoaOptions q;
  q.population = 30;
  test::expect_resume_byte_identical(SmsEmoa(q), *make_benchmark("dtlz2", 3), 3, 6, 4);
}

TEST(SmsEmoa, BudgetIsMetExactlyAndOptionsAreChecked) {
  const test::Zdt1 zdt1(10);
  Evaluator ev(1);
  ev.set_limit(137);
  Rng rng(1);
  const SmsEmoa s;
  Population pop = s.initialise(zdt1, {}, ev, rng);
  pop = s.evolve(zdt1, pop, ev, rng);
  EXPECT_EQ(ev.count(), 137u);
  EXPECT_EQ(pop.size(), 100u);
  SmsEmoaOptions o;
  o.offspring = 0;
  EXPECT_THROW(SmsEmoa{o}, InputError);
  o = {};
  o.population = 1;
  EXPECT_THROW(SmsEmoa{o}, InputError);
  o = {};
  o.samples = 10;
  EXPECT_THROW(SmsEmoa{o}, InputError);
}

}  // namespace
}  // namespace gaitlab
