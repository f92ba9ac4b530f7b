// gaitlab ik: inverse kinematics of one STEVE leg, closed form (thesis eqs. (4)-(11)) or Ceres.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "core/error.hpp"
#include "robots/steve/steve_model.hpp"

namespace {

struct Options {
  std::string leg;
  std::string point;
  std::string frame = "body";
  std::string solver = "closed";
  std::string seed;
  std::string urdf = gaitlab::steve::default_urdf_path();
  bool json = false;
};

void run(const Options& o) {
  using namespace gaitlab::steve;
  if (o.frame != "body" && o.frame != "leg")
    throw gaitlab::InputError("--frame: unknown frame '" + o.frame + "' (valid: body, leg)");
  if (o.solver != "closed" && o.solver != "ceres")
    throw gaitlab::InputError("--solver: unknown solver '" + o.solver + "' (valid: closed, ceres)");
  const SteveModel model = SteveModel::load(o.urdf);
  const LegGeometry& leg = model.leg(o.leg);
  const auto p = gaitlab::cli::parse_list(o.point, "--point", 3, -gaitlab::cli::kMaxCoordinate,
                                          gaitlab::cli::kMaxCoordinate);
  const Eigen::Vector3d point(p[0], p[1], p[2]);
  const Eigen::Vector3d p_leg = o.frame == "leg" ? point : body_to_leg(leg, point);
  Eigen::Vector3d seed = standing_angles(leg);
  if (!o.seed.empty()) {
    const auto s = gaitlab::cli::parse_list(o.seed, "--seed", 3, -gaitlab::cli::kMaxAngle,
                                            gaitlab::cli::kMaxAngle);
    seed = Eigen::Vector3d(s[0], s[1], s[2]);
  }
  const std::optional<Eigen::Vector3d> q =
      o.solver == "closed" ? leg_ik(leg, p_leg) : leg_ik_ceres(leg, p_leg, seed);
  if (o.json) {
    nlohmann::json out{{"leg", leg.name}, {"reachable", q.has_value()}};
    out["angles_rad"] = q ? nlohmann::json{(*q)[0], (*q)[1], (*q)[2]} : nlohmann::json(nullptr);
    std::cout << out.dump() << "\n";
    return;
  }
  if (q)
    std::printf("leg %s  reachable  angles (rad): %.9f %.9f %.9f\n", leg.name.c_str(), (*q)[0],
                (*q)[1], (*q)[2]);
  else
    std::printf("leg %s  unreachable\n", leg.name.c_str());
}

gaitlab::cli::Register reg{
    "ik", "Inverse kinematics of one leg: foot position -> joint angles", [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.footer(
          "Point = centre of the foot sphere, in m. Body frame = base_link (x forward, y left, "
          "z up); leg frame = origin at the leg's mount, x along its sector centre psi, z up.\n"
          "Angles (rad): hip yaw (CCW about z), hip pitch (> 0 lifts the femur), knee (0 = "
          "straight, < 0 folds down). Both solvers give the knee-down branch (knee <= 0) within "
          "the URDF joint limits; an unreachable point prints reachable=false (exit 0).");
      app.add_option("--leg", o->leg, "Leg name: L1..L4 (left, front to back), R1..R4")->required();
      app.add_option("--point", o->point, "Foot point x,y,z in m, each within +-10")->required();
      app.add_option("--frame", o->frame, "Frame of --point: body or leg")->capture_default_str();
      app.add_option("--solver", o->solver,
                     "closed (closed form) or ceres (least squares on the URDF chain)")
          ->capture_default_str();
      app.add_option("--seed", o->seed,
                     "Ceres start angles a,b,c in rad (default: the standing angles)");
      app.add_flag("--json", o->json,
                   "Print JSON {leg, reachable, angles_rad (null if unreachable)}");
      gaitlab::cli::add_urdf(app, o->urdf);
      app.callback([o] { run(*o); });
    }};

}  // namespace
