#pragma once
// Optimisers by name. Adding one: its own file plus one line in registry.cpp's table.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "optimisers/nlopt_local.hpp"
#include "optimisers/optimiser.hpp"

namespace gaitlab {

// Settings a driver may pass to any optimiser; each takes what applies to it. Constraints are the
// problem's (core/constrained_problem.hpp), not an optimiser setting.
struct OptimiserConfig {
  std::size_t population = 0;  // 0: the optimiser's default (ga 10, nsga2 100, smsemoa 100, random
                               // 100, nsga3 from its reference points)
  std::size_t objective = 0;   // ga, nlopt (Scalarisation::objective): objective optimised
  std::optional<double> target;                 // ga: stopping target (see GaOptions::target)
  std::size_t archive = 1000;                   // random: archive cap
  std::size_t evaluations_per_generation = 50;  // nlopt: new evaluations per generation
  Scalarisation scalarisation = Scalarisation::objective;  // nlopt
  std::vector<double> weights;                             // nlopt weighted_sum
  bool around_start = false;  // nsga2: initial population around the start point
};

// "ga", "nsga2", "random", "nlopt:LN_BOBYQA", ... InputError for an unknown name (listing the
// valid ones) or options the optimiser rejects.
std::unique_ptr<Optimiser> make_optimiser(const std::string& name, const OptimiserConfig& config);

// Every valid name, in registry order.
std::vector<std::string> optimiser_names();

// The OptimiserConfig fields optimiser `name` reads ("population", "objective", "target",
// "archive", "evaluations_per_generation", "weights", "around_start"; weights sets the
// weighted_sum scalarisation): a driver refuses the others, which would do nothing.
// InputError for an unknown name.
std::vector<std::string> optimiser_options(const std::string& name);

}  // namespace gaitlab
