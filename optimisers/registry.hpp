#pragma once
// Optimisers by name. Adding one: its own file plus one line in registry.cpp's table.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "optimisers/nlopt_local.hpp"
#include "optimisers/optimiser.hpp"

namespace gaitlab {

// An optimiser's own settings as (key, value) text, e.g. {"eta_c", "15"}: what
// optimiser_settings(name) lists. canonical_settings() checks and normalises them.
using OptimiserSettings = std::vector<std::pair<std::string, std::string>>;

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
  // default empty: every setting at its default; else keys of optimiser_settings(name), each
  // once (an unknown key or a bad value is an InputError from make_optimiser).
  OptimiserSettings settings;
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

// One setting of an optimiser's own algorithm (SBX and mutation indices, neighbourhood size,
// ...): its key, its default as text, and what it is (with its valid range or choices).
struct OptimiserSetting {
  std::string key, default_value, help;
};
// The settings optimiser `name` takes (empty for one without: random, nlopt:*), in a fixed
// order. InputError for an unknown name.
std::vector<OptimiserSetting> optimiser_settings(const std::string& name);

// "KEY=VALUE" texts for optimiser `name` as settings sorted by key, each value in canonical text
// (numbers as the shortest round-trip text, so "15", "15.0" and "1.5e1" are one setting).
// InputError starting with `what` (the flag or field) for a text without '=', an unknown or
// repeated key, or a value of the wrong kind; ranges (some depend on the population) are
// make_optimiser's to check.
OptimiserSettings canonical_settings(const std::string& name, const std::vector<std::string>& texts,
                                     const std::string& what);
// Settings as one line, "eta_c=15 p_m=0.1" ("" when empty): how run configurations store them.
std::string settings_text(const OptimiserSettings& settings);

}  // namespace gaitlab
