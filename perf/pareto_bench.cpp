// Non-dominated sort and crowding distance cost for N points and M objectives.
// Points are uniform in [0, 1)^M (seed fixed), so the fronts are many and shallow for small M.
#include <benchmark/benchmark.h>

#include "core/pareto.hpp"
#include "core/rng.hpp"

namespace {

std::vector<gaitlab::Vector> random_points(std::size_t n, std::size_t m) {
  gaitlab::Rng rng(12345);
  std::vector<gaitlab::Vector> points(n, gaitlab::Vector(m));
  for (auto& p : points)
    for (double& v : p) v = rng.uniform();
  return points;
}

void BM_NonDominatedSort(benchmark::State& state) {
  const auto points = random_points(state.range(0), state.range(1));
  std::size_t fronts = 0;
  for (auto _ : state) {
    auto f = gaitlab::non_dominated_sort(points);
    fronts = f.size();
    benchmark::DoNotOptimize(f);
  }
  state.counters["fronts"] = double(fronts);
}

void BM_CrowdingDistances(benchmark::State& state) {
  const auto points = random_points(state.range(0), state.range(1));
  const auto fronts = gaitlab::non_dominated_sort(points);
  for (auto _ : state) {
    auto d = gaitlab::crowding_distances(points, fronts);
    benchmark::DoNotOptimize(d);
  }
  state.counters["fronts"] = double(fronts.size());
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (long n : {100, 1000, 10000})
    for (long m : {2, 3, 4}) b->Args({n, m});
  b->ArgNames({"N", "M"})->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_NonDominatedSort)->Apply(Sizes);
BENCHMARK(BM_CrowdingDistances)->Apply(Sizes);

}  // namespace
