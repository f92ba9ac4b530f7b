#pragma once
// Summary statistics and the Wilcoxon rank-sum test used to compare optimisers over repeated runs.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gaitlab {

// Sample quantile, Hyndman & Fan (1996) definition 7 (R's and NumPy's default): with the sorted
// sample x_0..x_{n-1}, h = (n - 1) p, Q(p) = x_floor(h) + (h - floor(h)) (x_floor(h)+1 -
// x_floor(h)). p in [0, 1]; an empty sample or p outside [0, 1] is an InputError.
double quantile(std::vector<double> sample, double p);
double median(const std::vector<double>& sample);  // quantile 0.5
// The arithmetic mean (NaN for an empty sample) and the sample variance (n - 1 denominator; NaN
// below 2 values).
double mean(const std::vector<double>& sample);
double sample_variance(const std::vector<double>& sample);

struct Quartiles {
  double q1 = 0;      // quantile 0.25
  double median = 0;  // quantile 0.5
  double q3 = 0;      // quantile 0.75
  double iqr() const { return q3 - q1; }
};
Quartiles quartiles(const std::vector<double>& sample);

// A confidence interval [lo, hi].
struct Interval {
  double lo = 0, hi = 0;
  bool contains(double v) const { return v >= lo && v <= hi; }
};
// The `level` percentile bootstrap interval of the sample median (Efron & Tibshirani 1993,
// ch. 13): `resamples` samples of the same size drawn with replacement by Rng(seed), and the
// (1 - level) / 2 and (1 + level) / 2 quantiles (type 7) of their medians. Deterministic for a
// seed. With few values it is coarse (5 seeds: its ends are order statistics of the sample) and
// can only be as wide as the sample. InputError for an empty sample, level outside (0, 1) or
// no resamples.
Interval bootstrap_median_interval(const std::vector<double>& sample, double level = 0.95,
                                   std::size_t resamples = 10000, std::uint64_t seed = 1);

struct RankSumResult {
  double w = 0;        // sum of the ranks of sample a in the pooled sample (mid-ranks for ties)
  double u = 0;        // Mann-Whitney U of a: w - n_a (n_a + 1) / 2
  double z = 0;        // normal-approximation statistic (0 when the exact test was used)
  double p = 1;        // two-sided p-value
  bool exact = false;  // true: p from the exact null distribution of U
  bool ties = false;   // the pooled sample had ties
};

// Two-sided Wilcoxon rank-sum (Mann-Whitney U) test of a against b.
// Exact (no ties, both samples shorter than 50, as R's wilcox.test): the null distribution of U
// counts the C(n_a + n_b, n_a) equally likely rank subsets; p = min(1, 2 min(P(U <= u),
// P(U >= u))). Otherwise the normal approximation (Hollander & Wolfe, Nonparametric Statistical
// Methods, 2nd ed., 1999, sec. 4.1; Lehmann, Nonparametrics, 1975, for ties): E U = n_a n_b / 2,
// Var U = n_a n_b / 12 [(N + 1) - sum_t (t^3 - t) / (N (N - 1))] over tie groups of size t,
// z = (|U - E U| - 1/2) / sd (continuity correction, floored at 0), p = 2 (1 - Phi(z)).
// Empty samples are an InputError; NaN values are an InputError.
RankSumResult rank_sum_test(const std::vector<double>& a, const std::vector<double>& b);

// The smallest two-sided p the exact rank-sum test can give for samples of sizes n_a and n_b
// (no ties): 2 / C(n_a + n_b, n_a), capped at 1. With 3 runs each it is 0.1, so no comparison of
// 3 seeds can be significant at 0.05 whatever the data.
double min_rank_sum_p(std::size_t n_a, std::size_t n_b);

// Vargha & Delaney's (2000) A12 effect size: P(A > B) + P(A = B) / 2 over all pairs, in [0, 1];
// 0.5 is no effect. Their thresholds on |A12 - 0.5|: < 0.06 negligible, < 0.14 small, < 0.21
// medium, else large. Empty samples and NaN are an InputError.
double vargha_delaney_a12(const std::vector<double>& a, const std::vector<double>& b);
const char* a12_magnitude(double a12);  // "negligible" | "small" | "medium" | "large"

// Holm's (1979) step-down adjustment of a family of p-values (R's p.adjust "holm"): with the
// p sorted ascending, p'_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)), returned in input order.
std::vector<double> holm_adjust(const std::vector<double>& p);

// Friedman's test over blocks (problems) x treatments (optimisers): values[b][t], every block
// ranking the treatments 1..k (mid-ranks for ties; rank 1 = best, i.e. the smallest value when
// !larger_is_better). chi2 is the statistic with the ties correction (Hollander & Wolfe, sec.
// 7.1), p its upper tail on k - 1 degrees of freedom. At least 2 blocks and 2 treatments.
struct FriedmanResult {
  std::vector<double> average_rank;  // per treatment, over blocks
  double chi2 = 0;
  std::size_t df = 0;
  double p = 1;
};
FriedmanResult friedman_test(const std::vector<std::vector<double>>& values,
                             bool larger_is_better = false);

// Upper tail of the chi-square distribution with df degrees of freedom at x >= 0.
double chi2_upper_tail(double x, std::size_t df);

}  // namespace gaitlab
