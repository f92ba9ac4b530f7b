#include "optimisers/operators.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "test_problems.hpp"

namespace gaitlab {
namespace {

const Vector kLo = {-1.0, 0.0, 5.0, -10.0};
const Vector kHi = {1.0, 10.0, 5.5, 10.0};

bool inside(const Vector& x, const Vector& lo, const Vector& hi) {
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= lo[i] && x[i] <= hi[i])) return false;
  return true;
}

TEST(Sbx, ChildrenStayInsideBoundsEvenFromParentsAtTheBounds) {
  Rng rng(11);
  for (int trial = 0; trial < 20000; ++trial) {
    Vector a(4), b(4);
    for (std::size_t i = 0; i < 4; ++i) {
      // A third of parents sit exactly on a bound, where an unbounded SBX would overshoot.
      const std::uint64_t k = rng.below(3);
      a[i] = k == 0 ? kLo[i] : k == 1 ? kHi[i] : rng.uniform(kLo[i], kHi[i]);
      b[i] = rng.uniform(kLo[i], kHi[i]);
    }
    const double eta = trial % 2 ? 2.0 : 20.0;
    auto [c1, c2] = sbx_crossover(a, b, kLo, kHi, eta, 1.0, rng);
    ASSERT_TRUE(inside(c1, kLo, kHi)) << "trial " << trial;
    ASSERT_TRUE(inside(c2, kLo, kHi)) << "trial " << trial;
  }
}

TEST(Sbx, ReproducesUnderTheSameSeed) {
  const Vector a = {0.5, 1.0, 5.1, -3.0}, b = {-0.5, 9.0, 5.4, 7.0};
  Rng r1(5), r2(5), r3(6);
  const auto x = sbx_crossover(a, b, kLo, kHi, 20, 0.9, r1);
  const auto y = sbx_crossover(a, b, kLo, kHi, 20, 0.9, r2);
  EXPECT_TRUE(test::same_bits(x.first, y.first));
  EXPECT_TRUE(test::same_bits(x.second, y.second));
  EXPECT_EQ(r1.state(), r2.state());
  // A different seed gives different children (the operator really is random).
  bool differs = false;
  for (int i = 0; i < 5 && !differs; ++i) {
    const auto z = sbx_crossover(a, b, kLo, kHi, 20, 0.9, r3);
    differs = !test::same_bits(z.first, x.first);
  }
  EXPECT_TRUE(differs);
}

TEST(Sbx, NoCrossoverCopiesParents) {
  const Vector a = {0.5, 1.0, 5.1, -3.0}, b = {-0.5, 9.0, 5.4, 7.0};
  Rng rng(1);
  const auto [c1, c2] = sbx_crossover(a, b, kLo, kHi, 20, 0.0, rng);
  EXPECT_EQ(c1, a);
  EXPECT_EQ(c2, b);
  const auto [d1, d2] = sbx_crossover(a, a, kLo, kHi, 20, 1.0, rng);  // identical parents
  EXPECT_EQ(d1, a);
  EXPECT_EQ(d2, a);
}

TEST(Sbx, CrossesAboutHalfTheVariablesAndKeepsTheGeneSetPerVariable) {
  // Far from bounds with eta large, children lie close to the parents; per variable either both
  // children copy (no cross: c1 = a, c2 = b) or they are spread symmetrically-ish around the mean.
  const Vector lo(1000, -100.0), hi(1000, 100.0);
  Vector a(1000, -1.0), b(1000, 1.0);
  Rng rng(3);
  const auto [c1, c2] = sbx_crossover(a, b, lo, hi, 20, 1.0, rng);
  std::size_t crossed = 0;
  for (std::size_t i = 0; i < 1000; ++i) {
    const bool copied = c1[i] == a[i] && c2[i] == b[i];
    if (!copied) {
      ++crossed;
      EXPECT_NEAR(c1[i] + c2[i], 0.0, 1e-9);  // far from bounds: beta_q equal on both sides
    }
  }
  EXPECT_NEAR(double(crossed), 500.0, 5 * std::sqrt(250.0));  // Binomial(1000, 0.5)
}

TEST(PolynomialMutation, StaysInsideBoundsAndReproduces) {
  Rng rng(9);
  for (int trial = 0; trial < 20000; ++trial) {
    Vector x = {kLo[0], kHi[1], rng.uniform(kLo[2], kHi[2]), rng.uniform(kLo[3], kHi[3])};
    polynomial_mutation(x, kLo, kHi, trial % 2 ? 1.0 : 20.0, 1.0, rng);
    ASSERT_TRUE(inside(x, kLo, kHi)) << "trial " << trial;
  }
  Vector x1 = {0.1, 2.0, 5.2, 0.0}, x2 = x1;
  Rng r1(4), r2(4);
  polynomial_mutation(x1, kLo, kHi, 20, 0.5, r1);
  polynomial_mutation(x2, kLo, kHi, 20, 0.5, r2);
  EXPECT_TRUE(test::same_bits(x1, x2));
  EXPECT_NE(x1, (Vector{0.1, 2.0, 5.2, 0.0}));
}

TEST(PolynomialMutation, ZeroProbabilityAndFixedGenesAreUntouched) {
  Rng rng(2);
  Vector x = {0.1, 2.0, 5.2, 0.0};
  polynomial_mutation(x, kLo, kHi, 20, 0.0, rng);
  EXPECT_EQ(x, (Vector{0.1, 2.0, 5.2, 0.0}));
  Vector y = {3.0};
  polynomial_mutation(y, {3.0}, {3.0}, 20, 1.0, rng);
  EXPECT_EQ(y[0], 3.0);
}

TEST(UniformCrossover, ChildrenAreComplementaryGeneByGene) {
  Vector a(200), b(200);
  for (std::size_t i = 0; i < 200; ++i) {
    a[i] = double(i);
    b[i] = -double(i) - 1;
  }
  Rng rng(8);
  const auto [c1, c2] = uniform_crossover(a, b, rng);
  std::size_t from_a = 0;
  for (std::size_t i = 0; i < 200; ++i) {
    ASSERT_TRUE((c1[i] == a[i] && c2[i] == b[i]) || (c1[i] == b[i] && c2[i] == a[i]));
    from_a += c1[i] == a[i];
  }
  EXPECT_GT(from_a, 50u);  // a fair coin: Binomial(200, 0.5), 50 is > 7 sigma below the mean
  EXPECT_LT(from_a, 150u);
}

TEST(UniformReset, IntegerGenesCoverTheirIntegersRealGenesStayInBounds) {
  const Vector lo = {0.0, -0.5, 0.0}, hi = {10.0, 2.5, 1.0};
  const std::vector<bool> integer = {true, true, false};
  Rng rng(12);
  std::set<double> seen0, seen1;
  for (int t = 0; t < 5000; ++t) {
    Vector x = {5.0, 1.0, 0.5};
    uniform_reset_mutation(x, lo, hi, integer, 1.0, rng);
    ASSERT_EQ(x[0], std::round(x[0]));
    ASSERT_EQ(x[1], std::round(x[1]));
    ASSERT_TRUE(inside(x, lo, hi));
    seen0.insert(x[0]);
    seen1.insert(x[1]);
  }
  EXPECT_EQ(seen0.size(), 11u);  // 0..10, both ends included
  EXPECT_THAT(seen1, ::testing::ElementsAre(0.0, 1.0, 2.0));
}

TEST(UniformReset, MutatesAboutOneGeneInN) {
  Rng rng(13);
  const std::size_t n = 10;
  std::size_t changed = 0;
  for (int t = 0; t < 2000; ++t) {
    Vector x(n, -1.0);
    uniform_reset_mutation(x, Vector(n, 0.0), Vector(n, 1.0), std::vector<bool>(n, false),
                           1.0 / double(n), rng);
    for (double v : x) changed += v != -1.0;
  }
  EXPECT_NEAR(double(changed), 2000.0, 5 * std::sqrt(2000 * 0.9));  // Binomial(20000, 0.1)
}

TEST(Repair, RoundsIntegerGenesAndClamps) {
  Vector x = {2.6, 11.0, -0.7, 3.49, -4.0};
  repair(x, {0, 0, -0.5, 0, -3.5}, {10, 10, 1, 10, 3.5}, {true, false, true, true, true});
  EXPECT_THAT(x, ::testing::ElementsAre(3.0, 10.0, 0.0, 3.0, -3.0));
}

TEST(CrowdedTournament, LowerRankThenLargerCrowdingWins) {
  Rng rng(1);
  for (int t = 0; t < 100; ++t) EXPECT_EQ(crowded_tournament(0, 1, {1, 0}, {5.0, 1.0}, rng), 1u);
  for (int t = 0; t < 100; ++t) EXPECT_EQ(crowded_tournament(1, 0, {1, 0}, {5.0, 1.0}, rng), 1u);
  for (int t = 0; t < 100; ++t) EXPECT_EQ(crowded_tournament(0, 1, {0, 0}, {0.5, 2.0}, rng), 1u);
  std::size_t zero = 0;
  for (int t = 0; t < 1000; ++t) zero += crowded_tournament(0, 1, {0, 0}, {1.0, 1.0}, rng) == 0;
  EXPECT_GT(zero, 400u);  // ties: coin flip
  EXPECT_LT(zero, 600u);
}

TEST(TournamentPairs, DebsBlocksOfFourFromTwoPermutations) {
  Rng rng(3);
  for (std::size_t n : {2u, 4u, 6u, 8u, 10u, 100u}) {
    const auto pairs = tournament_pairs(n, rng);
    ASSERT_EQ(pairs.size(), n);
    // Tournaments from the first permutation: in each full block of four the first two, and in
    // a half block (n % 4 == 2) the first one. They must cover every index once, as must the rest.
    std::vector<int> first(n, 0), second(n, 0);
    for (std::size_t t = 0; t < n; ++t) {
      const bool from_p = t < n / 4 * 4 ? t % 4 < 2 : t == n / 4 * 4;
      auto& seen = from_p ? first : second;
      EXPECT_NE(pairs[t].first, pairs[t].second) << "n " << n << " tournament " << t;
      ++seen[pairs[t].first];
      ++seen[pairs[t].second];
    }
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(first[i], 1) << "n " << n << " index " << i;
      EXPECT_EQ(second[i], 1) << "n " << n << " index " << i;
    }
  }
  EXPECT_THROW(tournament_pairs(5, rng), std::invalid_argument);
  EXPECT_THROW(tournament_pairs(0, rng), std::invalid_argument);
}

TEST(TournamentPairs, AllMatchingsOfFourAppear) {
  // Four individuals split into two tournaments three ways; uniform permutations give each
  // about a third of the time.
  Rng rng(8);
  std::vector<int> count(3, 0);
  const int draws = 3000;
  for (int t = 0; t < draws; ++t) {
    const auto pairs = tournament_pairs(4, rng);
    const std::size_t partner_of_0 = pairs[0].first == 0    ? pairs[0].second
                                     : pairs[0].second == 0 ? pairs[0].first
                                     : pairs[1].first == 0  ? pairs[1].second
                                                            : pairs[1].first;
    ++count[partner_of_0 - 1];
  }
  for (int c : count) EXPECT_NEAR(c, draws / 3.0, 5 * std::sqrt(draws * (1.0 / 3) * (2.0 / 3)));
}

TEST(MatingSelection, WinnersFollowTheCrowdedComparison) {
  // Ranks 0..7 all distinct: a tournament's winner is the lower index, so index 0 wins both of
  // its tournaments and index 7 none.
  Rng rng(12);
  const std::vector<std::size_t> rank = {0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> crowding(8, 1.0);
  Rng replay = rng;
  const auto pairs = tournament_pairs(8, replay);
  const auto winners = mating_selection(rank, crowding, rng);
  ASSERT_EQ(winners.size(), 8u);
  for (std::size_t t = 0; t < 8; ++t)
    EXPECT_EQ(winners[t], std::min(pairs[t].first, pairs[t].second));
  EXPECT_EQ(std::count(winners.begin(), winners.end(), 0u), 2);
  EXPECT_EQ(std::count(winners.begin(), winners.end(), 7u), 0);
}

TEST(Roulette, FrequenciesProportionalToWeights) {
  Rng rng(21);
  const std::vector<double> w = {1.0, 0.0, 3.0, 6.0};
  std::vector<double> count(4, 0.0);
  const int n = 100000;
  for (int t = 0; t < n; ++t) ++count[roulette(w, rng)];
  EXPECT_EQ(count[1], 0.0);
  for (std::size_t i : {0u, 2u, 3u}) {
    const double p = w[i] / 10.0;
    EXPECT_NEAR(count[i] / n, p, 5 * std::sqrt(p * (1 - p) / n)) << "index " << i;
  }
}

TEST(Roulette, RejectsBadWeightsNamingTheValue) {
  Rng rng(1);
  try {
    roulette({1.0, -2.0}, rng);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("-2.0"));
  }
  EXPECT_THROW(roulette({0.0, 0.0}, rng), std::invalid_argument);
  EXPECT_THROW(roulette({}, rng), std::invalid_argument);
}

TEST(UniformPoint, InsideBoxAndIntegral) {
  Rng rng(4);
  for (int t = 0; t < 1000; ++t) {
    const Vector x = uniform_point({0, -3}, {10, 3.5}, {true, false}, rng);
    ASSERT_EQ(x[0], std::round(x[0]));
    ASSERT_TRUE(inside(x, {0, -3}, {10, 3.5}));
  }
}

}  // namespace
}  // namespace gaitlab
