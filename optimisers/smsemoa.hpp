#pragma once
// SMS-EMOA (Beume, Naujoks, Emmerich, "SMS-EMOA: Multiobjective selection based on dominated
// hypervolume", EJOR 181(3) 2007): a steady-state (mu + 1) algorithm. One step: two distinct
// uniformly drawn parents, SBX and polynomial mutation (the bounded forms nsga2 uses), one child;
// of the population plus the child, the worst front (Deb's constraint-domination) loses the
// member of least exclusive hypervolume contribution. One evolve() call is `population`
// evaluations (one generation's worth, so history rows compare with nsga2's), in steps of
// `offspring` children (default 1, Beume's; more gives the evaluator batches to run in
// parallel, then that many members are removed one at a time, contributions recomputed after
// each removal).
// Contributions, on the worst front normalised to [0, 1] per objective by its own range (a zero
// range counts as 1) against the reference point 2 in every objective (the nadir plus one
// range, a scale-free form of the paper's nadir + 1):
// - 2 objectives: exact by the sorted-front formula, O(n log n);
// - 3 and 4 objectives: exact, every member's exclusive volume (analysis/hypervolume.hpp's
//   exclusive_contributions: at 3, one sweep in f3 per member, stopping once its corner is
//   covered; at 4, each member's box less the hypervolume of its limit set);
// - 5 and more: a Monte Carlo estimate from `samples` uniform points of the box between the
//   front's ideal and the reference (Bader & Zitzler's HypE estimator for k = 1): a member's
//   share is the samples it alone dominates. Its relative error is about 1/sqrt(samples x
//   share); `samples` (default 10,000) bounds the step's cost at samples x front size x M.
//   Exact contributions cost 4.0-4.6 ms per step at M = 5 against 0.6 ms for the estimate.
// Cost per step, DTLZ2, population 100, one thread, the population warmed up for 30 generations
// (BM_SmsEmoaStep in perf/smsemoa_bench.cpp, CPU time): see docs/speed.md.
// Ties (duplicates, zero contributions) remove the member of highest index (the newest). A worst
// front of infeasible members (equal violation) loses its highest index too. Stateless between
// steps, so a resumed run continues exactly.
#include <cstddef>
#include <string>

#include "core/pareto.hpp"
#include "optimisers/optimiser.hpp"

namespace gaitlab {

// Up to this many objectives the contributions are exact, the Monte Carlo estimate above it.
inline constexpr std::size_t kExactObjectives = 4;

struct SmsEmoaOptions {
  std::size_t population = 100;  // mu, >= 2
  std::size_t offspring = 1;     // children per step, 1..population
  double eta_c = 20.0;           // SBX distribution index, >= 0
  double p_c = 0.9;              // SBX probability, in [0, 1]
  double eta_m = 20.0;           // polynomial mutation distribution index, >= 0
  double p_m = 0.0;              // per-gene mutation probability in [0, 1]; 0 means 1/n
  std::size_t samples = 10000;   // Monte Carlo samples for 5 or more objectives, >= 100
  bool valid(std::string* why) const;
};

class SmsEmoa : public Optimiser {
 public:
  explicit SmsEmoa(SmsEmoaOptions options = {});  // InputError if !options.valid()
  const SmsEmoaOptions& options() const { return options_; }
  std::string name() const override { return "smsemoa"; }
  Population initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                        Rng& rng) const override;
  Population evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                    Rng& rng) const override;

 private:
  SmsEmoaOptions options_;
};

// Exclusive hypervolume contribution of each of `front` (minimised, mutually non-dominated or
// not) against `reference`: exact for 2 to 4 objectives, estimated from `samples` draws of rng
// otherwise (see above). Exposed for tests.
std::vector<double> hypervolume_contributions(const std::vector<Vector>& front,
                                              const Vector& reference, std::size_t samples,
                                              Rng& rng);
// Which of `f` the survival step removes (exposed for tests).
std::size_t smsemoa_worst(const std::vector<Fitness>& f, std::size_t samples, Rng& rng);

}  // namespace gaitlab
