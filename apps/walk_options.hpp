#pragma once
// The options that choose and run one walk, declared once for `gaitlab walk` and `gaitlab
// replay` (and anything else that runs a walk): gait, direction, speed, turn, rotation path,
// seconds, URDF. --params stays with each command (walk takes one file, replay several).
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab::cli {

// The physics a walk runs on: the engine, sub-steps per control step and the servo model
// (--engine, --substeps, --servo, --kp, --kd), shared by every command that runs walks (walk,
// replay, converge, table); PhysicsOptions' defaults where not given.
struct PhysicsChoice {
  std::string engine = engine_name(PhysicsOptions{}.engine);
  std::size_t substeps = PhysicsOptions{}.substeps;
  std::string servo = servo_name(PhysicsOptions{}.servo);
  double kp = PhysicsOptions{}.kp, kd = PhysicsOptions{}.kd;
};
void add_physics_options(CLI::App& app, PhysicsChoice& o);
// PhysicsOptions with the choice applied; InputError naming --engine or --servo for an unknown
// name (or for mujoco on a build without it).
PhysicsOptions physics_options(const PhysicsChoice& o);

struct WalkOptions {
  std::string gait = "basic";
  double direction = NAN, speed = NAN, turn = NAN;  // NaN: not given (validators refuse NaN)
  double seconds = 5.0;
  std::string rotation_path = "thesis";
  std::string urdf = steve::default_urdf_path();
  CLI::Option* gait_option = nullptr;  // set by add_walk_options: was --gait given?
  PhysicsChoice physics;
};

// Adds --gait, --direction, --speed, --turn, --rotation-path, --seconds, --urdf and the
// physics options.
void add_walk_options(CLI::App& app, WalkOptions& o);
// Checks what the validators cannot (--rotation-path's name); InputError naming the flag.
void check_walk_options(const WalkOptions& o);
// The walk's parameters: the gait's preset, then `params_file` over it (when not empty; a file
// of the other preset walks over that preset, unless --gait names a different one: an
// InputError naming `flag` and the file), then --direction, --speed and --turn.
steve::WalkParams walk_params(const WalkOptions& o, const steve::Robot& robot,
                              const std::string& params_file, const std::string& flag = "--params");
steve::RolloutOptions rollout_options(const WalkOptions& o);
// A rollout's record (`gaitlab walk --json`'s object) is steve::walk_record
// (robots/steve/walk_record.hpp), shared with the Python module.

}  // namespace gaitlab::cli
