// Hypervolume timing: M = 2..5 objectives, N = 100, 200, 1000 mutually non-dominated points
// (uniform on the positive part of the unit sphere, fixed seed), reference 1.1 per objective;
// issue 14's cases, N = 2000 in 4 and 5 objectives (gaitlab_pagmo_compare --timing measures them
// beside pagmo 2.18's hypervolume::compute; docs/speed.md has the figures); and every
// exclusive contribution of N = 100 points in 3 and 4 objectives (SMS-EMOA's selection).
#include <benchmark/benchmark.h>

#include <cmath>

#include "analysis/hypervolume.hpp"
#include "analysis/indicators.hpp"
#include "core/rng.hpp"

namespace {

std::vector<gaitlab::Vector> sphere_points(std::size_t m, std::size_t n) {
  gaitlab::Rng rng(20261213);
  std::vector<gaitlab::Vector> pts;
  while (pts.size() < n) {
    gaitlab::Vector p(m);
    double norm = 0;
    for (double& c : p) {
      c = rng.uniform(1e-6, 1.0);
      norm += c * c;
    }
    for (double& c : p) c /= std::sqrt(norm);  // on the sphere: no point dominates another
    pts.push_back(p);
  }
  return pts;
}

void BM_Hypervolume(benchmark::State& state) {
  const auto m = static_cast<std::size_t>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  const auto pts = sphere_points(m, n);
  const gaitlab::Vector ref(m, 1.1);
  double hv = 0;
  for (auto _ : state) {
    hv = gaitlab::hypervolume(pts, ref);
    benchmark::DoNotOptimize(hv);
  }
  state.counters["hv"] = hv;
}

BENCHMARK(BM_Hypervolume)
    ->ArgsProduct({{2, 3, 4, 5}, {100, 200, 1000}})
    ->Args({4, 2000})
    ->Args({5, 2000})
    ->ArgNames({"M", "N"})
    ->Unit(benchmark::kMillisecond);

void BM_ExclusiveContributions(benchmark::State& state) {
  const auto m = static_cast<std::size_t>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  const auto pts = sphere_points(m, n);
  const gaitlab::Vector ref(m, 1.1);
  for (auto _ : state) benchmark::DoNotOptimize(gaitlab::exclusive_contributions(pts, ref));
}

BENCHMARK(BM_ExclusiveContributions)
    ->ArgsProduct({{3, 4}, {100}})
    ->ArgNames({"M", "N"})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

// The non-dominated filter (nondominated(): every indicator's first step) on N mutually
// non-dominated points, its worst case: O(N log N) in 2 and 3 objectives (issue 34).
void BM_NondominatedFilter(benchmark::State& state) {
  const auto m = static_cast<std::size_t>(state.range(0));
  const auto n = static_cast<std::size_t>(state.range(1));
  const auto pts = sphere_points(m, n);
  std::size_t kept = 0;
  for (auto _ : state) {
    kept = gaitlab::nondominated(pts).size();
    benchmark::DoNotOptimize(kept);
  }
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_NondominatedFilter)
    ->ArgsProduct({{2, 3}, {10000, 100000, 1000000}})
    ->Unit(benchmark::kMillisecond);
