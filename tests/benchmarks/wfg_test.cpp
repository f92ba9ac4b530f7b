#include "benchmarks/wfg.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "analysis/indicators.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaitlab {
namespace {

constexpr double pi = std::numbers::pi;

std::unique_ptr<BenchmarkProblem> wfg(int v, std::size_t m = 2, std::size_t k = 0,
                                      std::size_t l = 0) {
  return make_benchmark("wfg" + std::to_string(v), m, k, l);
}

Vector f_of(int v, std::size_t m, std::size_t k, std::size_t l, const Vector& z) {
  return wfg(v, m, k, l)->evaluate(z).objectives;
}

// True when a weakly dominates b by more than `tol` in some objective and is no worse than
// b - tol in none: a point the true front sample should not have above it.
bool clearly_dominates(const Vector& a, const Vector& b, double tol) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i] - tol) return false;
    better = true;
  }
  return better;
}

TEST(Wfg, DefaultsBoundsNamesAndSettings) {
  auto p = wfg(4, 3);  // k = 2(M - 1) = 4, l = 20
  EXPECT_EQ(p->name(), "wfg4");
  EXPECT_EQ(p->dimension(), 24u);
  EXPECT_EQ(p->objectives().size(), 3u);
  EXPECT_EQ(p->lower()[5], 0.0);
  EXPECT_EQ(p->upper()[0], 2.0);
  EXPECT_EQ(p->upper()[23], 48.0);  // z_i in [0, 2i]
  EXPECT_EQ(p->variable_names()[23], "x23");
  EXPECT_EQ(p->settings()[0], (std::pair<std::string, std::string>{"position", "4"}));
  EXPECT_EQ(p->settings()[1], (std::pair<std::string, std::string>{"distance", "20"}));
  EXPECT_EQ(wfg(1)->dimension(), 22u);           // M = 2: k = 2, l = 20
  EXPECT_EQ(wfg(9, 5, 8, 6)->dimension(), 14u);  // k = 8, l = 6
  // 2m + 1 (MOEA/DD's reference for WFG).
  EXPECT_THAT(wfg(2, 3)->default_reference(), ::testing::ElementsAre(3.0, 5.0, 7.0));
  EXPECT_THAT(wfg(2, 3)->reference_point(), ::testing::ElementsAre(3.0, 5.0, 7.0));
}

TEST(Wfg, BadParametersAreInputErrorsNamingTheValue) {
  auto message = [](auto fn) {
    try {
      fn();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([] { wfg(1, 3, 3, 0); }),
            "wfg1: the position parameter k must be a positive multiple of M - 1 = 2, got 3");
  EXPECT_EQ(message([] { wfg(2, 2, 2, 3); }), "wfg2: the distance parameter l must be even, got 3");
  EXPECT_EQ(message([] { wfg(4, 1); }), "wfg4 needs at least 2 objectives, got 1");
  EXPECT_NO_THROW(wfg(4, 2, 2, 3));  // odd l is fine outside WFG2/3
  EXPECT_THAT(message([] { make_benchmark("dtlz2", 3, 4, 0); }),
              ::testing::HasSubstr("apply only to WFG problems, not dtlz2"));
  EXPECT_THAT(message([] { make_benchmark("zdt1", 0, 0, 10); }),
              ::testing::HasSubstr("apply only to WFG problems"));
  EXPECT_THAT(message([] { make_benchmark("wfg10"); }), ::testing::HasSubstr("'wfg10'"));
  EXPECT_THROW(wfg(1)->evaluate(Vector(21, 0.0)), InputError);
  EXPECT_THROW(wfg_optimal_point(1, 3, {1.0, 1.0, 1.0}, 4), InputError);
}

// Hand-worked points, M = 2, k = 2, l = 2 unless said (z_i = 2i y_i).
TEST(Wfg, Wfg1HandWorked) {
  // y = (0.5, 0.5, 0.87, 0.35). t1 s_linear(., 0.35) on the distance: 0.87 -> 0.52 / 0.65 =
  // 0.8, 0.35 -> 0. t2 b_flat(., 0.8, 0.75, 0.85): 0.8 lies in the flat [0.75, 0.85] -> 0.8; 0 ->
  // 0.8 - 0.8 (0.75 - 0) / 0.75 = 0. t3 b_poly(., 0.02): 0.5^0.02, 0.5^0.02, 0.8^0.02, 0.
  // t4 r_sum with weights 2i: t1 = (2 + 4) 0.5^0.02 / 6, t2 = 6 * 0.8^0.02 / (6 + 8).
  // x1 = max(t2, 1)(t1 - 0.5) + 0.5 = t1; f1 = t2 + 2 (1 - cos(x1 pi/2)),
  // f2 = t2 + 4 (1 - x1 - cos(10 pi x1 + pi/2) / (10 pi)).
  const Vector f = f_of(1, 2, 2, 2, {1.0, 2.0, 6 * 0.87, 8 * 0.35});
  const double x1 = std::pow(0.5, 0.02), t2 = 6.0 * std::pow(0.8, 0.02) / 14.0;
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0], t2 + 2.0 * (1.0 - std::cos(x1 * pi / 2)), 1e-12);
  EXPECT_NEAR(f[1], t2 + 4.0 * (1.0 - x1 - std::cos(10 * pi * x1 + pi / 2) / (10 * pi)), 1e-12);
}

TEST(Wfg, Wfg2AndWfg3HandWorked) {
  // WFG2, l = 4: y = (0.5, 0.5 | 0.35, 0.35 + 0.65 * 0.3, 0.35, 0.35). s_linear: (0, 0.3, 0, 0).
  // r_nonsep of the pairs, degree 2: (a + b + 2|a - b|) / 3 = 0.9 / 3 = 0.3, and 0. t2 =
  // r_sum(0.3, 0) = 0.15, t1 = r_sum(0.5, 0.5) = 0.5, x1 = 0.5. h1 = 1 - cos(pi/4),
  // h2 = disc = 1 - 0.5 cos^2(5 * 0.5 * pi) = 1. f = (0.15 + 2 - sqrt 2, 0.15 + 4).
  const Vector f2 = f_of(2, 2, 2, 4, {1.0, 2.0, 6 * 0.35, 8 * (0.35 + 0.65 * 0.3), 3.5, 4.2});
  EXPECT_NEAR(f2[0], 2.15 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(f2[1], 4.15, 1e-12);
  // WFG3, M = 3, k = 4, l = 2: y = (1, 1, 1, 1 | a, a) with a = 0.35 + 0.65 * 0.15 = 0.4475:
  // s_linear -> 0.15, 0.15; r_nonsep -> 0.3 / 3 = 0.1 = t3. t1 = t2 = 1. x1 = max(0.1, 1) 0.5 +
  // 0.5 = 1; x2 = max(0.1, A2 = 0) 0.5 + 0.5 = 0.55. Linear: h = (x1 x2, x1 (1 - x2), 1 - x1)
  // = (0.55, 0.45, 0); f = 0.1 + (2, 4, 6) h = (1.2, 1.9, 0.1).
  const Vector f3 = f_of(3, 3, 4, 2, {2, 4, 6, 8, 10 * 0.4475, 12 * 0.4475});
  EXPECT_NEAR(f3[0], 1.2, 1e-12);
  EXPECT_NEAR(f3[1], 1.9, 1e-12);
  EXPECT_NEAR(f3[2], 0.1, 1e-12);
}

TEST(Wfg, Wfg4To6HandWorked) {
  // WFG4: s_multi(y, 30, 10, 0.35) is 0 at 0.35 and 1 at 0 (|y - C| / (2(floor(C - y) + C)) =
  // 0.5: (1 + cos 0 + 40 * 0.25) / 12). y = (0.35, 0 | 0.35, 0.35): t1 = r_sum(0, 1) = 0.5,
  // t2 = 0; concave: f = (2 sin(pi/4), 4 cos(pi/4)) = (sqrt 2, 2 sqrt 2).
  const Vector f4 = f_of(4, 2, 2, 2, {0.7, 0.0, 2.1, 2.8});
  EXPECT_NEAR(f4[0], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(f4[1], 2.0 * std::sqrt(2.0), 1e-12);
  // WFG5: s_decept(y, 0.35, 0.001, 0.05) is 0 at 0.35 and 0.05 (C) at 0 and 1:
  // at 0: 1 + 0.349 (-(1 - 0.05 + 0.349 / 0.001) / 0.349 + 1000) = 1 - 349.95 + 349 = 0.05.
  // y = (0, 0.35 | 0.35, 0): values (0.05, 0, 0, 0.05); t1 = t2 = 0.025; x1 = 0.025.
  const Vector f5 = f_of(5, 2, 2, 2, {0.0, 1.4, 2.1, 0.0});
  EXPECT_NEAR(f5[0], 0.025 + 2 * std::sin(0.025 * pi / 2), 1e-12);
  EXPECT_NEAR(f5[1], 0.025 + 4 * std::cos(0.025 * pi / 2), 1e-12);
  // WFG6: y = (0.2, 0.6 | 0.35, 0.675), s_linear distance -> (0, 0.5). t1 = r_nonsep((0.2, 0.6),
  // 2) = (0.8 + 2 * 0.4) / 3 = 1.6 / 3, t2 = r_nonsep((0, 0.5), 2) = (0.5 + 1) / 3 = 0.5.
  const Vector f6 = f_of(6, 2, 2, 2, {0.4, 2.4, 2.1, 8 * 0.675});
  const double x1 = 1.6 / 3.0;
  EXPECT_NEAR(f6[0], 0.5 + 2 * std::sin(x1 * pi / 2), 1e-12);
  EXPECT_NEAR(f6[1], 0.5 + 4 * std::cos(x1 * pi / 2), 1e-12);
}

TEST(Wfg, Wfg7To9HandWorked) {
  // b_param(y, u, 0.98/49.98, 0.02, 50) = y^(0.02 + 1.96 u) for u < 0.5 and y^1 at u = 0.5.
  // WFG7: y = (0.3, 0.8 | 0.35, 0.35). y1's bias u = mean(0.8, 0.35, 0.35) = 0.5: unchanged;
  // y2's u = 0.35: 0.8^0.706. Distance -> 0. t1 = (0.3 + 0.8^0.706) / 2, t2 = 0.
  const Vector f7 = f_of(7, 2, 2, 2, {0.6, 3.2, 2.1, 2.8});
  const double t7 = (0.3 + std::pow(0.8, 0.706)) / 2;
  EXPECT_NEAR(f7[0], 2 * std::sin(t7 * pi / 2), 1e-12);
  EXPECT_NEAR(f7[1], 4 * std::cos(t7 * pi / 2), 1e-12);
  // WFG8: y = (0.5, 0.5 | 0.35, 1). y3's u = mean(0.5, 0.5) = 0.5: unchanged, s_linear -> 0. y4's
  // u = mean(0.5, 0.5, 0.35) = 0.45: 1^0.902 = 1, s_linear -> 1. t1 = 0.5, t2 = 0.5.
  const Vector f8 = f_of(8, 2, 2, 2, {1.0, 2.0, 2.1, 8.0});
  EXPECT_NEAR(f8[0], 0.5 + std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(f8[1], 0.5 + 2 * std::sqrt(2.0), 1e-12);
  // ... and with y4 = 0.35^(1/0.902) the bias gives 0.35 -> t2 = 0: on the front.
  const Vector f8o = f_of(8, 2, 2, 2, {1.0, 2.0, 2.1, 8 * std::pow(0.35, 1 / 0.902)});
  EXPECT_NEAR(f8o[0], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(f8o[1], 2 * std::sqrt(2.0), 1e-12);
  // WFG9: y = (0.5, 0.5 | 0.5, 0.5): every bias source u = 0.5, so t1 leaves y. Position:
  // s_decept(0.5, 0.35, 0.001, 0.05) = 1 + 0.149 (-(0.95 + 0.649 / 0.001) / 0.649 + 1000) = p;
  // distance: s_multi(0.5, 30, 95, 0.35) with r = 0.15 / (2 (floor(-0.15) + 0.35)) = -0.15 / 1.3:
  // q = (1 + cos(122 pi (0.5 - r)) + 380 r^2) / 97. r_nonsep of two equal values, degree 2: 2v/3.
  const Vector f9 = f_of(9, 2, 2, 2, {1.0, 2.0, 3.0, 4.0});
  const double p = 1 + 0.149 * (-(0.95 + 0.649 / 0.001) / 0.649 + 1000);
  const double r = -0.15 / 1.3;
  const double q = (1 + std::cos(122 * pi * (0.5 - r)) + 380 * r * r) / 97;
  const double t1 = 2 * p / 3, t2 = 2 * q / 3;
  EXPECT_NEAR(f9[0], t2 + 2 * std::sin(t1 * pi / 2), 1e-12);
  EXPECT_NEAR(f9[1], t2 + 4 * std::cos(t1 * pi / 2), 1e-12);
}

// The optimal distance variables put every WFG on its analytic front: concave WFG4-9 on the
// sphere sum (f_m / 2m)^2 = 1; WFG1-3 on their shapes at x = t (t_M = 0).
TEST(Wfg, OptimalPointsLandOnTheAnalyticFront) {
  Rng rng(7);
  for (std::size_t m : {2u, 3u, 5u}) {
    const std::size_t k = 2 * (m - 1), l = 6;
    for (int v = 1; v <= 9; ++v) {
      auto p = wfg(v, m, k, l);
      for (int trial = 0; trial < 20; ++trial) {
        Vector pos(k);
        for (std::size_t i = 0; i < k; ++i) pos[i] = rng.uniform(0.0, 2.0 * double(i + 1));
        const Vector z = wfg_optimal_point(v, m, pos, l);
        for (std::size_t i = 0; i < k; ++i) EXPECT_EQ(z[i], pos[i]);
        if (v <= 7) {
          for (std::size_t i = k; i < k + l; ++i)
            EXPECT_NEAR(z[i], 2.0 * double(i + 1) * 0.35, 1e-12);
        }
        const Vector f = p->evaluate(z).objectives;
        if (v >= 4) {
          double s = 0;
          for (std::size_t j = 0; j < m; ++j) s += std::pow(f[j] / (2.0 * double(j + 1)), 2);
          EXPECT_NEAR(s, 1.0, 1e-9) << "wfg" << v << " M " << m;
          continue;
        }
        // WFG1-3: the last objective fixes x1 (WFG1: mixed is monotone, WFG2: read through
        // f1 when M = 2, WFG3: f_M = 2M (1 - x1)); check f_M against h_M(x1) from f_1..f_{M-1}
        // where that is simple: M = 2.
        if (m != 2) continue;
        const double x1 = std::acos(1 - f[0] / 2) * 2 / pi;  // convex h1 = 1 - cos(x1 pi/2)
        if (v == 1) {
          EXPECT_NEAR(f[1], 4 * (1 - x1 - std::cos(10 * pi * x1 + pi / 2) / (10 * pi)), 1e-9);
        }
        if (v == 2) {
          EXPECT_NEAR(f[1], 4 * (1 - x1 * std::pow(std::cos(5 * pi * x1), 2)), 1e-9);
        }
        if (v == 3) {
          EXPECT_NEAR(f[0] / 2 + f[1] / 4, 1.0, 1e-12);  // linear: x1 + (1 - x1)
        }
      }
    }
  }
}

// Each true-front sample: mutually non-dominated, in the box [0, 2m] (WFG3 with M >= 3: up to
// 2m + 1, since t_M > 0 adds up to 1), and no point of the problem is clearly better than any
// of it (random decision vectors, and optimal ones with random positions).
TEST(Wfg, TrueFrontsAreNonDominatedAndUnbeaten) {
  Rng rng(11);
  for (std::size_t m : {2u, 3u}) {
    const std::size_t k = 2 * (m - 1), l = 4;
    for (int v = 1; v <= 9; ++v) {
      auto p = wfg(v, m, k, l);
      const auto front = p->true_front(200);
      ASSERT_GE(front.size(), 100u) << "wfg" << v << " M " << m;
      ASSERT_LE(front.size(), 200u) << "wfg" << v << " M " << m;
      EXPECT_EQ(nondominated(front).size(), front.size());
      for (auto& f : front)
        for (std::size_t j = 0; j < m; ++j) {
          EXPECT_GE(f[j], -1e-12);
          EXPECT_LE(f[j], 2.0 * double(j + 1) + 1.0 + 1e-12);
        }
      const auto lo = p->lower(), hi = p->upper();
      for (int trial = 0; trial < 3000; ++trial) {
        Vector z(k + l);
        for (std::size_t i = 0; i < z.size(); ++i) z[i] = rng.uniform(lo[i], hi[i]);
        if (trial % 2) z = wfg_optimal_point(v, m, Vector(z.begin(), z.begin() + k), l);
        const Vector f = p->evaluate(z).objectives;
        for (auto& t : front)
          ASSERT_FALSE(clearly_dominates(f, t, 1e-6))
              << "wfg" << v << " M " << m << ": an evaluated point beats the true front";
      }
    }
  }
}

// WFG3's front with 3 objectives is more than the degenerate line x2 = 0.5 (Ishibuchi et al.
// 2016): (1.2, 1.9, 0.1), hand-worked above, is not dominated by the line (x, 2x, 6 - 6x), which
// needs 6 - 6x <= 0.1 (x >= 0.983) and 2x <= 1.9 (x <= 0.95) at once, and the sample has a point
// near it.
TEST(Wfg, Wfg3FrontIsNotOnlyTheDegenerateLine) {
  auto p = wfg(3, 3, 4, 2);
  const Vector off{1.2, 1.9, 0.1};
  for (double x = 0; x <= 1.0; x += 1e-4)
    EXPECT_FALSE(clearly_dominates({2 * x * 0.5, 4 * x * 0.5, 6 * (1 - x)}, off, 0.0));
  const auto front = p->true_front(500);
  double nearest = INFINITY;
  std::size_t off_line = 0;
  for (auto& f : front) {
    nearest = std::min(nearest, std::hypot(f[0] - off[0], f[1] - off[1], f[2] - off[2]));
    if (std::abs(f[1] - 2 * f[0]) > 1e-9) ++off_line;
  }
  EXPECT_LT(nearest, 0.1);
  EXPECT_GT(off_line, front.size() / 2);
  // With 2 objectives it is the line f1/2 + f2/4 = 1.
  for (auto& f : wfg(3, 2)->true_front(50)) EXPECT_NEAR(f[0] / 2 + f[1] / 4, 1.0, 1e-12);
}

TEST(Wfg, ConcaveFrontsAreTheScaledSphereAndDeterministic) {
  for (int v = 4; v <= 9; ++v) {
    const auto front = wfg(v, 3)->true_front(91);
    EXPECT_EQ(front.size(), 91u);  // Das-Dennis H = 12
    for (auto& f : front)
      EXPECT_NEAR(std::pow(f[0] / 2, 2) + std::pow(f[1] / 4, 2) + std::pow(f[2] / 6, 2), 1.0,
                  1e-12);
  }
  EXPECT_EQ(wfg(2, 3)->true_front(300), wfg(2, 3)->true_front(300));
  EXPECT_EQ(wfg(3, 4)->true_front(300), wfg(3, 4)->true_front(300));
}

}  // namespace
}  // namespace gaitlab
