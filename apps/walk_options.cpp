#include "apps/walk_options.hpp"

#include "apps/options.hpp"
#include "core/error.hpp"
#include "robots/steve/walk_record.hpp"

namespace gaitlab::cli {

void add_walk_options(CLI::App& app, WalkOptions& o) {
  o.gait_option = app.add_option("--gait", o.gait,
                                 "Gait preset: basic or tripod (robots/steve/gaits/); default: the "
                                 "--params file's gait, else basic");
  app.add_option("--direction", o.direction, "Walk direction, degrees CCW from forward")
      ->check(real_in(-360, 360, "deg"));
  app.add_option("--speed", o.speed, "Commanded speed, m/s")
      ->check(real_in(0, kMaxWalkSpeed, "m/s"));
  app.add_option("--turn", o.turn, "Turn rate, deg/s CCW")->check(real_in(-360, 360, "deg/s"));
  app.add_option("--rotation-path", o.rotation_path,
                 "Stance planning of a turning walk: thesis (the thesis's rotation procedure, "
                 "its search line through the leg's mount), circle (the same through the start "
                 "coordinate, gaitlab's earlier default) or twist (gaitlab's first planner); no "
                 "effect when straight")
      ->capture_default_str();
  add_sim_seconds(app, o.seconds);
  add_urdf(app, o.urdf);
  add_physics_options(app, o.physics);
}

void add_physics_options(CLI::App& app, PhysicsChoice& o) {
  app.add_option(
         "--engine", o.engine,
         std::string("Physics engine: bullet (Bullet 3.24) or mujoco (MuJoCo 2.2.2") +
             (engine_available(PhysicsOptions::Engine::mujoco) ? ")" : ", not in this build)"))
      ->capture_default_str();
  add_count(app, "--substeps", o.substeps,
            "Physics steps per control step (5/720 s); default " + std::to_string(o.substeps), 1,
            PhysicsOptions::kMaxSubsteps);
  app.add_option("--servo", o.servo,
                 "Servo model: implicit_damping (damping solved with the contacts), implicit_pd "
                 "(backward Euler), explicit_pd or motor (core/physics.hpp)")
      ->capture_default_str();
  app.add_option("--kp", o.kp, "Servo stiffness, N m/rad (pd servos)")
      ->check(real_in(0.01, 1e4, "N m/rad"))
      ->capture_default_str();
  app.add_option("--kd", o.kd, "Servo damping, N m s/rad (pd servos)")
      ->check(real_in(0, 100, "N m s/rad"))
      ->capture_default_str();
}

PhysicsOptions physics_options(const PhysicsChoice& o) {
  PhysicsOptions p;
  p.engine = engine_from_name(o.engine, "--engine");
  p.substeps = static_cast<int>(o.substeps);
  p.servo = servo_from_name(o.servo, "--servo");
  p.kp = o.kp;
  p.kd = o.kd;
  return p;
}

void check_walk_options(const WalkOptions& o) {
  (void)steve::parse_rotation_path(o.rotation_path, "--rotation-path");
}

steve::WalkParams walk_params(const WalkOptions& o, const steve::Robot& robot,
                              const std::string& params_file, const std::string& flag) {
  steve::WalkParams p = steve::requested_walk(
      robot, o.gait, o.gait_option && o.gait_option->count() > 0, params_file, flag);
  constexpr double deg = M_PI / 180.0;
  if (!std::isnan(o.direction)) p.direction = o.direction * deg;
  if (!std::isnan(o.speed)) p.speed = o.speed;
  if (!std::isnan(o.turn)) p.turn_rate = o.turn * deg;
  return p;
}

steve::RolloutOptions rollout_options(const WalkOptions& o) {
  steve::RolloutOptions opt;
  opt.seconds = o.seconds;
  opt.physics = physics_options(o.physics);
  opt.rotation_path = steve::parse_rotation_path(o.rotation_path, "--rotation-path");
  return opt;
}

}  // namespace gaitlab::cli
