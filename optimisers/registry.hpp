#pragma once
// Optimisers by name. Adding one: its own file plus one line in registry.cpp's table.
#include <cstddef>
#include <functional>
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

// One setting of an optimiser's own algorithm (SBX and mutation indices, neighbourhood size,
// ...): its key, its default as text, and what it is (with its valid range or choices).
struct OptimiserSetting {
  std::string key, default_value, help;
};

// What an optimiser returns: the best point of one objective (or of a weighted sum), or a front.
// Drivers ask this, never the name: a single-objective optimiser on a problem with a scalar form
// (benchmarks/catalogue.hpp, ProblemTraits::single_objective) is given that form.
enum class OptimiserKind { single_objective, multi_objective };

// One registry line: the name, the kind, the factory, the OptimiserConfig fields it reads (see
// optimiser_options), and its own settings with their canonical text (none: both empty).
struct OptimiserEntry {
  using Factory = std::function<std::unique_ptr<Optimiser>(const OptimiserConfig&)>;
  using Canonical =
      std::function<std::string(const std::string&, const std::string&, const std::string&)>;
  std::string name;
  OptimiserKind kind = OptimiserKind::multi_objective;
  Factory make;
  std::vector<std::string> options;
  std::vector<OptimiserSetting> settings = {};
  Canonical canonical = {};
};

// Adds an optimiser after the built-in ones (registry.cpp's table is where a new one normally
// goes; this is for a plug-in or a test). Call at start-up, before any run: the registry is not
// locked. std::invalid_argument for an empty or non-[A-Za-z0-9_.:-] name, a taken name, no
// factory, or an option that is no OptimiserConfig field.
void register_optimiser(OptimiserEntry entry);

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
// Whether optimiser_options(name) holds `option`. InputError for an unknown name.
bool optimiser_takes(const std::string& name, const std::string& option);
// InputError for an unknown name.
OptimiserKind optimiser_kind(const std::string& name);
// Every optimiser for a help text, in registry order, a family as one item and single-objective
// ones starred: "ga* | nsga2 | ... | nlopt:LN_BOBYQA|LN_COBYLA* (*: single-objective)".
std::string optimiser_list_text();
// The optimisers whose options hold `option`, for a message: "ga, nsga2 and random", a family as
// "nlopt:*"; "" when none.
std::string optimisers_taking(const std::string& option);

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
