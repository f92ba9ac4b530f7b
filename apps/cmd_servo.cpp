// gaitlab servo: the servo model's step response, stall torque and standing errors, measured in
// Bullet on STEVE (robots/steve/servo_response.hpp), beside the MG996R datasheet's figures.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "robots/steve/servo_response.hpp"

namespace {
struct Args {
  std::string leg = "L1";
  double knee_deg = NAN;
  gaitlab::cli::PhysicsChoice physics;
  std::string walk;    // gait preset whose walk is checked for chatter ("" = none)
  std::string params;  // walk parameters over the preset
  std::string urdf = gaitlab::steve::default_urdf_path();
  bool json = false;
};

// NaN (never reached) as JSON null.
nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json step_json(const gaitlab::steve::ServoStep& s) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  return {{"from_deg", s.from_rad * kDeg},
          {"to_deg", s.to_rad * kDeg},
          {"slew_s", s.slew_s},
          {"reach_s", number(s.reach_s)},
          {"settle_s", number(s.settle_s)},
          {"overshoot_deg", s.overshoot_deg},
          {"final_error_deg", s.final_error_deg},
          {"peak_torque_nm", s.peak_torque_nm},
          {"foot_in_air", s.foot_in_air},
          {"hold_torque_span_nm", s.hold_torque_span_nm}};
}

constexpr const char* kMethod =
    "Step: the robot stands on its other seven legs; the tested leg's knee is folded (default: "
    "its limit, -149 deg; --knee-deg), the foot in the air, and its hip pitch is commanded 0 -> "
    "60 deg (up) and back; reach = first physics step within 2 deg of the target, settle = "
    "within 2 deg from then on (1 s window; resolution one physics step); the torque span of the "
    "last 0.25 s before the command shows whether the servos chatter. Stall: standing on eight "
    "feet, the hip pitch commanded 30 deg below its standing angle, pressing the foot into the "
    "ground; error and torque after 1 s. Standing: every joint's error (q - target) and torque "
    "after 2 s on eight feet. Datasheet: TowerPro MG996R, 0.17 s/60 deg at 4.8 V, 0.14 s/60 deg "
    "at 6 V (no load); stall 0.92 N m at 4.8 V, 1.08 N m at 6 V. --walk: a 5 s walk run as "
    "run_walk runs it, every servo's torque read at every physics step; a reversal is a torque "
    "going from beyond +0.5 N m to beyond -0.5 N m, or back, in one physics step (chatter)";

gaitlab::cli::Register reg{
    "servo",
    "The servo model's 60 deg step response, stall torque and standing errors (Bullet, STEVE), "
    "beside the MG996R datasheet",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      app.footer(kMethod);
      app.add_option("--leg", a->leg, "Leg whose hip pitch is stepped and stalled: L1..L4, R1..R4")
          ->capture_default_str();
      app.add_option("--knee-deg", a->knee_deg,
                     "Knee of the stepped leg, deg, within the joint's limits; default: its lower "
                     "limit (fully folded)")
          ->check(gaitlab::cli::real_in(-180, 180, "deg"));
      gaitlab::cli::add_physics_options(app, a->physics);
      auto* walk_option =
          app.add_option("--walk", a->walk,
                         "Also count servo torque reversals in a 5 s walk of this gait preset "
                         "(basic or tripod; default with --params: the file's gait)");
      gaitlab::cli::add_input_file(app, "--params", a->params,
                                   "Walk parameters file (TOML) over the preset, for the "
                                   "reversal count");
      gaitlab::cli::add_urdf(app, a->urdf);
      gaitlab::cli::add_json(app, a->json, "Machine-readable output");
      app.callback([a, walk_option] {
        using namespace gaitlab;
        steve::ServoResponseOptions o;
        o.physics = cli::physics_options(a->physics);
        try {
          o.leg = steve::SteveModel::leg_index(a->leg);
        } catch (const InputError& e) {
          throw InputError(std::string("--leg: ") + e.what());
        }
        steve::RobotOptions ro;
        ro.urdf = a->urdf;
        const auto robot = steve::Robot::load(ro);
        if (!std::isnan(a->knee_deg)) {
          const auto& k =
              robot->body().links[robot->body().joints[robot->joint(o.leg, steve::kKnee)]];
          o.knee = a->knee_deg * M_PI / 180;
          if (o.knee < k.lower || o.knee > k.upper)
            throw InputError("--knee-deg " + format_double(a->knee_deg) +
                             " is outside the knee's limits [" +
                             format_double(k.lower * 180 / M_PI) + ", " +
                             format_double(k.upper * 180 / M_PI) + "] deg");
        }
        // The walk whose chatter is counted: --walk's preset, --params over its own gait's.
        std::optional<steve::WalkParams> walk;
        if (!a->walk.empty() || !a->params.empty()) {
          const std::string gait = a->walk.empty() ? "basic" : a->walk;
          try {
            walk = steve::gait_preset(gait, robot->kinematics());
          } catch (const InputError& e) {
            throw InputError(std::string("--walk: ") + e.what());
          }
          if (!a->params.empty()) {
            walk = steve::load_walk_params(a->params, &*walk);
            if (walk->gait != gait && (walk->gait == "basic" || walk->gait == "tripod")) {
              if (walk_option->count() > 0)
                throw InputError("--params '" + a->params + "' is a " + walk->gait +
                                 " walk but --walk is " + gait);
              const auto base = steve::gait_preset(walk->gait, robot->kinematics());
              walk = steve::load_walk_params(a->params, &base);
            }
          }
        }
        const auto r = steve::measure_servo_response(*robot, o);
        nlohmann::ordered_json standing = nlohmann::ordered_json::array();
        for (auto& h : r.standing)
          standing.push_back(
              {{"joint", h.joint}, {"error_deg", h.error_deg}, {"torque_nm", h.torque_nm}});
        nlohmann::ordered_json j{
            {"leg", a->leg},
            {"kp_nm_per_rad", r.kp},
            {"kd_nms_per_rad", r.kd},
            {"effort_nm", r.effort_nm},
            {"velocity_radps", r.velocity_radps},
            {"sample_s", r.sample_s},
            {"knee_deg", r.knee_rad * 180.0 / 3.14159265358979323846},
            {"step_up", step_json(r.up)},
            {"step_down", step_json(r.down)},
            {"stall",
             {{"target_deg", r.stall.target_rad * 180.0 / 3.14159265358979323846},
              {"error_deg", r.stall.error_deg},
              {"torque_nm", r.stall.torque_nm},
              {"speed_degps", r.stall.speed_degps},
              {"foot_on_ground", r.stall.foot_on_ground}}},
            {"standing", standing},
            {"datasheet",
             {{"source", "TowerPro MG996R datasheet"},
              {"speed_s_per_60deg_4v8", 0.17},
              {"speed_s_per_60deg_6v", 0.14},
              {"stall_torque_nm_4v8", 0.92},
              {"stall_torque_nm_6v", 1.08},
              {"dead_band_us", 5}}}};
        steve::WalkChatter chatter;
        if (walk) {
          chatter = steve::count_torque_reversals(*robot, *walk, o.physics);
          j["walk"] = {{"gait", walk->gait},
                       {"speed_mps", walk->speed},
                       {"substeps", o.physics.substeps},
                       {"torque_reversals", chatter.reversals},
                       {"swing_reversals", chatter.swing_reversals},
                       {"hip_yaw_reversals", chatter.by_joint[0]},
                       {"hip_pitch_reversals", chatter.by_joint[1]},
                       {"knee_reversals", chatter.by_joint[2]},
                       {"joint_steps", chatter.joint_steps},
                       {"forward_m", chatter.forward_m}};
        }
        if (a->json) {
          std::cout << j.dump() << "\n";
          return;
        }
        auto ms = [](double s) { return std::isfinite(s) ? s * 1e3 : NAN; };
        std::printf("servo model: %s, effort %.3g N m, velocity %.3g rad/s (sample %.2f ms)\n",
                    o.physics.servo_description().c_str(), r.effort_nm, r.velocity_radps,
                    r.sample_s * 1e3);
        std::printf("  %s in the air, knee %.1f deg: torque span before the step %.3f N m%s\n",
                    a->leg.c_str(), r.knee_rad * 180 / M_PI, r.up.hold_torque_span_nm,
                    r.up.hold_torque_span_nm > 0.1 ? "  (CHATTERS)" : "");
        for (auto* s : {&r.up, &r.down})
          std::printf(
              "  %s hip pitch %+.0f -> %+.0f deg: reach 2 deg %.1f ms, settled %.1f ms "
              "(slew alone %.1f ms), overshoot %.2f deg, final error %+.3f deg, peak "
              "torque %.3f N m%s\n",
              a->leg.c_str(), s->from_rad * 180 / M_PI, s->to_rad * 180 / M_PI, ms(s->reach_s),
              ms(s->settle_s), ms(s->slew_s), s->overshoot_deg, s->final_error_deg,
              s->peak_torque_nm, s->foot_in_air ? "" : "  (FOOT NOT IN THE AIR)");
        std::printf(
            "  stall (%s hip pitch pressed down): error %.2f deg, torque %+.4f N m, speed "
            "%.3f deg/s%s\n",
            a->leg.c_str(), r.stall.error_deg, r.stall.torque_nm, r.stall.speed_degps,
            r.stall.foot_on_ground ? "" : "  (FOOT OFF THE GROUND)");
        std::printf("  standing on eight feet (q - target deg, torque N m):\n");
        for (auto& h : r.standing)
          std::printf("    %-14s %+8.3f deg %+8.4f N m\n", h.joint.c_str(), h.error_deg,
                      h.torque_nm);
        if (walk)
          std::printf(
              "  %s walk at %.3f m/s, 5 s, %d sub-steps: %ld torque reversals past +-0.5 "
              "N m between physics steps (%ld in swing; hip yaw %ld, hip pitch %ld, knee "
              "%ld) of %ld joint-steps; forward %.4f m\n",
              walk->gait.c_str(), walk->speed, o.physics.substeps, chatter.reversals,
              chatter.swing_reversals, chatter.by_joint[0], chatter.by_joint[1],
              chatter.by_joint[2], chatter.joint_steps, chatter.forward_m);
        std::printf(
            "TowerPro MG996R datasheet: 0.17 s/60 deg at 4.8 V, 0.14 s/60 deg at 6 V (no "
            "load); stall 0.92 N m at 4.8 V, 1.08 N m at 6 V; dead band 5 us\n");
      });
    }};
}  // namespace
