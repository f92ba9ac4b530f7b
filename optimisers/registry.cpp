#include "optimisers/registry.hpp"

#include <functional>

#include "core/error.hpp"
#include "optimisers/ga.hpp"
#include "optimisers/moead.hpp"
#include "optimisers/nsga2.hpp"
#include "optimisers/nsga3.hpp"
#include "optimisers/random_search.hpp"
#include "optimisers/smsemoa.hpp"

namespace gaitlab {

namespace {

using Factory = std::function<std::unique_ptr<Optimiser>(const OptimiserConfig&)>;

struct Entry {
  std::string name;
  Factory make;
  std::vector<std::string> options;  // the OptimiserConfig fields `make` reads
};

std::unique_ptr<Optimiser> make_ga(const OptimiserConfig& c) {
  GaOptions o;
  if (c.population) o.population = c.population;
  o.objective = c.objective;
  o.target = c.target;
  return std::make_unique<Ga>(o);
}

std::unique_ptr<Optimiser> make_nsga2(const OptimiserConfig& c) {
  Nsga2Options o;
  if (c.population) o.population = c.population;
  o.around_start = c.around_start;
  return std::make_unique<Nsga2>(o);
}

std::unique_ptr<Optimiser> make_nsga3(const OptimiserConfig& c) {
  Nsga3Options o;
  if (c.population) o.population = c.population;
  return std::make_unique<Nsga3>(o);
}

std::unique_ptr<Optimiser> make_moead(const OptimiserConfig& c) {
  MoeadOptions o;
  if (c.population) o.population = c.population;
  return std::make_unique<Moead>(o);
}

std::unique_ptr<Optimiser> make_smsemoa(const OptimiserConfig& c) {
  SmsEmoaOptions o;
  if (c.population) o.population = c.population;
  return std::make_unique<SmsEmoa>(o);
}

std::unique_ptr<Optimiser> make_random(const OptimiserConfig& c) {
  RandomSearchOptions o;
  if (c.population) o.population = c.population;
  o.archive = c.archive;
  return std::make_unique<RandomSearch>(o);
}

Factory make_nlopt(const std::string& algorithm) {
  return [algorithm](const OptimiserConfig& c) -> std::unique_ptr<Optimiser> {
    NloptOptions o;
    o.algorithm = algorithm;
    o.evaluations_per_generation = c.evaluations_per_generation;
    o.scalarisation = c.scalarisation;
    o.objective = c.objective;
    o.weights = c.weights;
    return std::make_unique<NloptLocal>(o);
  };
}

const std::vector<Entry>& registry() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t = {
        // clang-format off
        {"ga", make_ga, {"population", "objective", "target"}},
        {"nsga2", make_nsga2, {"population", "around_start"}},
        {"nsga3", make_nsga3, {"population"}},
        {"moead", make_moead, {"population"}},
        {"smsemoa", make_smsemoa, {"population"}},
        {"random", make_random, {"population", "archive"}},
        // clang-format on
    };
    for (const std::string& a : NloptLocal::algorithms())
      t.push_back(
          {"nlopt:" + a, make_nlopt(a), {"evaluations_per_generation", "objective", "weights"}});
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> optimiser_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

namespace {
const Entry& entry(const std::string& name) {
  for (const Entry& e : registry())
    if (e.name == name) return e;
  std::string valid;
  for (const std::string& n : optimiser_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown optimiser '" + name + "'; valid names: " + valid);
}
}  // namespace

std::unique_ptr<Optimiser> make_optimiser(const std::string& name, const OptimiserConfig& config) {
  return entry(name).make(config);
}

std::vector<std::string> optimiser_options(const std::string& name) {
  return entry(name).options;
}

}  // namespace gaitlab
