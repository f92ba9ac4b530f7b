// gaitlab walk: one rollout of the thesis's walk controller.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "robots/steve/rollout.hpp"

namespace {
struct Args {
  std::string gait = "basic";
  std::string params;
  double direction = NAN, speed = NAN, turn = NAN;
  double seconds = 5.0;
  std::string trace;
  std::string urdf = gaitlab::steve::default_urdf_path();
  bool json = false;
};

void write_trace(const std::string& path, const gaitlab::steve::RolloutResult& r) {
  using namespace gaitlab;
  CsvTable t;
  t.comments = {"gaitlab walk trace: one row per control step (5/720 s)",
                "units: t_s s; base_* m (world); roll/pitch/yaw rad (yaw unwrapped); gyro_* rad/s "
                "(body frame); contact_* 0/1 foot button; q_* rad; tau_* N m"};
  t.columns = {"t_s",       "base_x_m", "base_y_m",     "base_z_m",     "roll_rad",
               "pitch_rad", "yaw_rad",  "gyro_x_radps", "gyro_y_radps", "gyro_z_radps"};
  const char* joints[] = {"hip_yaw", "hip_pitch", "knee"};
  for (auto& l : steve::kLegNames) t.columns.push_back("contact_" + l);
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
    for (double v : row.q) cells.push_back(format_double(v));
    for (double v : row.tau) cells.push_back(format_double(v));
    t.rows.push_back(std::move(cells));
  }
  write_csv(path, t);
}

gaitlab::cli::Register reg{
    "walk",
    "One rollout of the walk controller. Frames: body x forward, y left, z up; --direction in "
    "degrees CCW from forward (90 = left); --turn in deg/s CCW",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      app.add_option("--gait", a->gait, "Gait preset: basic or tripod (robots/steve/gaits/)")
          ->capture_default_str();
      app.add_option("--params", a->params, "Walk parameters file (TOML), over the preset");
      app.add_option("--direction", a->direction, "Walk direction, degrees CCW from forward");
      app.add_option("--speed", a->speed, "Commanded speed, m/s");
      app.add_option("--turn", a->turn, "Turn rate, deg/s CCW");
      app.add_option("--seconds", a->seconds, "Simulated time, s")->capture_default_str();
      app.add_option("--trace", a->trace, "Write one CSV row per control step to this file");
      app.add_option("--urdf", a->urdf, "Robot description")->capture_default_str();
      app.add_flag("--json", a->json, "Machine-readable output");
      app.callback([a] {
        using namespace gaitlab;
        steve::RobotOptions ro;
        ro.urdf = a->urdf;
        const auto robot = steve::Robot::load(ro);
        steve::WalkParams p = steve::gait_preset(a->gait, robot->kinematics());
        if (!a->params.empty()) p = steve::load_walk_params(a->params, &p);
        constexpr double deg = M_PI / 180.0;
        auto check = [](double v, const char* what) {
          if (!std::isfinite(v)) throw InputError(std::string(what) + " must be a finite number");
        };
        if (!std::isnan(a->direction))
          check(a->direction, "--direction"), p.direction = a->direction * deg;
        if (!std::isnan(a->speed)) {
          check(a->speed, "--speed");
          if (a->speed < 0) throw InputError("--speed must be >= 0 m/s");
          p.speed = a->speed;
        }
        if (!std::isnan(a->turn)) check(a->turn, "--turn"), p.turn_rate = a->turn * deg;
        steve::RolloutOptions opt;
        opt.seconds = a->seconds;
        opt.trace = !a->trace.empty();
        const auto r = steve::run_walk(*robot, p, opt);
        if (opt.trace) write_trace(a->trace, r);
        const double fitness =
            steve::thesis_fitness(r.forward_m, r.lateral_m, r.rotation_deg, r.gyro_deg);
        nlohmann::ordered_json j{{"forward_m", r.forward_m},
                                 {"lateral_m", r.lateral_m},
                                 {"heading_deg", r.heading_deg},
                                 {"yaw_change_deg", r.yaw_change_deg},
                                 {"rotation_deg", r.rotation_deg},
                                 {"gyro_deg", r.gyro_deg},
                                 {"speed_mps", r.speed_mps},
                                 {"fitness", fitness},
                                 {"unreachable_updates", r.unreachable_updates},
                                 {"support_ratio", r.support_ratio},
                                 {"slip_ratio", r.slip_ratio},
                                 {"leg_contact_steps", r.leg_contact_steps},
                                 {"contact_legs", r.contact_legs},
                                 {"max_sector_deg", r.max_sector_deg},
                                 {"left_sector", r.left_sector},
                                 {"planned_overlaps", r.planned_overlaps},
                                 {"overlap_legs", r.overlap_legs},
                                 {"feasible", r.feasible},
                                 {"reason", r.reason}};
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
        std::printf("  fitness (eq. 19) %.2f  unreachable updates %d  support %.3f  slip %.3f\n",
                    fitness, r.unreachable_updates, r.support_ratio, r.slip_ratio);
        std::printf("  leg contact %d steps%s%s  max |hip yaw - psi| %.2f deg%s\n",
                    r.leg_contact_steps, r.contact_legs.empty() ? "" : " ", r.contact_legs.c_str(),
                    r.max_sector_deg, r.left_sector ? "  LEFT SECTOR (> 22.5 deg)" : "");
        if (r.planned_overlaps > 0)
          std::printf("  planned leg footprints overlap: %s\n", r.overlap_legs.c_str());
      });
    }};
}  // namespace
