#include "analysis/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaitlab {
namespace {

TEST(Quantile, HyndmanFanType7) {
  // R: quantile(1:4) gives 1.75, 2.5, 3.25 (h = 3p); quantile(1:5) gives 2, 3, 4.
  const auto q = quartiles({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
  EXPECT_DOUBLE_EQ(q.iqr(), 1.5);
  EXPECT_DOUBLE_EQ(median({5, 1, 4, 2, 3}), 3.0);
  EXPECT_DOUBLE_EQ(quartiles({5, 1, 4, 2, 3}).q1, 2.0);
  EXPECT_DOUBLE_EQ(quantile({10, 20}, 0.1), 11.0);  // h = 0.1
  EXPECT_DOUBLE_EQ(quantile({7}, 0.9), 7.0);
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2}, 1.0), 3.0);
  EXPECT_THROW(median({}), InputError);
  EXPECT_THROW(quantile({1, 2}, 1.5), InputError);
  EXPECT_THROW(median({1, std::nan("")}), InputError);
}

// Exact two-sided p of the rank sum of a (no ties), by enumerating every way to place |a| ranks
// among |a| + |b| (bit masks): independent of the library's recursion.
double enumerated_p(std::size_t na, std::size_t n, double w) {
  double below = 0, above = 0, all = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    if (static_cast<std::size_t>(__builtin_popcount(mask)) != na) continue;
    double s = 0;
    for (std::size_t r = 0; r < n; ++r)
      if (mask & (1u << r)) s += static_cast<double>(r + 1);
    all += 1;
    if (s <= w) below += 1;
    if (s >= w) above += 1;
  }
  return std::min(1.0, 2.0 * std::min(below, above) / all);
}

TEST(RankSum, HollanderWolfeExampleExact) {
  // Hollander & Wolfe's permeability example, as in R's ?wilcox.test: W = 35 and, one-sided
  // ("greater"), p = 0.1272, so two-sided 0.2544. Ranks of x in the pooled 15: 1, 3, 4, 7, 10,
  // 11, 12, 13, 14, 15 (sum 90), so U = 90 - 55 = 35.
  const std::vector<double> x{0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
  const std::vector<double> y{1.15, 0.88, 0.90, 0.74, 1.21};
  const auto r = rank_sum_test(x, y);
  EXPECT_TRUE(r.exact);
  EXPECT_FALSE(r.ties);
  EXPECT_DOUBLE_EQ(r.w, 90.0);
  EXPECT_DOUBLE_EQ(r.u, 35.0);
  EXPECT_NEAR(r.p, 0.2544, 1.5e-4);  // published to 4 digits (one-sided 0.1272 doubled)
  EXPECT_NEAR(r.p, enumerated_p(10, 15, 90.0), 1e-14);
  // Swapping the samples: U' = 50 - 35 = 15, same two-sided p.
  const auto s = rank_sum_test(y, x);
  EXPECT_DOUBLE_EQ(s.u, 15.0);
  EXPECT_NEAR(s.p, r.p, 1e-14);
}

TEST(RankSum, SmallExactCasesByHand) {
  // Complete separation of 3 and 3: P(U = 0) = 1 / C(6, 3) = 1/20, two-sided 0.1.
  auto r = rank_sum_test({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 0.0);
  EXPECT_NEAR(r.p, 0.1, 1e-15);
  // Ranks of a = 1, 3, 5: W = 9, U = 3 (E U = 4.5). Under the null, U counts the partitions of
  // u into at most 3 parts of size <= 3: u = 0, 1, 2, 3 have 1, 1, 2, 3 of the 20 subsets, so
  // P(U <= 3) = 7/20 and p = 0.7.
  const auto mid = rank_sum_test({1, 3, 5}, {2, 4, 6});
  EXPECT_DOUBLE_EQ(mid.u, 3.0);
  EXPECT_NEAR(mid.p, 0.7, 1e-15);
  // Random no-tie cases against full enumeration.
  for (std::size_t na = 1; na <= 6; ++na)
    for (std::size_t nb = 1; nb <= 7; ++nb) {
      std::vector<double> a, b;
      for (std::size_t i = 0; i < na + nb; ++i)
        (((i * 7 + na * 3 + nb) % 5 < 2 && a.size() < na) || b.size() == nb ? a : b)
            .push_back(static_cast<double>((i * 37) % 101));
      const auto t = rank_sum_test(a, b);
      EXPECT_NEAR(t.p, enumerated_p(na, na + nb, t.w), 1e-13) << na << " " << nb;
    }
}

TEST(RankSum, NormalApproximationWithTiesByHand) {
  // a = {1.5, 2, 2, 3, 4.5}, b = {2, 3, 3, 5, 6, 7}, N = 11. Mid-ranks: 1.5 -> 1; the three 2s
  // share ranks 2-4 -> 3; the three 3s share 5-7 -> 6; 4.5 -> 8. W_a = 1 + 3 + 3 + 6 + 8 = 21,
  // U = 21 - 15 = 6, E U = 15. Ties: two groups of 3, sum (t^3 - t) = 48.
  // Var U = 30/12 (12 - 48/110) = 28.909091; z = (9 - 0.5) / 5.3767175 = 1.5808902;
  // p = 2 (1 - Phi(z)) = 0.1139031.
  const auto r = rank_sum_test({1.5, 2, 2, 3, 4.5}, {2, 3, 3, 5, 6, 7});
  EXPECT_FALSE(r.exact);
  EXPECT_TRUE(r.ties);
  EXPECT_DOUBLE_EQ(r.w, 21.0);
  EXPECT_DOUBLE_EQ(r.u, 6.0);
  EXPECT_NEAR(r.z, 1.5808902, 1e-7);
  EXPECT_NEAR(r.p, 0.1139031, 1e-7);
  // All values equal: no evidence.
  EXPECT_DOUBLE_EQ(rank_sum_test({1, 1}, {1, 1, 1}).p, 1.0);
}

TEST(RankSum, LargeSamplesUseTheNormalApproximation) {
  // 1..50 against 51..100: U = 0, E U = 1250, Var U = 2500 * 101 / 12;
  // z = 1249.5 / 145.0574 = 8.613828, p = 7.066e-18.
  std::vector<double> a, b;
  for (int i = 1; i <= 50; ++i) {
    a.push_back(i);
    b.push_back(50 + i);
  }
  const auto r = rank_sum_test(a, b);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 0.0);
  EXPECT_NEAR(r.z, 8.613828, 1e-6);
  EXPECT_NEAR(r.p / 7.066072e-18, 1.0, 1e-5);
  // 49 and 49 stay exact; the exact tail is far smaller than the approximation's here.
  a.pop_back();
  b.pop_back();
  const auto e = rank_sum_test(a, b);
  EXPECT_TRUE(e.exact);
  // P(U = 0) = 1 / C(98, 49), doubled.
  double log_c = std::lgamma(99.0) - 2.0 * std::lgamma(50.0);
  EXPECT_NEAR(std::log(e.p), std::log(2.0) - log_c, 1e-9);
  EXPECT_THROW(rank_sum_test({}, {1}), InputError);
}

TEST(RankSum, MinimumAttainablePIsTheExactTestsSmallest) {
  // 3 runs each: 2 / C(6, 3) = 0.1, the p of complete separation; 11 each: 2 / 705432.
  EXPECT_DOUBLE_EQ(min_rank_sum_p(3, 3), 0.1);
  EXPECT_DOUBLE_EQ(rank_sum_test({1, 2, 3}, {4, 5, 6}).p, min_rank_sum_p(3, 3));
  EXPECT_DOUBLE_EQ(min_rank_sum_p(11, 11), 2.0 / 705432.0);
  EXPECT_DOUBLE_EQ(min_rank_sum_p(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(min_rank_sum_p(2, 5), 2.0 / 21.0);
  EXPECT_LT(min_rank_sum_p(500, 500), 1e-290);  // C(1000, 500) ~ 2.7e299: no overflow
  EXPECT_FALSE(std::isnan(min_rank_sum_p(500, 500)));
  EXPECT_THROW(min_rank_sum_p(0, 3), InputError);
}

TEST(EffectSize, VarghaDelaneyA12ByHand) {
  // a = {1, 2, 3}, b = {2, 3, 4}: of 9 pairs a wins (3, 2) and ties (2, 2), (3, 3): 2 / 9.
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({1, 2, 3}, {2, 3, 4}), 2.0 / 9.0);
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({2, 3, 4}, {1, 2, 3}), 7.0 / 9.0);  // 1 - A21
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({5, 5}, {5}), 0.5);
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({4, 5, 6}, {1, 2, 3}), 1.0);
  EXPECT_STREQ(a12_magnitude(0.5), "negligible");
  EXPECT_STREQ(a12_magnitude(0.6), "small");
  EXPECT_STREQ(a12_magnitude(0.32), "medium");
  EXPECT_STREQ(a12_magnitude(2.0 / 9.0), "large");
  EXPECT_THROW(vargha_delaney_a12({}, {1}), InputError);
  EXPECT_THROW(vargha_delaney_a12({std::nan("")}, {1}), InputError);
}

TEST(MultipleComparisons, HolmByHand) {
  // R: p.adjust(c(0.01, 0.02, 0.03, 0.04, 0.05), "holm") = 0.05 0.08 0.09 0.09 0.09.
  const auto h = holm_adjust({0.03, 0.01, 0.05, 0.02, 0.04});
  const std::vector<double> want = {0.09, 0.05, 0.09, 0.08, 0.09};
  ASSERT_EQ(h.size(), want.size());
  for (std::size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i], want[i], 1e-15) << i;
  EXPECT_EQ(holm_adjust({0.6, 0.7}), (std::vector<double>{1.0, 1.0}));  // capped at 1
  EXPECT_TRUE(holm_adjust({}).empty());
  EXPECT_THROW(holm_adjust({1.5}), InputError);
}

TEST(Friedman, HollanderWolfeRoundingFirstBase) {
  // Hollander & Wolfe (1973) p. 140: 22 players, 3 ways of rounding first base (s); R's
  // friedman.test(RoundingTimes) gives chi-squared 11.143, df 2, p 0.003805.
  const std::vector<std::vector<double>> t = {
      {5.40, 5.50, 5.55}, {5.85, 5.70, 5.75}, {5.20, 5.60, 5.50}, {5.55, 5.50, 5.40},
      {5.90, 5.85, 5.70}, {5.45, 5.55, 5.60}, {5.40, 5.40, 5.35}, {5.45, 5.50, 5.35},
      {5.25, 5.15, 5.00}, {5.85, 5.80, 5.70}, {5.25, 5.20, 5.10}, {5.65, 5.55, 5.45},
      {5.60, 5.35, 5.45}, {5.05, 5.00, 4.95}, {5.50, 5.50, 5.40}, {5.45, 5.55, 5.50},
      {5.55, 5.55, 5.35}, {5.45, 5.50, 5.55}, {5.50, 5.45, 5.25}, {5.65, 5.60, 5.40},
      {5.70, 5.65, 5.55}, {6.30, 6.30, 6.25}};
  const auto r = friedman_test(t);
  EXPECT_EQ(r.df, 2u);
  EXPECT_NEAR(r.chi2, 11.143, 5e-4);
  EXPECT_NEAR(r.p, 0.003805, 5e-7);
  // The third way is fastest for most players: the best (smallest) average rank.
  ASSERT_EQ(r.average_rank.size(), 3u);
  EXPECT_LT(r.average_rank[2], r.average_rank[0]);
  EXPECT_NEAR(r.average_rank[0] + r.average_rank[1] + r.average_rank[2], 6.0, 1e-12);
  // Larger-is-better reverses the ranks: k + 1 - rank.
  const auto up = friedman_test(t, true);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(up.average_rank[i], 4.0 - r.average_rank[i], 1e-12);
  EXPECT_NEAR(up.chi2, r.chi2, 1e-12);
  EXPECT_THROW(friedman_test({{1, 2}}), InputError);
  EXPECT_THROW(friedman_test({{1, 2}, {1}}), InputError);
}

TEST(Friedman, ChiSquareTailAgainstClosedForms) {
  // df 2: exp(-x / 2); df 1: erfc(sqrt(x / 2)); df 4: exp(-x / 2) (1 + x / 2).
  for (double x : {0.0, 0.3, 2.0, 11.143, 40.0}) {
    EXPECT_NEAR(chi2_upper_tail(x, 2), std::exp(-x / 2), 1e-14) << x;
    EXPECT_NEAR(chi2_upper_tail(x, 1), std::erfc(std::sqrt(x / 2)), 1e-14) << x;
    EXPECT_NEAR(chi2_upper_tail(x, 4), std::exp(-x / 2) * (1 + x / 2), 1e-14) << x;
  }
  EXPECT_THROW(chi2_upper_tail(1, 0), InputError);
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// The bootstrap interval of the median: deterministic, inside the sample, of the width the
// asymptotics give (the median's standard error is sqrt(pi / 2) sigma / sqrt(n) for a normal
// sample), and covering the true median about 95% of the time.
TEST(Bootstrap, MedianIntervalIsDeterministicAndCoversAtItsLevel) {
  const std::vector<double> five{0.1349, 0.1432, 0.1362, 0.1401, 0.1330};
  const Interval a = bootstrap_median_interval(five), b = bootstrap_median_interval(five);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_GE(a.lo, 0.1330);
  EXPECT_LE(a.hi, 0.1432);
  EXPECT_LT(a.lo, median(five));
  EXPECT_GT(a.hi, median(five));
  const Interval flat = bootstrap_median_interval({2.5, 2.5, 2.5});
  EXPECT_EQ(flat.lo, 2.5);
  EXPECT_EQ(flat.hi, 2.5);
  Rng rng(7);
  std::vector<double> normal(400);
  for (double& v : normal) {  // Box-Muller
    const double u1 = rng.uniform(1e-12, 1.0), u2 = rng.uniform(0.0, 1.0);
    v = std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
  }
  const Interval n = bootstrap_median_interval(normal);
  const double expected = 2 * 1.959964 * std::sqrt(M_PI / 2) / std::sqrt(400.0);
  EXPECT_NEAR(n.hi - n.lo, expected, 0.25 * expected);
  int covered = 0;
  for (int rep = 0; rep < 400; ++rep) {
    std::vector<double> u(25);
    for (double& v : u) v = rng.uniform(0.0, 1.0);
    covered += bootstrap_median_interval(u, 0.95, 2000, 100 + rep).contains(0.5);
  }
  EXPECT_GT(covered, 0.88 * 400);
  EXPECT_LT(covered, 0.995 * 400);
  EXPECT_THROW(bootstrap_median_interval({}), InputError);
  EXPECT_THROW(bootstrap_median_interval(five, 1.0), InputError);
}

}  // namespace
}  // namespace gaitlab
