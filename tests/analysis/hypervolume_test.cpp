#include "analysis/hypervolume.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaitlab {
namespace {

// Exact hypervolume by inclusion-exclusion over every subset of the points that strictly dominate
// the reference: the union of boxes [p, r] has volume sum_S (-1)^{|S|+1} vol(box(max over S)).
double inclusion_exclusion(const std::vector<Vector>& pts, const Vector& r) {
  std::vector<Vector> in;
  for (auto& p : pts) {
    bool ok = true;
    for (std::size_t c = 0; c < r.size(); ++c) ok = ok && p[c] < r[c];
    if (ok) in.push_back(p);
  }
  double total = 0;
  for (unsigned mask = 1; mask < (1u << in.size()); ++mask) {
    Vector corner(r.size(), -1e300);
    int bits = 0;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (mask & (1u << i)) {
        ++bits;
        for (std::size_t c = 0; c < r.size(); ++c) corner[c] = std::max(corner[c], in[i][c]);
      }
    double vol = 1;
    for (std::size_t c = 0; c < r.size(); ++c) vol *= r[c] - corner[c];
    total += (bits % 2 ? 1.0 : -1.0) * vol;
  }
  return total;
}

// Random points on a coarse grid (so ties, duplicates and dominated points all occur), some of
// them outside the reference box.
std::vector<Vector> grid_points(Rng& rng, std::size_t n, std::size_t m) {
  std::vector<Vector> pts(n, Vector(m));
  for (auto& p : pts)
    for (double& c : p) c = static_cast<double>(rng.below(6)) / 4.0;  // 0 .. 1.25
  return pts;
}

std::vector<Vector> sphere_points(Rng& rng, std::size_t n, std::size_t m) {
  std::vector<Vector> pts(n, Vector(m));
  for (auto& p : pts) {
    double norm = 0;
    for (double& c : p) {
      c = rng.uniform(0.01, 1.0);
      norm += c * c;
    }
    for (double& c : p) c /= std::sqrt(norm);
  }
  return pts;
}

TEST(Hypervolume, HandComputed2D) {
  // Staircase: (4-1)(4-3) + (4-2)(3-2) + (4-3)(2-1) = 3 + 2 + 1.
  const std::vector<Vector> s{{1, 3}, {2, 2}, {3, 1}};
  EXPECT_DOUBLE_EQ(hypervolume(s, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume_wfg(s, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1}}, {3, 2}), 2.0);
  EXPECT_DOUBLE_EQ(hypervolume({}, {3, 2}), 0.0);
}

TEST(Hypervolume, PointsOutsideDuplicatesAndDominatedChangeNothing) {
  std::vector<Vector> s{{1, 3}, {2, 2}, {3, 1}};
  s.push_back({4, 0});    // on the reference in f1: not strictly dominating, adds nothing
  s.push_back({5, -1});   // beyond the reference
  s.push_back({2, 2});    // duplicate
  s.push_back({3, 3});    // dominated
  s.push_back({2.5, 2});  // weakly dominated
  EXPECT_DOUBLE_EQ(hypervolume(s, {4, 4}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1, 1}, {1, 1, 1}, {1.5, 1, 1}, {1, 1, 3}}, {2, 2, 2}), 1.0);
  EXPECT_DOUBLE_EQ(hypervolume({{1, 1, 1, 1}, {1, 1, 1, 1}, {1, 2, 1, 1}}, {2, 2, 2, 2}), 1.0);
}

TEST(Hypervolume, HandComputed3D4D5D) {
  // Unit vectors e_i against reference 2: a point is covered iff some coordinate is >= 1, so the
  // volume is 2^M - 1 (the uncovered cube [0,1)^M).
  for (std::size_t m = 3; m <= 5; ++m) {
    std::vector<Vector> s;
    for (std::size_t i = 0; i < m; ++i) {
      Vector p(m, 0.0);
      p[i] = 1.0;
      s.push_back(p);
    }
    const double expected = std::pow(2.0, static_cast<double>(m)) - 1.0;
    EXPECT_DOUBLE_EQ(hypervolume(s, Vector(m, 2.0)), expected) << m;
    EXPECT_DOUBLE_EQ(hypervolume_wfg(s, Vector(m, 2.0)), expected) << m;
  }
  // Two boxes: 2^4 + 3*1*1*1 - overlap (1,2,2,2)->(3,3,3,3) = 2*1*1*1: 16 + 3 - 2.
  const std::vector<Vector> two{{1, 1, 1, 1}, {0, 2, 2, 2}};
  EXPECT_DOUBLE_EQ(hypervolume(two, {3, 3, 3, 3}), 17.0);
  EXPECT_DOUBLE_EQ(hypervolume_wfg(two, {3, 3, 3, 3}), 17.0);
  // 3-D: (1,2,3) box 1*... ref (4,4,4): 3*2*1 = 6; with (2,1,2): 2*3*2 = 12, overlap (2,2,3):
  // 2*2*1 = 4, so 6 + 12 - 4 = 14.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 2, 3}, {2, 1, 2}}, {4, 4, 4}), 14.0);
  // 5-D: (0,...,0) vs reference (1,2,3,4,5): 120.
  EXPECT_DOUBLE_EQ(hypervolume({Vector(5, 0.0)}, {1, 2, 3, 4, 5}), 120.0);
}

TEST(Hypervolume, InvariantUnderPermutation) {
  Rng rng(3);
  for (std::size_t m : {2u, 3u, 4u, 5u}) {
    auto pts = sphere_points(rng, 60, m);
    const Vector ref(m, 1.1);
    const double hv = hypervolume(pts, ref);
    for (int k = 0; k < 5; ++k) {
      for (std::size_t i = pts.size() - 1; i > 0; --i) std::swap(pts[i], pts[rng.below(i + 1)]);
      EXPECT_NEAR(hypervolume(pts, ref), hv, 1e-13 * hv) << m;
    }
  }
}

TEST(Hypervolume, AddingDominatedPointsChangesNothing) {
  Rng rng(5);
  for (std::size_t m : {2u, 3u, 4u}) {
    auto pts = sphere_points(rng, 50, m);
    const Vector ref(m, 1.1);
    const double hv = hypervolume(pts, ref);
    auto more = pts;
    for (auto& p : pts) {
      Vector q = p;
      for (double& c : q) c += rng.uniform(0.0, 0.2);  // dominated by p
      more.push_back(q);
    }
    EXPECT_NEAR(hypervolume(more, ref), hv, 1e-13 * hv) << m;
  }
}

TEST(Hypervolume, AlgorithmsAgreeWithInclusionExclusion) {
  Rng rng(11);
  for (std::size_t m = 2; m <= 5; ++m)
    for (int trial = 0; trial < 60; ++trial) {
      const auto pts = grid_points(rng, 1 + rng.below(10), m);
      const Vector ref(m, 1.1);
      const double brute = inclusion_exclusion(pts, ref);
      EXPECT_NEAR(hypervolume(pts, ref), brute, 1e-12) << m << " " << trial;
      EXPECT_NEAR(hypervolume_wfg(pts, ref), brute, 1e-12) << m << " " << trial;
    }
  for (std::size_t m = 3; m <= 5; ++m)
    for (int trial = 0; trial < 20; ++trial) {
      const auto pts = sphere_points(rng, 1 + rng.below(12), m);
      const Vector ref(m, 1.0);  // some points fall outside
      EXPECT_NEAR(hypervolume(pts, ref), inclusion_exclusion(pts, ref), 1e-12);
    }
}

TEST(Hypervolume, SweepAndWfgAgreeOnLargerSets) {
  Rng rng(13);
  const auto p3 = sphere_points(rng, 300, 3);
  EXPECT_NEAR(hypervolume(p3, Vector(3, 1.1)), hypervolume_wfg(p3, Vector(3, 1.1)), 1e-12);
  const auto p4 = sphere_points(rng, 120, 4);
  EXPECT_NEAR(hypervolume(p4, Vector(4, 1.1)), hypervolume_wfg(p4, Vector(4, 1.1)), 1e-12);
}

// The 4- and 5-objective paths (presorted sweeps) against the plain WFG recursion on random
// fronts: grid points (ties, duplicates, dominated points, some outside the reference), sphere
// points, and fronts mixed from both.
TEST(Hypervolume, FourAndFiveObjectivePathsAgreeWithPlainWfgOnRandomFronts) {
  Rng rng(17);
  for (std::size_t m : {4u, 5u}) {
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<Vector> pts = grid_points(rng, 1 + rng.below(60), m);
      const auto sphere = sphere_points(rng, rng.below(40), m);
      if (trial % 2) pts.insert(pts.end(), sphere.begin(), sphere.end());
      const Vector ref(m, trial % 3 ? 1.1 : 1.0);
      const double plain = hypervolume_wfg(pts, ref);
      EXPECT_NEAR(hypervolume(pts, ref), plain, 1e-12 * std::max(1.0, plain))
          << "M = " << m << ", trial " << trial;
    }
    const auto big = sphere_points(rng, m == 4 ? 150 : 80, m);
    const double plain = hypervolume_wfg(big, Vector(m, 1.1));
    EXPECT_GT(plain, 0.5);
    EXPECT_NEAR(hypervolume(big, Vector(m, 1.1)), plain, 1e-12) << "M = " << m;
  }
}

// The 5-objective path keeps an archive of the earlier points' 4-D projections: fronts built so
// that later points (by f5) dominate, equal or are dominated by earlier ones in f1..f4, and
// random pivots of equal box volume, all against the plain WFG recursion.
TEST(Hypervolume, FiveObjectiveArchiveDropsOnlyWhatAddsNothing) {
  Rng rng(23);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Vector> pts;
    for (std::size_t i = 0, n = 2 + rng.below(40); i < n; ++i) {
      Vector p(5);
      for (std::size_t c = 0; c < 4; ++c) p[c] = static_cast<double>(rng.below(5)) / 4.0;
      p[4] = static_cast<double>(i) / double(n);  // f5 increases: the sweep order is the draw order
      if (i > 0 && rng.below(3) == 0) {           // a 4-D copy of an earlier point, shifted
        const Vector& q = pts[rng.below(pts.size())];
        for (std::size_t c = 0; c < 4; ++c)
          p[c] = std::clamp(q[c] + static_cast<double>(int(rng.below(3)) - 1) / 4.0, 0.0, 1.0);
      }
      pts.push_back(p);
    }
    const Vector ref(5, 1.1);
    const double plain = hypervolume_wfg(pts, ref);
    EXPECT_NEAR(hypervolume(pts, ref), plain, 1e-12 * std::max(1.0, plain)) << trial;
    if (pts.size() <= 12) {
      EXPECT_NEAR(hypervolume(pts, ref), inclusion_exclusion(pts, ref), 1e-12);
    }
  }
}

// Exclusive contributions against their definition, HV(all) - HV(all but one), on fronts with
// and without ties, duplicates, dominated points and points outside the reference box, M = 2..5
// (M = 3 is the sweep when no point weakly dominates another, the limit sets otherwise).
TEST(ExclusiveContributions, EqualHypervolumeWithoutEachPoint) {
  Rng rng(29);
  for (std::size_t m = 2; m <= 5; ++m)
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<Vector> pts = trial % 2 ? sphere_points(rng, 1 + rng.below(50), m)
                                          : grid_points(rng, 1 + rng.below(30), m);
      if (trial % 4 == 1) pts.push_back(pts[rng.below(pts.size())]);  // a duplicate
      const Vector ref(m, trial % 3 ? 1.1 : 1.0);
      const double all = hypervolume(pts, ref);
      const std::vector<double> c = exclusive_contributions(pts, ref);
      ASSERT_EQ(c.size(), pts.size());
      for (std::size_t i = 0; i < pts.size(); ++i) {
        std::vector<Vector> others = pts;
        others.erase(others.begin() + static_cast<std::ptrdiff_t>(i));
        EXPECT_NEAR(c[i], all - hypervolume(others, ref), 1e-12 * std::max(1.0, all))
            << "M = " << m << ", trial " << trial << ", point " << i;
      }
    }
}

TEST(ExclusiveContributions, HandComputed3D) {
  // Two boxes against the reference (2, 2, 2): (0, 1, 1) has 2 x 1 x 1 = 2 and (1, 0, 0) has
  // 1 x 2 x 2 = 4; they share [1, 2] x [1, 2] x [1, 2] = 1.
  EXPECT_THAT(exclusive_contributions({{0, 1, 1}, {1, 0, 0}}, {2, 2, 2}),
              testing::ElementsAre(1.0, 3.0));
  // A copy: both 0, the third point as if there were one copy.
  EXPECT_THAT(exclusive_contributions({{0, 1, 1}, {1, 0, 0}, {0, 1, 1}}, {2, 2, 2}),
              testing::ElementsAre(0.0, 3.0, 0.0));
  // Weakly dominated (equal f3): 0, and it takes (1, 1, 0)'s box from (0, 1, 0)'s.
  EXPECT_THAT(exclusive_contributions({{0, 1, 0}, {1, 1, 0}, {5, 0, 0}}, {2, 2, 2}),
              testing::ElementsAre(2.0, 0.0, 0.0));
  EXPECT_THROW(exclusive_contributions({{0, 1}}, {2, 2, 2}), InputError);
}

// The O(N log N) filters of 2 and 3 objectives keep exactly the points, in the same order, that
// the pairwise scan keeps (written out here), on inputs full of ties and duplicates; 4
// objectives take the scan itself.
TEST(Nondominated, FastFiltersKeepWhatThePairwiseScanKeeps) {
  Rng rng(34);
  for (std::size_t m : {2u, 3u, 4u})
    for (int round = 0; round < 20; ++round) {
      std::vector<Vector> pts;
      const int range = round % 2 ? 6 : 1000;  // many ties, or few
      for (int i = 0; i < 400; ++i) {
        Vector p(m);
        for (double& c : p)
          c = static_cast<double>(rng.below(static_cast<std::uint64_t>(range) + 1));
        pts.push_back(p);
      }
      std::vector<Vector> sorted = pts, expected;
      std::sort(sorted.begin(), sorted.end());
      for (const Vector& p : sorted) {
        bool dominated = false;
        for (const Vector& k : expected)
          dominated = dominated || std::equal(k.begin(), k.end(), p.begin(),
                                              [](double a, double b) { return a <= b; });
        if (!dominated) expected.push_back(p);
      }
      EXPECT_EQ(nondominated(pts), expected) << "m " << m << " round " << round;
    }
}

TEST(Nondominated, RemovesDominatedAndDuplicates) {
  const auto nd = nondominated({{2, 2}, {1, 3}, {2, 2}, {3, 3}, {3, 1}, {1, 4}});
  EXPECT_EQ(nd, (std::vector<Vector>{{1, 3}, {2, 2}, {3, 1}}));
}

}  // namespace
}  // namespace gaitlab
