#include "benchmarks/catalogue.hpp"

#include <algorithm>

#include "benchmarks/problems.hpp"
#include "benchmarks/sum_of_values.hpp"
#include "core/error.hpp"
#include "objectives/gait_problem.hpp"

namespace gaitlab {

std::vector<std::string> problem_names() {
  std::vector<std::string> names = benchmark_names();
  names.insert(names.end(), {"sum-of-values", "gait-basic", "gait-tripod"});
  return names;
}

namespace {
bool is_gait(const std::string& name) {
  return name == "gait-basic" || name == "gait-tripod";
}
}  // namespace

ProblemTraits problem_traits(const std::string& spec) {
  const std::string name = split_problem_spec(spec).first;
  const auto names = problem_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    (void)make_problem(spec);  // the unknown-name InputError, with the list
  ProblemTraits t;
  if (is_gait(name)) {
    t.space_file = t.objective_choice = t.physics = true;
    t.single_objective = {"fitness"};
  }
  return t;
}

void give_objectives_for(ProblemConfig& config, const std::string& spec, OptimiserKind kind) {
  const ProblemTraits t = problem_traits(spec);
  if (!t.objective_choice) return;
  config.gait_objectives = kind == OptimiserKind::single_objective && !t.single_objective.empty()
                               ? t.single_objective
                               : ProblemConfig{}.gait_objectives;
}

std::unique_ptr<Problem> make_problem(const std::string& spec, const ProblemConfig& config) {
  const std::string name = split_problem_spec(spec).first;
  for (auto& b : benchmark_names())
    if (b == name) return make_benchmark(spec, config.objectives, config.position, config.distance);
  if (name != spec)
    throw InputError("problem '" + spec +
                     "': NAME:M sets the objectives of a DTLZ, WFG or C-DTLZ "
                     "problem; '" +
                     name + "' has its own");
  if ((config.position != 0 || config.distance != 0) && name.rfind("wfg", 0) != 0)
    throw InputError(
        "the position and distance parameters (k, l) apply only to WFG problems, "
        "not " +
        name);
  if (name == "sum-of-values") return std::make_unique<SumOfValues>();
  if (is_gait(name)) {
    static const auto robot = steve::Robot::load();
    return std::make_unique<steve::GaitProblem>(robot, name.substr(5), config.space,
                                                config.gait_objectives, config.rollout,
                                                config.engines);
  }
  std::string list;
  for (auto& n : problem_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("unknown problem '" + name + "' (valid: " + list + ")");
}

}  // namespace gaitlab
