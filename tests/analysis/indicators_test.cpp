#include "analysis/indicators.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "benchmarks/problems.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaitlab {
namespace {
TEST(Hypervolume, Zdt1TrueFrontMatchesTheAnalyticValue) {
  // Whole front, reference (1.1, 1.1): 1.1^2 minus the non-dominated area under the curve,
  // int_0^1 (1 - sqrt x) dx = 1 - 2/3, so 1.21 - 1/3 = 0.876667.
  const double analytic = 1.21 - 1.0 / 3.0;
  auto zdt1 = make_benchmark("zdt1");
  EXPECT_NEAR(hypervolume(zdt1->true_front(2000), {1.1, 1.1}), analytic, 1e-3);
  EXPECT_LT(hypervolume(zdt1->true_front(2000), {1.1, 1.1}), analytic);  // a staircase under it
  // A perfect 100-point set: sum over the staircase steps x_i = i/99, each reaching to the next
  // point's f1 (the last to 1.1) at height 1.1 - f2(x_i).
  double steps = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = i / 99.0, next = i == 99 ? 1.1 : (i + 1) / 99.0;
    steps += (next - x) * (1.1 - (1.0 - std::sqrt(x)));
  }
  const double hv100 = hypervolume(zdt1->true_front(100), {1.1, 1.1});
  EXPECT_NEAR(hv100, steps, 1e-12);
  EXPECT_NEAR(hv100, 0.8714, 5e-5);
}

TEST(Hypervolume, Dtlz2LatticeApproachesTheOctantFromBelow) {
  // DTLZ2 (3 objectives) lattice: HV approaches 1.1^3 - pi/6 (the sphere's octant) from below.
  const double hv = hypervolume(make_benchmark("dtlz2")->true_front(5000), Vector(3, 1.1));
  EXPECT_LT(hv, 1.331 - std::numbers::pi / 6.0);
  EXPECT_GT(hv, 1.331 - std::numbers::pi / 6.0 - 0.02);
}

TEST(Hypervolume, ReferenceCheck) {
  const std::vector<Vector> s{{1, 3}, {2, 2}, {3, 1}};
  EXPECT_TRUE(reference_dominated(s, {4, 4}));
  EXPECT_FALSE(reference_dominated(s, {3, 4}));  // equal in f1 to the third point
  EXPECT_EQ(point_not_dominating(s, {3, 4}), 2u);
  EXPECT_EQ(point_not_dominating(s, {4, 2.5}), 0u);
  EXPECT_EQ(point_not_dominating(s, {4, 4}), std::nullopt);
  EXPECT_THROW(point_not_dominating(s, {4, 4, 4}), InputError);
  EXPECT_THROW(hypervolume(s, {4, 4, 4}), InputError);
}

TEST(DistanceIndicators, TinyHandCases) {
  const std::vector<Vector> truth{{0, 1}, {1, 0}};
  // One obtained point on the truth: IGD averages 0 and sqrt(2).
  EXPECT_NEAR(igd({{0, 1}}, truth), std::sqrt(2.0) / 2.0, 1e-15);
  // IGD+: d+((1,0), (0,1)) = sqrt(max(-1,0)^2 + max(1,0)^2) = 1, so (0 + 1) / 2.
  EXPECT_NEAR(igd_plus({{0, 1}}, truth), 0.5, 1e-15);
  EXPECT_EQ(gd({{0, 1}}, truth), 0.0);
  // Obtained (0,2) and (1,1): both at distance 1 from the truth. GD = sqrt(1 + 1) / 2.
  const std::vector<Vector> off{{0, 2}, {1, 1}};
  EXPECT_NEAR(gd(off, truth), std::sqrt(2.0) / 2.0, 1e-15);
  EXPECT_NEAR(convergence(off, truth), 1.0, 1e-15);
  // IGD: (0,1) -> (0,2) is 1, (1,0) -> (1,1) is 1. IGD+: (0,1): d+ to (0,2) is 1; (1,0): d+ to
  // (1,1) is 1, to (0,2) is 2. So 1.
  EXPECT_NEAR(igd(off, truth), 1.0, 1e-15);
  EXPECT_NEAR(igd_plus(off, truth), 1.0, 1e-15);
  // A point better than the truth: IGD+ ignores the improvement, IGD does not.
  EXPECT_EQ(igd_plus({{-1, -1}}, truth), 0.0);
  EXPECT_GT(igd({{-1, -1}}, truth), 0.0);
  EXPECT_TRUE(std::isinf(convergence({}, truth)));
  EXPECT_THROW(igd({{1, 2, 3}}, truth), InputError);
}

TEST(Spread, HandCases) {
  const std::vector<Vector> truth{{0, 1}, {0.5, 0.5}, {1, 0}};
  // Equal gaps and the extremes hit: 0.
  EXPECT_NEAR(spread({{0.5, 0.5}, {1, 0}, {0, 1}}, truth), 0.0, 1e-15);
  // Gaps sqrt2/4 and 3 sqrt2/4, mean sqrt2/2: (0 + 0 + sqrt2/2) / (0 + 0 + 2 sqrt2/2) = 0.5.
  EXPECT_NEAR(spread({{0, 1}, {0.25, 0.75}, {1, 0}}, truth), 0.5, 1e-15);
  // Extremes missed by 0.1 sqrt2 each, one gap 0.8 sqrt2: 0.2 sqrt2 / (0.2 + 0.8) sqrt2 = 0.2.
  EXPECT_NEAR(spread({{0.1, 0.9}, {0.9, 0.1}}, truth), 0.2, 1e-15);
  EXPECT_TRUE(std::isnan(spread({{0, 1}}, truth)));
  EXPECT_THROW(spread({{0, 1, 0}}, {{0, 1, 0}}), InputError);
}

TEST(Spread, ZeroOnAPerfectlyUniformFrontThroughTheExtremes) {
  // DTLZ1 with 2 objectives: the line f1 + f2 = 0.5; 11 lattice points are equally spaced and
  // include both ends of the 500-point truth.
  auto p = make_benchmark("dtlz1", 2);
  EXPECT_NEAR(spread(p->true_front(11), p->true_front(500)), 0.0, 1e-12);
  // Uniform in f1 is not uniform in arc length on ZDT1's curve: Delta is clearly above 0.
  auto z = make_benchmark("zdt1");
  EXPECT_GT(spread(z->true_front(100), z->true_front(500)), 0.1);
}

TEST(Normalisation, IdealAndNadirOfTheFront) {
  const auto n = normalisation_of({{1, 10}, {3, 4}, {2, 6}});
  EXPECT_EQ(n.ideal, (Vector{1, 4}));
  EXPECT_EQ(n.nadir, (Vector{3, 10}));
  EXPECT_EQ(n.apply(Vector{2, 7}), (Vector{0.5, 0.5}));
  const auto flat = normalisation_of({{1, 5}, {2, 5}});  // zero range: shift only
  EXPECT_EQ(flat.apply(Vector{2, 6}), (Vector{1, 1}));
}

// The default reference: nadir + 10% of the range; a zero range gets 10% of max(1, |nadir|).
TEST(Indicators, NadirReferenceAddsATenthOfTheRange) {
  const Vector r = nadir_reference({{1, 10, -5}, {3, 4, -5}, {2, 6, -5}});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0], 3 + 0.1 * 2);
  EXPECT_DOUBLE_EQ(r[1], 10 + 0.1 * 6);
  EXPECT_DOUBLE_EQ(r[2], -5 + 0.1 * 5);                       // zero range, |nadir| 5
  EXPECT_DOUBLE_EQ(nadir_reference({{0.2}, {0.2}})[0], 0.3);  // zero range, |nadir| < 1
  EXPECT_THROW(nadir_reference({}), InputError);
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// The 2-D nearest-point index gives the brute force's distances bit for bit: the same sets with a
// third coordinate of 0 (the same distances, found by the plain scan) give identical indicators.
TEST(Indicators, TwoObjectiveIndexMatchesThePlainScanBitForBit) {
  Rng rng(2026);
  for (int round = 0; round < 30; ++round) {
    std::vector<Vector> front, truth;
    const double grid = round % 3 == 0 ? 8.0 : 1e6;  // ties and repeats, or none
    for (int i = 0; i < 300; ++i)
      front.push_back(
          {std::floor(rng.uniform() * grid) / grid, std::floor(rng.uniform() * grid) / grid});
    for (int i = 0; i < 40; ++i) truth.push_back({rng.uniform(), rng.uniform()});
    auto lift = [](const std::vector<Vector>& v) {
      std::vector<Vector> out;
      for (const Vector& p : v) out.push_back({p[0], p[1], 0.0});
      return out;
    };
    const auto f3 = lift(front), t3 = lift(truth);
    EXPECT_EQ(igd(front, truth), igd(f3, t3)) << round;
    EXPECT_EQ(gd(front, truth), gd(f3, t3)) << round;
    EXPECT_EQ(convergence(front, truth), convergence(f3, t3)) << round;
  }
}

}  // namespace
}  // namespace gaitlab
