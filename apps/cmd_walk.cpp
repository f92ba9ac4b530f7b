// gaitlab walk: one rollout of the thesis's walk controller.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "driver/run_folder.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/walk_record.hpp"

namespace {
struct Args {
  gaitlab::cli::WalkOptions walk;
  std::string params;
  std::string trace;
  bool force = false;
  bool json = false;
};

void write_trace(const std::string& path, const gaitlab::steve::RolloutResult& r) {
  using namespace gaitlab;
  CsvTable t;
  t.comments = {
      "gaitlab walk trace: one row per control step (5/720 s)",
      "units: t_s s; base_* m (world); roll/pitch/yaw rad (yaw unwrapped); gyro_* rad/s "
      "(body frame); contact_* 0/1 foot button; stance_* 0/1 the controller's phase (1: stance, "
      "as slip_ratio counts it); q_* rad; tau_* N m"};
  t.columns = {"t_s",       "base_x_m", "base_y_m",     "base_z_m",     "roll_rad",
               "pitch_rad", "yaw_rad",  "gyro_x_radps", "gyro_y_radps", "gyro_z_radps"};
  const char* joints[] = {"hip_yaw", "hip_pitch", "knee"};
  for (auto& l : steve::kLegNames) t.columns.push_back("contact_" + l);
  for (auto& l : steve::kLegNames) t.columns.push_back("stance_" + l);
  for (auto& l : steve::kLegNames)
    for (auto* j : joints) t.columns.push_back("q_" + l + "_" + j + "_rad");
  for (auto& l : steve::kLegNames)
    for (auto* j : joints) t.columns.push_back("tau_" + l + "_" + j + "_Nm");
  for (auto& row : r.trace) {
    std::vector<std::string> cells{format_double(row.t)};
    for (int i = 0; i < 3; ++i) cells.push_back(format_double(row.base[i]));
    for (int i = 0; i < 3; ++i) cells.push_back(format_double(row.rpy[i]));
    for (int i = 0; i < 3; ++i) cells.push_back(format_double(row.gyro[i]));
    for (bool c : row.contact) cells.push_back(c ? "1" : "0");
    for (bool c : row.stance) cells.push_back(c ? "1" : "0");
    for (double v : row.q) cells.push_back(format_double(v));
    for (double v : row.tau) cells.push_back(format_double(v));
    t.rows.push_back(std::move(cells));
  }
  write_csv(path, t);
}

gaitlab::cli::Register reg{
    "walk",
    "One rollout of the walk controller. Frames: body x forward, y left, z up; --direction in "
    "degrees CCW from forward (90 = left); --turn in deg/s CCW. A turning walk is reported by "
    "yaw achieved (yaw_change_deg) against yaw commanded (yaw_commanded_deg) and by "
    "path_radius_error_m (final distance from the commanded circle's centre minus its radius, "
    "speed / |turn|); its forward and lateral distances, along and across the initial heading, "
    "mean little",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      gaitlab::cli::add_walk_options(app, a->walk);
      gaitlab::cli::add_input_file(app, "--params", a->params,
                                   "Walk parameters file (TOML), over the preset");
      app.add_option("--trace", a->trace, "Write one CSV row per control step to this file");
      app.add_flag("--force", a->force, "Replace an existing --trace file");
      gaitlab::cli::add_json(app, a->json, "Machine-readable output");
      app.callback([a] {
        using namespace gaitlab;
        cli::check_walk_options(a->walk);
        if (!a->trace.empty()) check_output_file(a->trace, "--trace", a->force);
        steve::RobotOptions ro;
        ro.urdf = a->walk.urdf;
        const auto robot = steve::Robot::load(ro);
        const steve::WalkParams p = cli::walk_params(a->walk, *robot, a->params);
        steve::RolloutOptions opt = cli::rollout_options(a->walk);
        opt.trace = !a->trace.empty();
        const auto r = steve::run_walk(*robot, p, opt);
        if (opt.trace) write_trace(a->trace, r);
        const auto j = steve::walk_record(r);
        const double fitness = j["fitness"].get<double>();
        if (a->json) {
          std::cout << j.dump() << "\n";
          return;
        }
        std::printf("%s walk, %.2f s%s%s\n", p.gait.c_str(), r.seconds,
                    r.feasible ? "" : ", FAILED: ", r.reason.c_str());
        std::printf("  forward %.4f m  lateral %.4f m  heading %.2f deg  speed %.4f m/s\n",
                    r.forward_m, r.lateral_m, r.heading_deg, r.speed_mps);
        std::printf("  rotation %.3f deg  yaw change %.3f deg  gyro %.3f deg\n", r.rotation_deg,
                    r.yaw_change_deg, r.gyro_deg);
        if (p.turn_rate != 0)
          std::printf(
              "  turning: yaw %.3f of %.3f deg commanded  path radius error %.4f m (commanded "
              "radius %.4f m)\n",
              r.yaw_change_deg, r.yaw_commanded_deg, r.path_radius_error_m,
              p.speed / std::abs(p.turn_rate));
        std::printf("  fitness (eq. 19) %.2f  unreachable updates %d  support %.3f  slip %.3f\n",
                    fitness, r.unreachable_updates, r.support_ratio, r.slip_ratio);
        std::printf("  leg contact %d steps%s%s  max |hip yaw - psi| %.2f deg%s\n",
                    r.leg_contact_steps, r.contact_legs.empty() ? "" : " ", r.contact_legs.c_str(),
                    r.max_sector_deg, r.left_sector ? "  LEFT SECTOR (> 22.5 deg)" : "");
        if (r.planned_overlaps > 0)
          std::printf("  planned leg footprints overlap: %s\n", r.overlap_legs.c_str());
        if (r.overlap_steps > 0)
          std::printf("  leg footprints overlap (eq. 12) in %d control steps\n", r.overlap_steps);
        std::printf("  physics: %s, %d sub-steps per control step, servo %s, servo reversals %ld\n",
                    opt.physics.engine_description().c_str(), opt.physics.substeps,
                    opt.physics.servo_description().c_str(), r.torque_reversals);
      });
    }};
}  // namespace
