// gaitlab fk: forward kinematics of one STEVE leg (DH, thesis eq. (3)).
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "robots/steve/steve_model.hpp"

namespace {

struct Options {
  std::string leg;
  std::string angles;
  std::string urdf = gaitlab::steve::default_urdf_path();
  bool json = false;
};

nlohmann::json to_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

void run(const Options& o) {
  using namespace gaitlab::steve;
  const SteveModel model = SteveModel::load(o.urdf);
  const LegGeometry& leg = model.leg(o.leg);
  const auto a = gaitlab::cli::parse_list(o.angles, "--angles", 3, -gaitlab::cli::kMaxAngle,
                                          gaitlab::cli::kMaxAngle);
  const Eigen::Vector3d q(a[0], a[1], a[2]);
  const Eigen::Vector3d foot_leg = leg_fk(leg, q);
  const Eigen::Vector3d foot = leg_to_body(leg, foot_leg);
  const bool ok = within_limits(leg, q);
  if (o.json) {
    nlohmann::json out{{"leg", leg.name},
                       {"angles_rad", to_json(q)},
                       {"foot_body_m", to_json(foot)},
                       {"foot_leg_m", to_json(foot_leg)},
                       {"within_limits", ok}};
    std::cout << out.dump() << "\n";
    return;
  }
  std::printf("leg %s  angles (rad): %.6f %.6f %.6f%s\n", leg.name.c_str(), q[0], q[1], q[2],
              ok ? "" : "  (outside the joint limits)");
  std::printf("foot, body frame (m): %.6f %.6f %.6f\n", foot.x(), foot.y(), foot.z());
  std::printf("foot, leg frame  (m): %.6f %.6f %.6f\n", foot_leg.x(), foot_leg.y(), foot_leg.z());
}

gaitlab::cli::Register reg{
    "fk", "Forward kinematics of one leg: joint angles -> foot position", [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.footer(
          "Angles (rad): hip yaw (CCW about z, 0 = along the leg's sector centre psi), hip pitch "
          "(> 0 lifts the femur), knee (0 = straight, < 0 folds the tibia down).\n"
          "Foot = centre of the foot sphere, in m: body frame = base_link (x forward, y left, z "
          "up); leg frame = origin at the leg's mount, x along psi, z up.");
      app.add_option("--leg", o->leg, "Leg name: L1..L4 (left, front to back), R1..R4")->required();
      app.add_option("--angles", o->angles,
                     "Joint angles a,b,c in rad (hip yaw, hip pitch, knee), each within +-10")
          ->required();
      app.add_flag("--json", o->json, "Print JSON {leg, angles_rad, foot_body_m, foot_leg_m}");
      gaitlab::cli::add_urdf(app, o->urdf);
      app.callback([o] { run(*o); });
    }};

}  // namespace
