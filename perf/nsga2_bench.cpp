// NSGA-II cost per generation on ZDT1 (30 genes), population 100, one thread (issue 14):
//   BM_Nsga2Evolve       one evolve() (variation, evaluation, sorting, survival) alone
//   BM_Nsga2Run          a whole run through the driver (driver/run: history, checkpoints),
//                        200 generations into a temporary folder; the arguments are
//                        checkpoint_every (N: every N generations, no time rule; 0: the
//                        default cadence, one checkpoint per second) and RunOptions::cache.
//                        generations/s is the rate: 1000 / it = wall ms per generation
// Figures only, never asserted (pagmo 2.18's nsga2 takes 0.50-0.54 ms per generation of evolve
// on the machine of the issue; perf/pagmo_compare.cpp --timing measures it beside ours).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <limits>
#include <string>

#include "benchmarks/problems.hpp"
#include "core/evaluator.hpp"
#include "core/rng.hpp"
#include "driver/run.hpp"
#include "optimisers/nsga2.hpp"

namespace {

namespace fs = std::filesystem;

void BM_Nsga2Evolve(benchmark::State& state) {
  const auto problem = gaitlab::make_benchmark("zdt1");
  gaitlab::Nsga2Options o;
  o.population = 100;
  const gaitlab::Nsga2 nsga2(o);
  gaitlab::Evaluator evaluator(1);
  gaitlab::Rng rng(1);
  gaitlab::Population pop = nsga2.initialise(*problem, {}, evaluator, rng);
  for (int g = 0; g < 50; ++g) pop = nsga2.evolve(*problem, pop, evaluator, rng);  // a real front
  for (auto _ : state) {
    pop = nsga2.evolve(*problem, pop, evaluator, rng);
    benchmark::DoNotOptimize(pop.data());
  }
}

void BM_Nsga2Run(benchmark::State& state) {
  constexpr std::size_t kGenerations = 200;
  const auto problem = gaitlab::make_benchmark("zdt1");
  gaitlab::Nsga2Options o;
  o.population = 100;
  const gaitlab::Nsga2 nsga2(o);
  const fs::path dir =
      fs::temp_directory_path() / ("gaitlab-nsga2-bench-" + std::to_string(::getpid()));
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(dir);
    state.ResumeTiming();
    gaitlab::Evaluator evaluator(1);
    gaitlab::RunOptions ro;
    ro.generations = kGenerations;
    ro.out_dir = dir.string();
    ro.quiet = true;
    if (state.range(0) > 0) {
      ro.checkpoint_every = static_cast<std::size_t>(state.range(0));
      ro.checkpoint_seconds = std::numeric_limits<double>::infinity();
    }
    ro.cache = state.range(1) != 0;
    const auto r = gaitlab::run_optimisation(nsga2, *problem, evaluator, ro);
    benchmark::DoNotOptimize(r.evaluations);
  }
  fs::remove_all(dir);
  state.counters["generations/s"] = benchmark::Counter(
      static_cast<double>(kGenerations), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_Nsga2Evolve)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Nsga2Run)
    ->ArgsProduct({{1, 100, 0}, {1, 0}})
    ->ArgNames({"checkpoint_every", "cache"})
    ->UseRealTime()  // file writes included
    ->Unit(benchmark::kMillisecond);

}  // namespace
