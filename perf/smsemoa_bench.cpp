// One SMS-EMOA steady-state step (optimisers/smsemoa.hpp: variation, one DTLZ2 evaluation, the
// survival selection), population 100, M = 2..5 objectives, one thread: the population is warmed
// up for 30 generations (3,000 steps, seed 1) so that, as in a long run, it is mostly one front;
// each iteration evolves a copy of it by one generation (100 steps). Counter `step`: seconds per
// step.
#include <benchmark/benchmark.h>

#include "benchmarks/problems.hpp"
#include "core/evaluator.hpp"
#include "core/rng.hpp"
#include "optimisers/smsemoa.hpp"

namespace {

void BM_SmsEmoaStep(benchmark::State& state) {
  const auto m = static_cast<std::size_t>(state.range(0));
  const auto problem = gaitlab::make_benchmark("dtlz2", m);
  const gaitlab::SmsEmoa sms;
  const gaitlab::Evaluator evaluator(1);
  gaitlab::Rng rng(1);
  gaitlab::Population warm = sms.initialise(*problem, {}, evaluator, rng);
  for (int g = 0; g < 30; ++g) warm = sms.evolve(*problem, warm, evaluator, rng);
  for (auto _ : state) {
    gaitlab::Population pop = sms.evolve(*problem, warm, evaluator, rng);
    benchmark::DoNotOptimize(pop);
  }
  const double steps = double(sms.options().population);
  state.counters["step"] = benchmark::Counter(
      steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_SmsEmoaStep)->DenseRange(2, 5)->ArgName("M")->Unit(benchmark::kMillisecond);

}  // namespace
