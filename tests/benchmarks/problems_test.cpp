#include "benchmarks/problems.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/indicators.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"

namespace gaitlab {
namespace {

constexpr double pi = std::numbers::pi;

Vector eval(const std::string& name, const Vector& x, std::size_t m = 0) {
  return make_benchmark(name, m)->evaluate(x).objectives;
}

// x = (x1, rest, rest, ...) of length n.
Vector point(std::size_t n, double x1, double rest) {
  Vector x(n, rest);
  x[0] = x1;
  return x;
}

bool mutually_nondominated(const std::vector<Vector>& s) {
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (i == j) continue;
      bool weak = true;
      for (std::size_t c = 0; c < s[i].size(); ++c) weak = weak && s[i][c] <= s[j][c];
      if (weak) return false;
    }
  return true;
}

TEST(Registry, NamesDimensionsAndErrors) {
  EXPECT_EQ(benchmark_names().size(), 25u);  // 5 ZDT, 7 DTLZ, 9 WFG, 4 constrained
  EXPECT_EQ(make_benchmark("zdt1")->dimension(), 30u);
  EXPECT_EQ(make_benchmark("ZDT4")->dimension(), 10u);
  EXPECT_EQ(make_benchmark("zdt6")->dimension(), 10u);
  EXPECT_EQ(make_benchmark("dtlz1")->dimension(), 7u);      // 3 + 5 - 1
  EXPECT_EQ(make_benchmark("dtlz2", 5)->dimension(), 14u);  // 5 + 10 - 1
  EXPECT_EQ(make_benchmark("dtlz7")->dimension(), 22u);     // 3 + 20 - 1
  EXPECT_EQ(make_benchmark("dtlz3", 4)->objectives().size(), 4u);
  EXPECT_EQ(make_benchmark("zdt2")->objectives()[1].name, "f2");
  EXPECT_EQ(make_benchmark("zdt2")->objectives()[1].unit, "-");
  EXPECT_EQ(make_benchmark("dtlz2")->variable_names()[11], "x11");
  try {
    make_benchmark("zdt5");
    FAIL() << "zdt5 accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("'zdt5'"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("zdt1, zdt2, zdt3, zdt4, zdt6, dtlz1"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("dtlz7"));
  }
  EXPECT_THROW(make_benchmark("zdt1", 3), InputError);
  EXPECT_THROW(make_benchmark("dtlz2", 1), InputError);
  EXPECT_THROW(make_benchmark("zdt1")->evaluate(Vector(29, 0.0)), InputError);
}

TEST(Zdt, Bounds) {
  auto z4 = make_benchmark("zdt4");
  EXPECT_EQ(z4->lower()[0], 0.0);
  EXPECT_EQ(z4->upper()[0], 1.0);
  EXPECT_EQ(z4->lower()[1], -5.0);
  EXPECT_EQ(z4->upper()[9], 5.0);
  auto z1 = make_benchmark("zdt1");
  EXPECT_EQ(z1->lower()[5], 0.0);
  EXPECT_EQ(z1->upper()[29], 1.0);
}

TEST(Zdt, HandComputedPoints) {
  // ZDT1: g = 1 + 9 sum/29, f2 = g (1 - sqrt(f1/g)).
  EXPECT_THAT(eval("zdt1", point(30, 0.25, 0.0)), ::testing::ElementsAre(0.25, 0.5));
  auto f = eval("zdt1", point(30, 1.0, 1.0));  // g = 10
  EXPECT_NEAR(f[1], 10.0 * (1.0 - std::sqrt(0.1)), 1e-12);
  // ZDT2: f2 = g (1 - (f1/g)^2).
  EXPECT_NEAR(eval("zdt2", point(30, 0.5, 0.0))[1], 0.75, 1e-15);
  EXPECT_NEAR(eval("zdt2", point(30, 0.5, 1.0))[1], 10.0 * (1.0 - 0.0025), 1e-12);
  // ZDT3 at f1 = 0.25: 1 - 0.5 - 0.25 sin(2.5 pi) = 0.25.
  EXPECT_NEAR(eval("zdt3", point(30, 0.25, 0.0))[1], 0.25, 1e-15);
  // ZDT4: g = 1 + 10*9 + sum(x^2 - 10 cos(4 pi x)); x_i = 0 gives 1, x_i = 1 gives 10.
  EXPECT_NEAR(eval("zdt4", point(10, 0.25, 0.0))[1], 0.5, 1e-12);
  EXPECT_NEAR(eval("zdt4", point(10, 0.25, 1.0))[1], 10.0 * (1.0 - std::sqrt(0.025)), 1e-10);
  // ZDT6 at x1 = 1/12: sin(pi/2) = 1, f1 = 1 - exp(-1/3); g = 1 at x_i = 0, 10 at x_i = 1.
  f = eval("zdt6", point(10, 1.0 / 12.0, 0.0));
  const double f1 = 1.0 - std::exp(-1.0 / 3.0);
  EXPECT_NEAR(f[0], f1, 1e-15);
  EXPECT_NEAR(f[1], 1.0 - f1 * f1, 1e-15);
  EXPECT_NEAR(eval("zdt6", point(10, 1.0 / 12.0, 1.0))[1], 10.0 * (1.0 - f1 * f1 / 100.0), 1e-12);
}

TEST(Zdt, TrueFrontsSatisfyTheirEquations) {
  for (const char* name : {"zdt1", "zdt4"}) {
    auto front = make_benchmark(name)->true_front(101);
    ASSERT_EQ(front.size(), 101u);
    EXPECT_EQ(front.front()[0], 0.0);
    EXPECT_EQ(front.back()[0], 1.0);
    for (std::size_t i = 0; i < front.size(); ++i) {
      EXPECT_NEAR(front[i][0], i / 100.0, 1e-15);  // uniform in f1
      EXPECT_NEAR(front[i][1], 1.0 - std::sqrt(front[i][0]), 1e-15);
    }
  }
  for (auto& p : make_benchmark("zdt2")->true_front(50))
    EXPECT_NEAR(p[1], 1.0 - p[0] * p[0], 1e-15);
  auto z6 = make_benchmark("zdt6")->true_front(50);
  // Published minimum of ZDT6's f1 (Zitzler et al. 2000 front: f1 in [0.2807753191, 1]).
  EXPECT_NEAR(z6.front()[0], 0.2807753191, 1e-9);
  EXPECT_EQ(z6.back()[0], 1.0);
  for (auto& p : z6) EXPECT_NEAR(p[1], 1.0 - p[0] * p[0], 1e-15);
  // No x1 reaches a smaller f1 than the front's (dense scan of the first hump).
  for (int i = 0; i <= 100000; ++i) {
    const double x = i / 600000.0;
    EXPECT_GE(1.0 - std::exp(-4.0 * x) * std::pow(std::sin(6.0 * pi * x), 6),
              z6.front()[0] - 1e-15);
  }
}

TEST(Zdt, OptimalDecisionVectorsGiveTheFront) {
  // x_i = 0 (i >= 2) gives g = g_min = 1 for ZDT1-4; the objectives then lie on the front.
  for (const char* name : {"zdt1", "zdt2", "zdt3", "zdt4"}) {
    auto p = make_benchmark(name);
    for (auto& f : p->true_front(20)) {
      auto got = p->evaluate(point(p->dimension(), f[0], 0.0)).objectives;
      EXPECT_NEAR(got[0], f[0], 1e-15) << name;
      EXPECT_NEAR(got[1], f[1], 1e-14) << name;
    }
  }
}

TEST(Zdt, Zdt3FrontIsItsFiveNonDominatedPieces) {
  auto h = [](double t) { return 1.0 - std::sqrt(t) - t * std::sin(10.0 * pi * t); };
  const auto front = make_benchmark("zdt3")->true_front(1000);
  ASSERT_EQ(front.size(), 1000u);
  EXPECT_TRUE(mutually_nondominated(front));
  for (auto& p : front) EXPECT_NEAR(p[1], h(p[0]), 1e-15);
  // Pieces: split at gaps in f1 wider than 0.05. Published ends (Deb, Multi-Objective
  // Optimization Using Evolutionary Algorithms, 2001): [0, 0.0830015349], (0.1822287280,
  // 0.2577623634], (0.4093136748, 0.4538821041], (0.6183967944, 0.6525117038],
  // (0.8233317983, 0.8518328654].
  const double starts[] = {0.0, 0.1822287280, 0.4093136748, 0.6183967944, 0.8233317983};
  const double ends[] = {0.0830015349, 0.2577623634, 0.4538821041, 0.6525117038, 0.8518328654};
  std::vector<std::pair<double, double>> pieces{{front[0][0], front[0][0]}};
  for (std::size_t i = 1; i < front.size(); ++i) {
    if (front[i][0] - front[i - 1][0] > 0.05) pieces.push_back({front[i][0], front[i][0]});
    pieces.back().second = front[i][0];
  }
  ASSERT_EQ(pieces.size(), 5u);
  for (std::size_t j = 0; j < 5; ++j) {
    EXPECT_NEAR(pieces[j].second, ends[j], 1e-8) << j;
    EXPECT_GE(pieces[j].first, starts[j] - 1e-9) << j;
    EXPECT_LT(pieces[j].first, starts[j] + 0.002) << j;  // spacing ~0.3/1000 within a piece
  }
  // Independent check: no point of a dense scan of the whole curve dominates a front point.
  double run_min = 1e9;  // min of h over scanned t < f1 (front is sorted by f1)
  int k = 0;
  for (auto& p : front) {
    for (; k / 200000.0 < p[0]; ++k) run_min = std::min(run_min, h(k / 200000.0));
    EXPECT_GT(run_min, p[1]) << p[0];
  }
}

TEST(Dtlz, HandComputedPoints) {
  // DTLZ1 (M = 3): x_M = 0.5 gives g = 100 (5 + sum(0 - cos 0)) = 0.
  auto f = eval("dtlz1", Vector(7, 0.5));
  EXPECT_NEAR(f[0], 0.125, 1e-12);
  EXPECT_NEAR(f[1], 0.125, 1e-12);
  EXPECT_NEAR(f[2], 0.25, 1e-12);
  // x_M = 0: each term 0.25 - cos(-10 pi) = -0.75, g = 100 (5 - 3.75) = 125.
  Vector x{0.5, 0.5, 0, 0, 0, 0, 0};
  f = eval("dtlz1", x);
  EXPECT_NEAR(f[0] + f[1] + f[2], 0.5 * 126.0, 1e-9);
  // DTLZ2 (M = 3): theta = pi/4 twice: (1/2, 1/2, sqrt(1/2)); x_M = 0 gives g = 10/4.
  f = eval("dtlz2", Vector(12, 0.5));
  EXPECT_NEAR(f[0], 0.5, 1e-15);
  EXPECT_NEAR(f[1], 0.5, 1e-15);
  EXPECT_NEAR(f[2], std::sqrt(0.5), 1e-15);
  Vector x2(12, 0.0);
  x2[0] = x2[1] = 0.5;
  f = eval("dtlz2", x2);
  EXPECT_NEAR(f[2], 3.5 * std::sqrt(0.5), 1e-14);
  // DTLZ3 at x_M = 0.5: g = 0, same as DTLZ2.
  f = eval("dtlz3", Vector(12, 0.5));
  EXPECT_NEAR(f[2], std::sqrt(0.5), 1e-12);
  // DTLZ4: x1 = 1 -> theta_1 = pi/2; x2 = 0.5 -> 0.5^100 ~ 0: f = (0, 0, 1).
  Vector x4(12, 0.5);
  x4[0] = 1.0;
  f = eval("dtlz4", x4);
  EXPECT_NEAR(f[0], 0.0, 1e-15);
  EXPECT_NEAR(f[1], 0.0, 1e-15);
  EXPECT_NEAR(f[2], 1.0, 1e-15);
  // DTLZ5 with g = 0: theta_2 = pi/4 whatever x2; x1 = 0 -> (sqrt(1/2), sqrt(1/2), 0).
  Vector x5(12, 0.5);
  x5[0] = 0.0;
  x5[1] = 0.9;
  f = eval("dtlz5", x5);
  EXPECT_NEAR(f[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(f[1], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(f[2], 0.0, 1e-15);
  // DTLZ6: g = sum x^0.1 = 10 at x_M = 1; x1 = 1 -> f3 = (1 + g) sin(pi/2) = 11.
  Vector x6(12, 1.0);
  f = eval("dtlz6", x6);
  EXPECT_NEAR(f[2], 11.0, 1e-12);
  // DTLZ7 (M = 3): x_M = 0 -> g = 1; x1 = 1/6: u = (1/6)(1 + 1) = 1/3; x2 = 1/2: u = 0.
  Vector x7(22, 0.0);
  x7[0] = 1.0 / 6.0;
  x7[1] = 0.5;
  f = eval("dtlz7", x7);
  EXPECT_NEAR(f[0], 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(f[1], 0.5, 1e-15);
  EXPECT_NEAR(f[2], 2.0 * (3.0 - (1.0 / 3.0) / 2.0), 1e-14);
  // x_M = 1 -> g = 1 + 9 = 10; x1 = x2 = 0: f3 = 11 * 3.
  f = eval("dtlz7", Vector(22, 0.0));
  EXPECT_NEAR(f[2], 6.0, 1e-15);
  Vector x7b(22, 1.0);
  x7b[0] = x7b[1] = 0.0;
  EXPECT_NEAR(eval("dtlz7", x7b)[2], 33.0, 1e-12);
}

TEST(Dtlz, LatticeSizes) {
  EXPECT_EQ(make_benchmark("dtlz1")->true_front(100).size(), 91u);  // H = 12: C(14, 2) = 91
  EXPECT_EQ(make_benchmark("dtlz2", 2)->true_front(100).size(), 100u);
  EXPECT_EQ(make_benchmark("dtlz2", 4)->true_front(200).size(), 165u);  // H = 9: C(12, 3)
}

TEST(Dtlz, TrueFrontsSatisfyTheirEquations) {
  for (std::size_t m : {2u, 3u, 5u}) {
    for (auto& f : make_benchmark("dtlz1", m)->true_front(200)) {
      double s = 0;
      for (double c : f) {
        EXPECT_GE(c, 0.0);
        s += c;
      }
      EXPECT_NEAR(s, 0.5, 1e-14);
    }
    for (const char* name : {"dtlz2", "dtlz3", "dtlz4", "dtlz5", "dtlz6"}) {
      auto front = make_benchmark(name, m)->true_front(200);
      EXPECT_GE(front.size(), m);
      for (auto& f : front) {
        double s = 0;
        for (double c : f) {
          EXPECT_GE(c, -1e-15);
          s += c * c;
        }
        EXPECT_NEAR(s, 1.0, 1e-14) << name;
      }
    }
  }
  // DTLZ5/6 (M = 3) degenerate curve: f1 = f2 along it, 200 points, mutually non-dominated.
  auto curve = make_benchmark("dtlz5", 3)->true_front(200);
  ASSERT_EQ(curve.size(), 200u);
  for (auto& f : curve) EXPECT_NEAR(f[0], f[1], 1e-15);
  EXPECT_TRUE(mutually_nondominated(curve));
}

TEST(Dtlz, OptimalDecisionVectorsLieOnTheFront) {
  Rng rng(7);
  for (std::size_t m : {2u, 3u, 4u}) {
    for (int v = 1; v <= 7; ++v) {
      auto p = make_benchmark("dtlz" + std::to_string(v), m);
      Vector x(p->dimension());
      for (int trial = 0; trial < 20; ++trial) {
        for (std::size_t i = 0; i < x.size(); ++i)
          x[i] = i + 1 < m ? rng.uniform() : (v == 6 || v == 7 ? 0.0 : 0.5);  // g = g_min
        auto f = p->evaluate(x).objectives;
        double sum = 0, sq = 0;
        for (double c : f) {
          sum += c;
          sq += c * c;
        }
        if (v == 1) {
          EXPECT_NEAR(sum, 0.5, 1e-12);
        }
        if (v >= 2 && v <= 6) {
          EXPECT_NEAR(sq, 1.0, 1e-12) << v;
        }
        if (v == 7) {
          double u = 0;
          for (std::size_t i = 0; i + 1 < m; ++i) u += f[i] * (1.0 + std::sin(3.0 * pi * f[i]));
          EXPECT_NEAR(f[m - 1], 2.0 * m - u, 1e-12);
        }
        if ((v == 5 || v == 6) && m == 3) {
          EXPECT_NEAR(f[0], f[1], 1e-12);
        }
      }
    }
  }
}

TEST(Dtlz, Dtlz7FrontIsDisconnectedAndNonDominated) {
  auto p = make_benchmark("dtlz7", 3);
  const auto front = p->true_front(400);
  EXPECT_EQ(front.size(), 400u);  // 20 x 20 grid: the product construction leaves all of it
  EXPECT_TRUE(mutually_nondominated(front));
  for (auto& f : front) {
    const double u =
        f[0] * (1.0 + std::sin(3.0 * pi * f[0])) + f[1] * (1.0 + std::sin(3.0 * pi * f[1]));
    EXPECT_NEAR(f[2], 6.0 - u, 1e-14);
    for (int i = 0; i < 2; ++i) {
      // The two published intervals of DTLZ7's non-dominated f_i: [0, 0.2514], (0.6316, 0.8594].
      const bool first = f[i] >= 0.0 && f[i] <= 0.25142;
      const bool second = f[i] > 0.63159 && f[i] <= 0.85945;
      EXPECT_TRUE(first || second) << f[i];
    }
    // On the front: x = (f1, f2, 0, ..., 0) evaluates to the same point.
    Vector x(22, 0.0);
    x[0] = f[0];
    x[1] = f[1];
    auto got = p->evaluate(x).objectives;
    EXPECT_NEAR(got[2], f[2], 1e-13);
  }
  EXPECT_EQ(p->default_reference(), (Vector{1.1, 1.1, 6.1}));
  EXPECT_EQ(make_benchmark("dtlz2")->default_reference(), (Vector{1.1, 1.1, 1.1}));
}

}  // namespace
}  // namespace gaitlab
