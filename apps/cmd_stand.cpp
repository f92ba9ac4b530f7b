// gaitlab stand: set STEVE down in its standing pose and hold it.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "core/error.hpp"
#include "robots/steve/stand.hpp"

namespace {
struct Args {
  double seconds = 10.0;
  double others_mass = NAN;
  std::string urdf = gaitlab::steve::default_urdf_path();
  bool json = false;
  gaitlab::cli::PhysicsChoice physics;
};

gaitlab::cli::Register reg{
    "stand", "Set STEVE down in its standing pose and hold it (the drift and weight tests)",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      gaitlab::cli::add_sim_seconds(app, a->seconds);
      app.add_option("--others-mass", a->others_mass,
                     "Mass of the 'others section' (battery, electronics), kg; default: URDF's")
          ->check(gaitlab::cli::real_in(gaitlab::cli::kMinOthersMass, gaitlab::cli::kMaxOthersMass,
                                        "kg"));
      gaitlab::cli::add_urdf(app, a->urdf);
      gaitlab::cli::add_physics_options(app, a->physics);
      gaitlab::cli::add_json(app, a->json, "Machine-readable output");
      app.callback([a] {
        using namespace gaitlab;
        steve::RobotOptions ro;
        ro.urdf = a->urdf;
        ro.others_mass = a->others_mass;
        const auto robot = steve::Robot::load(ro);
        const auto physics = cli::physics_options(a->physics);
        const auto r = steve::run_stand(*robot, a->seconds, physics);
        if (r.blown_up) throw std::runtime_error("physics blew up while standing");
        nlohmann::ordered_json j{{"engine", physics.engine_description()},
                                 {"seconds", r.seconds},
                                 {"drift_m", r.drift_m},
                                 {"yaw_drift_deg", r.yaw_drift_deg},
                                 {"nominal_body_height_m", r.nominal_body_height_m},
                                 {"min_body_height_m", r.min_body_height_m},
                                 {"final_body_height_m", r.final_body_height_m},
                                 {"max_joint_torque_nm", r.max_joint_torque_nm}};
        if (a->json) {
          std::cout << j.dump() << "\n";
        } else {
          std::printf("stood %.2f s (total mass %.3f kg, %s)\n", r.seconds,
                      robot->body().total_mass(), physics.engine_description().c_str());
          std::printf("  horizontal drift   %.6f mm\n", r.drift_m * 1e3);
          std::printf("  yaw drift          %.6f deg\n", r.yaw_drift_deg);
          std::printf("  body height        nominal %.4f m, min %.4f m, final %.4f m\n",
                      r.nominal_body_height_m, r.min_body_height_m, r.final_body_height_m);
          std::printf("  max joint torque   %.3f N m\n", r.max_joint_torque_nm);
        }
      });
    }};
}  // namespace
