// gaitlab info: STEVE's geometry, joints and masses as read from its URDF, and where the data
// root is (core/paths.hpp: an installed binary reads its own prefix's share/gaitlab).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "core/paths.hpp"
#include "optimisers/registry.hpp"
#include "robots/steve/steve_model.hpp"

namespace {

struct Options {
  std::string urdf = gaitlab::steve::default_urdf_path();
  bool json = false;
  bool settings = false;
};

// Every optimiser's own settings (what `optimise --set` and `experiment --variant` take).
void print_settings(bool json) {
  using namespace gaitlab;
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  if (!json) std::printf("%-9s %-16s %-12s %s\n", "optimiser", "setting", "default", "meaning");
  for (const std::string& name : optimiser_names())
    for (const OptimiserSetting& s : optimiser_settings(name)) {
      if (json)
        out[name][s.key] = {{"default", s.default_value}, {"help", s.help}};
      else
        std::printf("%-9s %-16s %-12s %s\n", name.c_str(), s.key.c_str(), s.default_value.c_str(),
                    s.help.c_str());
    }
  if (json) std::cout << out.dump(2) << "\n";
}

constexpr double kDeg = 180.0 / M_PI;
const char* kJointRoles[3] = {"hip_yaw", "hip_pitch", "knee"};

void run(const Options& o) {
  using namespace gaitlab::steve;
  if (o.settings) return print_settings(o.json);
  const SteveModel model = SteveModel::load(o.urdf);
  if (o.json) {
    nlohmann::json legs = nlohmann::json::array();
    for (const auto& leg : model.legs()) {
      nlohmann::json joints = nlohmann::json::array();
      for (int i = 0; i < 3; ++i) {
        const JointSpec& j = leg.joints[static_cast<std::size_t>(i)];
        joints.push_back({{"role", kJointRoles[i]},
                          {"name", j.name},
                          {"lower_rad", j.lower},
                          {"upper_rad", j.upper},
                          {"effort_nm", j.effort},
                          {"velocity_rad_s", j.velocity}});
      }
      legs.push_back({{"name", leg.name},
                      {"index", leg.index},
                      {"mount_m", {leg.mount.x(), leg.mount.y(), leg.mount.z()}},
                      {"psi_deg", leg.psi * kDeg},
                      {"psi_rad", leg.psi},
                      {"coxa_m", leg.coxa},
                      {"femur_m", leg.femur},
                      {"tibia_m", leg.tibia},
                      {"joints", joints}});
    }
    nlohmann::json masses = nlohmann::json::object();
    for (const auto& [link, m] : model.link_masses()) masses[link] = m;
    nlohmann::json out{{"urdf", o.urdf},
                       {"legs", legs},
                       {"masses_kg", masses},
                       {"total_mass_kg", model.total_mass()}};
    out["data_dir"] = gaitlab::data_root().dir;
    out["data_found_by"] = gaitlab::data_root().found_by;
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("STEVE from %s (base_link: x forward, y left, z up; SI units)\n", o.urdf.c_str());
  std::printf("data from %s (%s)\n\n", gaitlab::data_root().dir.c_str(),
              gaitlab::data_root().found_by.c_str());
  std::printf("%-4s %9s %9s %9s %9s %10s %8s %8s %8s\n", "leg", "mount_x", "mount_y", "mount_z",
              "psi_deg", "psi_rad", "coxa_m", "femur_m", "tibia_m");
  for (const auto& leg : model.legs())
    std::printf("%-4s %9.4f %9.4f %9.4f %9.2f %10.6f %8.4f %8.4f %8.4f\n", leg.name.c_str(),
                leg.mount.x(), leg.mount.y(), leg.mount.z(), leg.psi * kDeg, leg.psi, leg.coxa,
                leg.femur, leg.tibia);
  std::printf("\n%-14s %11s %11s %10s %14s\n", "joint", "lower_rad", "upper_rad", "effort_Nm",
              "velocity_rad/s");
  for (const auto& leg : model.legs())
    for (const auto& j : leg.joints)
      std::printf("%-14s %11.6f %11.6f %10.3f %14.3f\n", j.name.c_str(), j.lower, j.upper, j.effort,
                  j.velocity);
  std::printf("\n%-14s %10s\n", "link", "mass_kg");
  for (const auto& [link, m] : model.link_masses()) std::printf("%-14s %10.4f\n", link.c_str(), m);
  std::printf("%-14s %10.4f\n", "total", model.total_mass());
}

gaitlab::cli::Register reg{
    "info", "STEVE's legs, joints, link lengths and masses from its URDF", [](CLI::App& app) {
      auto o = std::make_shared<Options>();
      app.footer(
          "Mounts in m in base_link (x forward, y left, z up); psi = the leg's sector-centre "
          "azimuth, CCW from +x; limits in rad, effort in N*m, velocity in rad/s, masses in kg.");
      app.add_flag("--json", o->json, "Print JSON");
      app.add_flag("--settings", o->settings,
                   "Instead: every optimiser's own settings (for optimise --set and experiment "
                   "--variant), their defaults and meanings");
      gaitlab::cli::add_urdf(app, o->urdf);
      app.callback([o] { run(*o); });
    }};

}  // namespace
