// libFuzzer target for the checkpoint readers in driver/run_files.hpp: parse_state_toml and
// parse_population_csv against a small fixed problem (2 genes, a minimised and a maximised
// objective, one metric). The first input byte picks the reader. An InputError is the documented
// outcome; what parses must write and read back unchanged (the resume guarantee).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "driver/run_files.hpp"
#include "fuzz_check.hpp"

namespace {
class FuzzProblem : public gaitlab::Problem {
 public:
  std::string name() const override { return "fuzz"; }
  std::size_t dimension() const override { return 2; }
  gaitlab::Vector lower() const override { return {0, 0}; }
  gaitlab::Vector upper() const override { return {1, 1}; }
  std::vector<gaitlab::ObjectiveInfo> objectives() const override {
    return {{"f1", gaitlab::Sense::minimise, "m"}, {"f2", gaitlab::Sense::maximise, ""}};
  }
  std::vector<std::string> metric_names() const override { return {"fitness"}; }
  gaitlab::Evaluation evaluate(const gaitlab::Vector& x) const override {
    return {{x[0], x[1]}, true, "", 0.0, {x[0] + x[1]}};
  }
};

bool same(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}
bool same(const gaitlab::Vector& a, const gaitlab::Vector& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i], b[i])) return false;
  return true;
}

void state(const std::string& text) {
  gaitlab::CheckpointState s;
  try {
    s = gaitlab::parse_state_toml(text, "state.toml");
  } catch (const gaitlab::InputError&) {
    return;
  }
  gaitlab::CheckpointState b;
  try {
    b = gaitlab::parse_state_toml(gaitlab::state_toml(s), "state_toml");
  } catch (const gaitlab::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    FUZZ_CHECK(false, "state_toml text reads back");
  }
  FUZZ_CHECK(b.generation == s.generation && b.evaluations == s.evaluations && b.seed == s.seed,
             "counts and seed read back");
  FUZZ_CHECK(b.optimiser == s.optimiser && b.problem == s.problem && b.rng_state == s.rng_state &&
                 b.population_hash == s.population_hash && b.config_text == s.config_text,
             "strings read back");
  FUZZ_CHECK(same(b.elapsed_s, s.elapsed_s), "elapsed_s reads back bit-identical");
}

void population(const std::string& text) {
  static const FuzzProblem problem;
  std::size_t generation = 0;
  gaitlab::Population pop;
  try {
    pop = gaitlab::parse_population_csv(problem, text, "population.csv", generation);
  } catch (const gaitlab::InputError&) {
    return;
  }
  std::size_t g2 = 0;
  gaitlab::Population back;
  try {
    back = gaitlab::parse_population_csv(problem, gaitlab::population_csv(problem, pop, generation),
                                         "population_csv", g2);
  } catch (const gaitlab::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    FUZZ_CHECK(false, "population_csv text reads back");
  }
  FUZZ_CHECK(g2 == generation && back.size() == pop.size(), "generation and size read back");
  for (std::size_t i = 0; i < pop.size(); ++i) {
    const auto &a = pop[i], &b = back[i];
    FUZZ_CHECK(same(a.x, b.x) && same(a.eval.objectives, b.eval.objectives) &&
                   same(a.eval.metrics, b.eval.metrics) && same(a.eval.violation, b.eval.violation),
               "values read back bit-identical");
    FUZZ_CHECK(a.eval.feasible == b.eval.feasible && a.eval.reason == b.eval.reason,
               "feasible and reason read back");
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1)
    population(text);
  else
    state(text);
  return 0;
}
