#pragma once
// The thesis's elitist genetic algorithm, single-objective: a population of 10, the top 40%
// copied unchanged, the rest bred by fitness-proportional parent choice, uniform crossover and
// uniform reset mutation (thesis.md lines 487-503 and 517-531).
#include <cstddef>
#include <optional>
#include <string>

#include "optimisers/optimiser.hpp"

namespace gaitlab {

// How many children one uniform crossover gives: the thesis draws two parents per child and
// flips a coin per gene for that child alone (thesis.md line 495); two_children also keeps the
// complementary child of the same coin flips (gaitlab's earlier GA, kept for comparison).
enum class GaCrossover { one_child, two_children };

struct GaOptions {
  std::size_t population = 10;  // thesis: 10 individuals; >= 2
  std::size_t elites = 4;       // thesis: top 40% copied unchanged; < population
  std::size_t objective = 0;    // index of the objective optimised (others are ignored)
  double mutation_rate = 0.0;   // per-gene probability of a uniform reset; 0 means 1/n
  // Stop (done()) once the best feasible raw objective reaches this (>= if maximised, <= if
  // minimised). Unset: 10000 for a maximised objective (the thesis's fitness goal), no target for
  // a minimised one. NaN: never stop.
  std::optional<double> target;
  double epsilon = 1e-6;  // > 0; margin added when shifting non-positive scores
  GaCrossover crossover = GaCrossover::one_child;  // thesis: one child per crossover
  bool valid(std::string* why) const;
};

class Ga : public Optimiser {
 public:
  explicit Ga(GaOptions options = {});  // InputError if !options.valid()
  const GaOptions& options() const { return options_; }
  std::string name() const override { return "ga"; }
  Population initialise(const Problem& problem, const Vector& start, const Evaluator& evaluator,
                        Rng& rng) const override;
  Population evolve(const Problem& problem, const Population& current, const Evaluator& evaluator,
                    Rng& rng) const override;
  bool done(const Problem& problem, const Population& population) const override;

  // Roulette weights for `population` (exposed for tests): see ga.cpp.
  std::vector<double> selection_weights(const Problem& problem, const Population& population) const;
  // Indices best first: feasible by score (ties by index), then infeasible by violation.
  std::vector<std::size_t> ranking(const Problem& problem, const Population& population) const;

 private:
  GaOptions options_;
};

}  // namespace gaitlab
