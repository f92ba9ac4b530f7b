// GCC 12 -Wrestrict false positive from core/problem.hpp (see test_problems.hpp).
#pragma GCC diagnostic ignored "-Wrestrict"
#include "optimisers/registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "benchmarks/problems.hpp"
#include "benchmarks/sum_of_values.hpp"
#include "core/error.hpp"
#include "optimisers/ga.hpp"
#include "optimisers/moead.hpp"
#include "optimisers/nsga2.hpp"
#include "optimisers/nsga3.hpp"
#include "optimisers/random_search.hpp"
#include "optimisers/smsemoa.hpp"
#include "test_problems.hpp"

namespace gaitlab {
namespace {

using ::testing::ElementsAre;

TEST(Registry, Names) {
  EXPECT_THAT(optimiser_names(),
              ElementsAre("ga", "nsga2", "nsga3", "moead", "smsemoa", "random", "nlopt:LN_BOBYQA",
                          "nlopt:LN_COBYLA", "nlopt:LN_NELDERMEAD", "nlopt:LN_SBPLX"));
  for (const std::string& name : optimiser_names())
    EXPECT_EQ(make_optimiser(name, {})->name(), name);
}

TEST(Registry, UnknownNameListsTheValidOnes) {
  const std::string expected =
      "unknown optimiser 'nsga4'; valid names: ga, nsga2, nsga3, moead, smsemoa, random, "
      "nlopt:LN_BOBYQA, "
      "nlopt:LN_COBYLA, nlopt:LN_NELDERMEAD, nlopt:LN_SBPLX";
  try {
    make_optimiser("nsga4", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.what(), expected);
  }
  EXPECT_THROW(make_optimiser("nlopt:LN_PRAXIS", {}), InputError);
  EXPECT_THROW(make_optimiser("", {}), InputError);
}

TEST(Registry, ConfigReachesTheOptimisers) {
  OptimiserConfig c;
  c.population = 12;
  c.objective = 0;
  c.target = 3.0;
  auto ga = make_optimiser("ga", c);
  EXPECT_EQ(dynamic_cast<Ga&>(*ga).options().population, 12u);
  EXPECT_EQ(dynamic_cast<Ga&>(*ga).options().target, 3.0);
  EXPECT_EQ(dynamic_cast<Nsga2&>(*make_optimiser("nsga2", c)).options().population, 12u);
  EXPECT_EQ(dynamic_cast<RandomSearch&>(*make_optimiser("random", c)).options().population, 12u);
  EXPECT_EQ(dynamic_cast<Nsga2&>(*make_optimiser("nsga2", {})).options().population, 100u);
  EXPECT_EQ(dynamic_cast<Ga&>(*make_optimiser("ga", {})).options().population, 10u);

  c.evaluations_per_generation = 7;
  c.scalarisation = Scalarisation::weighted_sum;
  c.weights = {1, 2};
  const auto nlopt = make_optimiser("nlopt:LN_SBPLX", c);
  const NloptOptions& nl = dynamic_cast<NloptLocal&>(*nlopt).options();
  EXPECT_EQ(nl.algorithm, "LN_SBPLX");
  EXPECT_EQ(nl.evaluations_per_generation, 7u);
  EXPECT_EQ(nl.weights, (std::vector<double>{1, 2}));

  // The registry's GA solves the thesis test problem.
  c = {};
  c.target = 0.0;
  const Population pop = test::drive(*make_optimiser("ga", c), SumOfValues(), 2000, 1, 1);
  double best = 1e9;
  for (const Individual& i : pop) best = std::min(best, i.eval.objectives[0]);
  EXPECT_EQ(best, 0.0);
}

TEST(Registry, InvalidOptionsAreInputErrorsWithTheOptimisersMessage) {
  OptimiserConfig c;
  c.population = 7;
  try {
    make_optimiser("nsga2", c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "nsga2: population must be even and >= 4, got 7");
  }
  c = {};
  c.population = 3;  // ga: elites 4 >= population 3
  try {
    make_optimiser("ga", c);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "ga: elites must be < population (3), got 4");
  }
}

TEST(Registry, EveryOptimiserNamesTheOptionsItReads) {
  for (const auto& name : optimiser_names()) EXPECT_FALSE(optimiser_options(name).empty()) << name;
  EXPECT_THAT(optimiser_options("ga"), ElementsAre("population", "objective", "target"));
  EXPECT_THAT(optimiser_options("nsga2"), ElementsAre("population", "around_start"));
  EXPECT_THAT(optimiser_options("random"), ElementsAre("population", "archive"));
  EXPECT_THAT(optimiser_options("nlopt:LN_COBYLA"),
              ElementsAre("evaluations_per_generation", "objective", "weights"));
  EXPECT_THAT(optimiser_options("nsga3"), ElementsAre("population"));
  EXPECT_THROW(optimiser_options("nsga4"), InputError);
}

TEST(Registry, SettingsReachTheOptimisersOptions) {
  OptimiserConfig c;
  c.settings = canonical_settings("nsga2", {"p_m=0.25", "eta_c=5", "eta_m=7.5", "p_c=1"}, "--set");
  const Nsga2Options& n = dynamic_cast<Nsga2&>(*make_optimiser("nsga2", c)).options();
  EXPECT_EQ(n.eta_c, 5.0);
  EXPECT_EQ(n.p_c, 1.0);
  EXPECT_EQ(n.eta_m, 7.5);
  EXPECT_EQ(n.p_m, 0.25);

  c.settings = canonical_settings(
      "moead", {"decomposition=pbi", "variation=de", "neighbours=7", "replacements=0", "f=0.3"},
      "--set");
  const MoeadOptions& m = dynamic_cast<Moead&>(*make_optimiser("moead", c)).options();
  EXPECT_EQ(m.decomposition, Decomposition::pbi);
  EXPECT_EQ(m.variation, MoeadVariation::de);
  EXPECT_EQ(m.neighbours, 7u);
  EXPECT_EQ(m.replacements, 0u);
  EXPECT_EQ(m.f, 0.3);

  c.settings = canonical_settings("smsemoa", {"samples=500", "offspring=2"}, "--set");
  const SmsEmoaOptions& s = dynamic_cast<SmsEmoa&>(*make_optimiser("smsemoa", c)).options();
  EXPECT_EQ(s.samples, 500u);
  EXPECT_EQ(s.offspring, 2u);

  c.settings = canonical_settings("nsga3", {"divisions=4", "eta_c=20"}, "--set");
  EXPECT_EQ(dynamic_cast<Nsga3&>(*make_optimiser("nsga3", c)).options().divisions, 4u);
  c.settings = canonical_settings("ga", {"elites=2", "mutation_rate=0.5"}, "--set");
  EXPECT_EQ(dynamic_cast<Ga&>(*make_optimiser("ga", c)).options().elites, 2u);
}

TEST(Registry, SettingsAreCanonicalSortedAndChecked) {
  // Sorted by key, numbers in shortest round-trip text: one setting, one stored text.
  EXPECT_EQ(settings_text(canonical_settings("nsga2", {"p_m=1e-1", "eta_c=15.0"}, "--set")),
            "eta_c=15 p_m=0.1");
  EXPECT_EQ(settings_text({}), "");
  auto message = [](const std::string& optimiser, const std::vector<std::string>& texts) {
    try {
      canonical_settings(optimiser, texts, "--set");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("nsga2", {"eta"}), "--set: expected KEY=VALUE, got 'eta'");
  EXPECT_EQ(message("nsga2", {"=1"}), "--set: expected KEY=VALUE, got '=1'");
  EXPECT_EQ(message("nsga2", {"eta=1"}),
            "--set: nsga2 has no setting 'eta' (valid: eta_c, p_c, eta_m, p_m)");
  EXPECT_EQ(message("nsga2", {"eta_c=1", "eta_c=2"}), "--set: setting 'eta_c' given twice");
  EXPECT_EQ(message("nsga2", {"eta_c=inf"}),
            "--set: nsga2 setting eta_c='inf': expected SBX distribution index, >= 0 (a number)");
  EXPECT_EQ(message("moead", {"neighbours=2.5"}).substr(0, 38),
            "--set: moead setting neighbours='2.5':");
  EXPECT_EQ(message("moead", {"decomposition=weighted"}),
            "--set: moead setting decomposition='weighted': expected scalarising function "
            "(tchebycheff | pbi)");
  EXPECT_EQ(message("random", {"archive=3"}), "--set: random has no settings (got 'archive')");
  // Ranges are the optimiser's own check, at make_optimiser.
  OptimiserConfig c;
  c.settings = {{"p_c", "1.5"}};
  EXPECT_THROW(make_optimiser("nsga2", c), InputError);
  c.settings = {{"nope", "1"}};
  EXPECT_THROW(make_optimiser("smsemoa", c), InputError);
  EXPECT_THROW(make_optimiser("nlopt:LN_BOBYQA", c), InputError);
}

TEST(Registry, EverySettingIsListedWithItsDefault) {
  for (const auto& name : {"ga", "nsga2", "nsga3", "moead", "smsemoa"}) {
    const auto settings = optimiser_settings(name);
    ASSERT_FALSE(settings.empty()) << name;
    // Each listed default, given back as a setting, builds the optimiser unchanged.
    std::vector<std::string> texts;
    for (const auto& s : settings) texts.push_back(s.key + "=" + s.default_value);
    OptimiserConfig c;
    c.settings = canonical_settings(name, texts, "--set");
    EXPECT_EQ(c.settings.size(), settings.size());
    EXPECT_NO_THROW(make_optimiser(name, c)) << name;
  }
  EXPECT_TRUE(optimiser_settings("random").empty());
  EXPECT_TRUE(optimiser_settings("nlopt:LN_SBPLX").empty());
  EXPECT_EQ(optimiser_settings("nsga3")[2].key, "eta_c");
  EXPECT_EQ(optimiser_settings("nsga3")[2].default_value, "30");
}

TEST(Registry, ASettingChangesTheRunAndItsDefaultDoesNot) {
  const auto zdt1 = make_benchmark("zdt1");
  auto run = [&](const OptimiserSettings& settings) {
    OptimiserConfig c;
    c.population = 20;
    c.settings = settings;
    return test::drive(*make_optimiser("nsga2", c), *zdt1, 10, 3, 1);
  };
  const Population base = run({}), same = run({{"eta_c", "20"}}), other = run({{"eta_c", "2"}});
  auto xs = [](const Population& p) {
    std::vector<Vector> v;
    for (auto& i : p) v.push_back(i.x);
    return v;
  };
  EXPECT_EQ(xs(base), xs(same));
  EXPECT_NE(xs(base), xs(other));
}

// A plug-in's optimiser: random search under its own name.
class Dummy : public RandomSearch {
 public:
  using RandomSearch::RandomSearch;
  std::string name() const override { return "test-dummy"; }
};

TEST(Registry, HelpAndMessagesComeFromTheRegistry) {
  EXPECT_EQ(optimiser_list_text(),
            "ga* | nsga2 | nsga3 | moead | smsemoa | random | "
            "nlopt:LN_BOBYQA|LN_COBYLA|LN_NELDERMEAD|LN_SBPLX* (*: single-objective)");
  EXPECT_EQ(optimisers_taking("population"), "ga, nsga2, nsga3, moead, smsemoa and random");
  EXPECT_EQ(optimisers_taking("weights"), "nlopt:*");
  EXPECT_EQ(optimisers_taking("objective"), "ga and nlopt:*");
  EXPECT_EQ(optimiser_kind("ga"), OptimiserKind::single_objective);
  EXPECT_EQ(optimiser_kind("nlopt:LN_COBYLA"), OptimiserKind::single_objective);
  EXPECT_EQ(optimiser_kind("smsemoa"), OptimiserKind::multi_objective);
  EXPECT_THROW(optimiser_kind("nsga4"), InputError);
}

TEST(Registry, RegisteredOptimiserIsListedDescribedAndMadeLikeABuiltIn) {
  auto make = [](const OptimiserConfig& c) -> std::unique_ptr<Optimiser> {
    RandomSearchOptions o;
    if (c.population) o.population = c.population;
    return std::make_unique<Dummy>(o);
  };
  register_optimiser({"test-dummy", OptimiserKind::single_objective, make, {"population"}});
  EXPECT_EQ(optimiser_names().back(), "test-dummy");
  EXPECT_EQ(optimiser_kind("test-dummy"), OptimiserKind::single_objective);
  EXPECT_TRUE(optimiser_takes("test-dummy", "population"));
  EXPECT_FALSE(optimiser_takes("test-dummy", "weights"));
  EXPECT_THAT(optimiser_list_text(), ::testing::HasSubstr(" | test-dummy* (*: single-objective)"));
  EXPECT_EQ(optimisers_taking("population"),
            "ga, nsga2, nsga3, moead, smsemoa, random and test-dummy");
  OptimiserConfig c;
  c.population = 7;
  const auto zdt1 = make_benchmark("zdt1");
  // Made by its factory with the driver's config: random search's run, bit for bit.
  auto xs = [](const Population& p) {
    std::vector<Vector> v;
    for (auto& i : p) v.push_back(i.x);
    return v;
  };
  EXPECT_EQ(xs(test::drive(*make_optimiser("test-dummy", c), *zdt1, 2, 3, 1)),
            xs(test::drive(*make_optimiser("random", c), *zdt1, 2, 3, 1)));
  c.population = 9;
  EXPECT_NE(xs(test::drive(*make_optimiser("test-dummy", c), *zdt1, 2, 3, 1)),
            xs(test::drive(*make_optimiser("random", OptimiserConfig{}), *zdt1, 2, 3, 1)));
  // A second line for one name, a name no folder or CSV cell can hold, an option no driver sets.
  EXPECT_THROW(register_optimiser({"test-dummy", OptimiserKind::multi_objective, make, {}}),
               std::invalid_argument);
  EXPECT_THROW(register_optimiser({"a,b", OptimiserKind::multi_objective, make, {}}),
               std::invalid_argument);
  EXPECT_THROW(register_optimiser({"test-other", OptimiserKind::multi_objective, make, {"eta"}}),
               std::invalid_argument);
  EXPECT_THROW(register_optimiser({"test-none", OptimiserKind::multi_objective, nullptr, {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace gaitlab
