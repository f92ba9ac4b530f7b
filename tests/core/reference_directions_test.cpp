#include "core/reference_directions.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.hpp"

namespace gaitlab {
namespace {

TEST(ReferenceDirections, DasDennisLatticeCountsSumsAndOrder) {
  EXPECT_EQ(das_dennis(3, 4).size(), 15u);  // C(6, 2)
  EXPECT_EQ(das_dennis(5, 3).size(), 35u);  // C(7, 4)
  EXPECT_EQ(das_dennis_count(3, 12), 91u);  // Deb & Jain 2014, Table I: 3 objectives
  EXPECT_EQ(das_dennis_count(5, 6), 210u);  // 5 objectives
  for (std::size_t m : {2u, 3u, 4u, 6u}) {
    const std::size_t p = 5;
    const auto w = das_dennis(m, p);
    EXPECT_EQ(w.size(), das_dennis_count(m, p));
    std::set<Vector> unique(w.begin(), w.end());
    EXPECT_EQ(unique.size(), w.size());
    for (const Vector& v : w) {
      double s = 0;
      for (double c : v) {
        EXPECT_GE(c, 0.0);
        EXPECT_NEAR(c * p, std::round(c * p), 1e-12);  // a multiple of 1/p
        s += c;
      }
      EXPECT_NEAR(s, 1.0, 1e-15);
    }
    EXPECT_TRUE(std::is_sorted(w.begin(), w.end()));  // lexicographically increasing
    EXPECT_EQ(w.front().back(), 1.0);
    EXPECT_EQ(w.back().front(), 1.0);
  }
  EXPECT_EQ(das_dennis(1, 3), (std::vector<Vector>{{1.0}}));
  EXPECT_THROW(das_dennis(0, 3), InputError);
  EXPECT_THROW(das_dennis(3, 0), InputError);
}

TEST(ReferenceDirections, TwoLayersAsInDebAndJain) {
  // Table I: 8 objectives (3, 2): 156; 10 (3, 2): 275; 15 (2, 1): 135.
  EXPECT_EQ(two_layer_directions(8, 3, 2).size(), 156u);
  EXPECT_EQ(two_layer_directions(10, 3, 2).size(), 275u);
  EXPECT_EQ(two_layer_directions(15, 2, 1).size(), 135u);
  EXPECT_EQ(two_layer_directions(3, 4, 0), das_dennis(3, 4));
  const std::size_t m = 8;
  const auto w = two_layer_directions(m, 3, 2);
  const std::size_t outer = das_dennis_count(m, 3);
  for (std::size_t i = 0; i < w.size(); ++i) {
    double s = 0;
    for (double c : w[i]) {
      s += c;
      if (i >= outer) {
        EXPECT_GE(c, 0.5 / double(m) - 1e-15);  // inner: shrunk to the centroid
      }
    }
    EXPECT_NEAR(s, 1.0, 1e-14);
  }
  // The centroid of the inner layer's (2, 0, ..., 0) / 2 point: (1/m + 1) / 2 on axis 0.
  EXPECT_NEAR(w[outer + das_dennis_count(m, 2) - 1][0], (1.0 / double(m) + 1.0) / 2.0, 1e-15);
}

}  // namespace
}  // namespace gaitlab
