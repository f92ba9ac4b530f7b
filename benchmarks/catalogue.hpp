#pragma once
// Every problem by name, for the CLI and the experiment runner: ZDT/DTLZ/WFG and constrained
// benchmarks (benchmarks/problems.hpp), the thesis's
// EA test (sum-of-values), and the gait problems (gait-basic, gait-tripod).
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "robots/steve/rollout.hpp"

namespace gaitlab {

struct ProblemConfig {
  std::size_t objectives = 0;              // DTLZ, WFG, C-DTLZ: number of objectives (0: default)
  std::size_t position = 0, distance = 0;  // WFG k and l, 0 = default
  std::vector<std::string> gait_objectives{"speed", "lateral", "rotation", "gyro"};  // gait-*
  std::string space;              // gait-*: parameter space file ("" = the gait's own)
  steve::RolloutOptions rollout;  // gait-*
};

// `spec` is a name or "NAME:M" for a scalable benchmark (split_problem_spec in
// benchmarks/problems.hpp). InputError listing the valid names when unknown.
std::unique_ptr<Problem> make_problem(const std::string& spec, const ProblemConfig& config = {});
std::vector<std::string> problem_names();

}  // namespace gaitlab
