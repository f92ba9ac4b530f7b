#include "analysis/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaitlab {

double quantile(std::vector<double> sample, double p) {
  if (sample.empty()) throw InputError("quantile of an empty sample");
  if (!(p >= 0.0 && p <= 1.0))
    throw InputError("quantile: p = " + std::to_string(p) + " not in [0, 1]");
  for (double v : sample)
    if (std::isnan(v)) throw InputError("quantile: sample contains NaN");
  std::sort(sample.begin(), sample.end());
  const double h = static_cast<double>(sample.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sample.size()) return sample.back();
  return sample[lo] + (h - static_cast<double>(lo)) * (sample[lo + 1] - sample[lo]);
}

double median(const std::vector<double>& sample) {
  return quantile(sample, 0.5);
}

Interval bootstrap_median_interval(const std::vector<double>& sample, double level,
                                   std::size_t resamples, std::uint64_t seed) {
  if (sample.empty()) throw InputError("bootstrap: empty sample");
  if (!(level > 0 && level < 1)) throw InputError("bootstrap: level must be in (0, 1)");
  if (resamples == 0) throw InputError("bootstrap: resamples must be > 0");
  Rng rng(seed);
  std::vector<double> medians(resamples), draw(sample.size());
  for (double& m : medians) {
    for (double& d : draw) d = sample[rng.below(sample.size())];
    m = median(draw);
  }
  return {quantile(medians, (1 - level) / 2), quantile(medians, (1 + level) / 2)};
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : s / static_cast<double>(v.size());
}

double sample_variance(const std::vector<double>& v) {
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / static_cast<double>(v.size() - 1);
}

Quartiles quartiles(const std::vector<double>& sample) {
  return {quantile(sample, 0.25), quantile(sample, 0.5), quantile(sample, 0.75)};
}

namespace {

// Number of ways, for each rank sum s, to choose `m` of the ranks 1..N: dp over ranks, counts
// as doubles (C(98, 49) ~ 2.5e28 is far inside double range; relative error ~1e-16).
std::vector<double> rank_sum_counts(std::size_t m, std::size_t total) {
  const std::size_t max_sum = total * (total + 1) / 2;
  std::vector<std::vector<double>> dp(m + 1, std::vector<double>(max_sum + 1, 0.0));
  dp[0][0] = 1.0;
  for (std::size_t r = 1; r <= total; ++r)
    for (std::size_t j = std::min(m, r); j >= 1; --j)
      for (std::size_t s = max_sum; s >= r; --s) dp[j][s] += dp[j - 1][s - r];
  return dp[m];
}

}  // namespace

RankSumResult rank_sum_test(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) throw InputError("rank-sum test: both samples must be non-empty");
  struct Item {
    double v;
    bool from_a;
  };
  std::vector<Item> pooled;
  for (double v : a) pooled.push_back({v, true});
  for (double v : b) pooled.push_back({v, false});
  for (auto& it : pooled)
    if (std::isnan(it.v)) throw InputError("rank-sum test: sample contains NaN");
  std::sort(pooled.begin(), pooled.end(), [](const Item& x, const Item& y) { return x.v < y.v; });

  const auto na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  const double n = na + nb;
  RankSumResult r;
  double tie_term = 0;  // sum over tie groups of t^3 - t
  for (std::size_t i = 0; i < pooled.size();) {
    std::size_t j = i;
    while (j < pooled.size() && pooled[j].v == pooled[i].v) ++j;
    const double t = static_cast<double>(j - i);
    const double mid_rank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (std::size_t k = i; k < j; ++k)
      if (pooled[k].from_a) r.w += mid_rank;
    if (t > 1) {
      r.ties = true;
      tie_term += t * t * t - t;
    }
    i = j;
  }
  r.u = r.w - na * (na + 1) / 2.0;

  if (!r.ties && a.size() < 50 && b.size() < 50) {
    r.exact = true;
    // Counts indexed by rank sum; U = W - na (na + 1) / 2 shifts them.
    const std::vector<double> counts = rank_sum_counts(a.size(), pooled.size());
    const auto w = static_cast<std::size_t>(std::llround(r.w));
    double below = 0, above = 0, all = 0;
    for (std::size_t s = 0; s < counts.size(); ++s) {
      all += counts[s];
      if (s <= w) below += counts[s];
      if (s >= w) above += counts[s];
    }
    r.p = std::min(1.0, 2.0 * std::min(below, above) / all);
    return r;
  }
  const double var = na * nb / 12.0 * ((n + 1.0) - tie_term / (n * (n - 1.0)));
  if (!(var > 0)) {  // every value tied: no evidence either way
    r.p = 1.0;
    return r;
  }
  const double dev = std::abs(r.u - na * nb / 2.0);
  r.z = std::max(dev - 0.5, 0.0) / std::sqrt(var);
  r.p = std::min(1.0, std::erfc(r.z / std::sqrt(2.0)));  // 2 (1 - Phi(z))
  return r;
}

double min_rank_sum_p(std::size_t n_a, std::size_t n_b) {
  if (n_a == 0 || n_b == 0) throw InputError("rank-sum test: both samples must be non-empty");
  // C(n_a + n_b, n_a) as a running product; it only grows, so stop once 2 / C is negligible.
  double c = 1.0;
  for (std::size_t i = 1; i <= std::min(n_a, n_b) && c < 1e300; ++i)
    c = c * static_cast<double>(std::max(n_a, n_b) + i) / static_cast<double>(i);
  return std::min(1.0, 2.0 / c);
}

double vargha_delaney_a12(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) throw InputError("A12: both samples must be non-empty");
  double wins = 0;
  for (double x : a)
    for (double y : b) {
      if (std::isnan(x) || std::isnan(y)) throw InputError("A12: sample contains NaN");
      wins += x > y ? 1.0 : x == y ? 0.5 : 0.0;
    }
  return wins / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

const char* a12_magnitude(double a12) {
  const double d = std::abs(a12 - 0.5);
  return d < 0.06 ? "negligible" : d < 0.14 ? "small" : d < 0.21 ? "medium" : "large";
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
  for (double v : p)
    if (!(v >= 0.0 && v <= 1.0)) throw InputError("Holm: p-value not in [0, 1]");
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto i, auto j) { return p[i] < p[j]; });
  std::vector<double> out(p.size());
  double running = 0;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const double m_left = static_cast<double>(p.size() - r);
    running = std::max(running, std::min(1.0, m_left * p[order[r]]));
    out[order[r]] = running;
  }
  return out;
}

namespace {

// Regularised upper incomplete gamma Q(a, x): the series for x < a + 1, else Lentz's continued
// fraction (Numerical Recipes, 3rd ed., sec. 6.2), to double precision.
double gamma_q(double a, double x) {
  if (x <= 0) return 1.0;
  const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::abs(term) > std::abs(sum) * 1e-17; ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return 1.0 - sum * std::exp(log_prefactor);
  }
  constexpr double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-17) break;
  }
  return std::exp(log_prefactor) * h;
}

}  // namespace

double chi2_upper_tail(double x, std::size_t df) {
  if (df == 0 || std::isnan(x) || x < 0) throw InputError("chi-square tail: df >= 1, x >= 0");
  return gamma_q(0.5 * static_cast<double>(df), 0.5 * x);
}

FriedmanResult friedman_test(const std::vector<std::vector<double>>& values,
                             bool larger_is_better) {
  const std::size_t n = values.size();
  if (n < 2) throw InputError("Friedman test: needs at least 2 blocks (problems)");
  const std::size_t k = values.front().size();
  if (k < 2) throw InputError("Friedman test: needs at least 2 treatments (optimisers)");
  FriedmanResult r;
  r.average_rank.assign(k, 0.0);
  std::vector<double> rank_sum(k, 0.0);
  double ties = 0;  // sum over blocks and tie groups of t^3 - t
  for (const auto& block : values) {
    if (block.size() != k) throw InputError("Friedman test: blocks of different sizes");
    for (double v : block)
      if (std::isnan(v)) throw InputError("Friedman test: NaN value");
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](auto i, auto j) {
      return larger_is_better ? block[i] > block[j] : block[i] < block[j];
    });
    for (std::size_t i = 0; i < k;) {
      std::size_t j = i;
      while (j + 1 < k && block[order[j + 1]] == block[order[i]]) ++j;
      const double mid = 0.5 * static_cast<double>(i + j) + 1.0;  // ranks i+1..j+1
      for (std::size_t q = i; q <= j; ++q) rank_sum[order[q]] += mid;
      const double t = static_cast<double>(j - i + 1);
      ties += t * t * t - t;
      i = j + 1;
    }
  }
  const double nd = static_cast<double>(n), kd = static_cast<double>(k);
  double ss = 0;
  for (std::size_t t = 0; t < k; ++t) {
    r.average_rank[t] = rank_sum[t] / nd;
    ss += std::pow(rank_sum[t] - nd * (kd + 1) / 2, 2);
  }
  const double denominator = nd * kd * (kd + 1) / 12 - ties / (12 * (kd - 1));
  r.df = k - 1;
  // Every block all ties: no information, no evidence against the null.
  r.chi2 = denominator > 0 ? ss / denominator : 0.0;
  r.p = chi2_upper_tail(r.chi2, r.df);
  return r;
}

}  // namespace gaitlab
