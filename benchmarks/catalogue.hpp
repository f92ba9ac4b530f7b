#pragma once
// Every problem by name, for the CLI and the experiment runner: ZDT/DTLZ/WFG and constrained
// benchmarks (benchmarks/problems.hpp), the thesis's
// EA test (sum-of-values), and the gait problems (gait-basic, gait-tripod).
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "optimisers/registry.hpp"
#include "robots/steve/rollout.hpp"

namespace gaitlab {

struct ProblemConfig {
  std::size_t objectives = 0;              // DTLZ, WFG, C-DTLZ: number of objectives (0: default)
  std::size_t position = 0, distance = 0;  // WFG k and l, 0 = default
  std::vector<std::string> gait_objectives{"speed", "lateral", "rotation", "gyro"};  // gait-*
  std::string space;              // gait-*: parameter space file ("" = the gait's own)
  steve::RolloutOptions rollout;  // gait-*
  // gait-*: two or more engines score every point by the worst of them (GaitProblem); empty:
  // rollout.physics.engine alone.
  std::vector<PhysicsOptions::Engine> engines;
};

// `spec` is a name or "NAME:M" for a scalable benchmark (split_problem_spec in
// benchmarks/problems.hpp). InputError listing the valid names when unknown.
std::unique_ptr<Problem> make_problem(const std::string& spec, const ProblemConfig& config = {});
std::vector<std::string> problem_names();

// What a catalogue problem takes beyond its name and objective count. Drivers and the CLI ask
// this, never the name's prefix.
struct ProblemTraits {
  bool space_file = false;        // a parameter-space file (ProblemConfig::space, --space)
  bool objective_choice = false;  // objectives chosen by name (gait_objectives, --objectives)
  bool physics = false;           // rollout physics (ProblemConfig::rollout, --substeps, --servo)
  // The objectives a single-objective optimiser is given (gaits: the thesis's scalar fitness);
  // empty: the problem's own, the optimiser taking one of them (OptimiserConfig::objective).
  std::vector<std::string> single_objective;
};
// InputError (as make_problem's) for an unknown name; `spec` may be "NAME:M".
ProblemTraits problem_traits(const std::string& spec);
// Sets config's chosen objectives (gait_objectives) for an optimiser of `kind` on `spec` when a
// problem takes a choice: a single-objective optimiser gets the scalar form
// (ProblemTraits::single_objective), a multi-objective one ProblemConfig's default objectives.
void give_objectives_for(ProblemConfig& config, const std::string& spec, OptimiserKind kind);

}  // namespace gaitlab
