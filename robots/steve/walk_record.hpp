#pragma once
// `gaitlab walk` as a library call, so the CLI and the Python module (python/) read the same
// walk and give the same record: the walk parameters a request names (preset, then a params file
// over it) and the rollout's record, field by field `gaitlab walk --json` (docs/commands.md,
// "gaitlab walk --json fields", which a test keeps complete).
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "robots/steve/rollout.hpp"

namespace gaitlab::steve {

// The preset `gait`, with the params file `params` (empty: none) over it. A file of the other
// preset walks over that preset's fields, unless `gait_given` (the user named the gait): then
// it is an InputError naming `flag` (the option that gave the file), the file and both gaits.
WalkParams requested_walk(const Robot& robot, const std::string& gait, bool gait_given,
                          const std::string& params, const std::string& flag = "--params");

// One `gaitlab walk`: the walk parameters (requested_walk), the overrides in their CLI units,
// the rollout's options.
struct WalkRequest {
  std::string gait = "basic";
  bool gait_given = false;  // the user named the gait (see requested_walk)
  std::string params;       // walk-parameters file; empty: the preset
  double direction_deg = NAN, speed_mps = NAN, turn_degps = NAN;  // NaN: the parameters' own
  double seconds = 5.0;
  RotationPath rotation_path = RotationPath::thesis;
  PhysicsOptions physics;  // the engine, sub-steps and servo
  bool trace = false;
};
// Runs it; `used`, when given, receives the walk parameters that ran.
RolloutResult run_request(const Robot& robot, const WalkRequest& request,
                          WalkParams* used = nullptr);

// The record of one rollout: distances in m, angles in degrees, speed in m/s, fitness (thesis
// eq. 19), the diagnostics, feasible and reason. path_radius_error_m is null for a straight walk.
nlohmann::ordered_json walk_record(const RolloutResult& r);

}  // namespace gaitlab::steve
