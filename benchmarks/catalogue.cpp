#include "benchmarks/catalogue.hpp"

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
  if (name.rfind("gait-", 0) == 0) {
    const std::string gait = name.substr(5);
    if (gait == "basic" || gait == "tripod") {
      static const auto robot = steve::Robot::load();
      return std::make_unique<steve::GaitProblem>(robot, gait, config.space, config.gait_objectives,
                                                  config.rollout);
    }
  }
  std::string list;
  for (auto& n : problem_names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("unknown problem '" + name + "' (valid: " + list + ")");
}

}  // namespace gaitlab
