// gaitlab converge: is a walk's score made by the robot or by the integrator? The same walk at
// the default physics step and at 2x and 4x finer ones, each figure's change; or the count of
// converged walks among seeded random walks of the basic and tripod spaces.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "core/error.hpp"
#include "objectives/gait_convergence.hpp"
#include "robots/steve/convergence.hpp"

namespace {
struct Args {
  gaitlab::cli::WalkOptions walk;
  std::string params;
  std::size_t random = 0;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  bool json = false;
};

nlohmann::json report_json(const gaitlab::steve::ConvergenceReport& r) {
  using namespace gaitlab::steve;
  nlohmann::json j;
  j["converged"] = r.converged;
  j["worst"] = r.worst;
  for (auto& run : r.runs) {
    nlohmann::json x{{"substeps", run.substeps},
                     {"dt_s", run.dt_s},
                     {"feasible", run.result.feasible},
                     {"reason", run.result.reason},
                     {"torque_reversals", run.result.torque_reversals}};
    for (std::size_t i = 0; i < convergence_figures().size(); ++i)
      x[convergence_figures()[i].name] = convergence_figure(run.result, i);
    j["runs"].push_back(x);
  }
  for (std::size_t i = 0; i < convergence_figures().size(); ++i) {
    const double fine = convergence_figure(r.runs.back().result, i);
    j["change"][convergence_figures()[i].name] = r.change[i];
    j["tolerance"][convergence_figures()[i].name] = convergence_tolerance(i, fine);
  }
  return j;
}

void print_report(const gaitlab::steve::ConvergenceReport& r) {
  using namespace gaitlab::steve;
  std::printf("  %-15s", "figure");
  for (auto& run : r.runs) std::printf(" %9s", ("dt/" + std::to_string(run.substeps)).c_str());
  std::printf(" %11s %10s\n", "change", "tolerance");
  for (std::size_t i = 0; i < convergence_figures().size(); ++i) {
    const auto& f = convergence_figures()[i];
    std::printf("  %-15s", (std::string(f.name)).c_str());
    for (auto& run : r.runs) std::printf(" %9.4f", convergence_figure(run.result, i));
    const double fine = convergence_figure(r.runs.back().result, i);
    std::printf(" %+11.4f %10.4f%s\n", r.change[i], convergence_tolerance(i, fine),
                r.within[i] ? "" : "  NOT CONVERGED");
  }
  std::printf("  %-15s", "servo reversals");
  for (auto& run : r.runs) std::printf(" %9ld", run.result.torque_reversals);
  std::printf("\n  %-15s", "feasible");
  for (auto& run : r.runs) std::printf(" %9s", run.result.feasible ? "yes" : "no");
  std::printf("\n  %s\n", r.converged ? "converged" : ("NOT CONVERGED: " + r.worst).c_str());
}

gaitlab::cli::Register reg{
    "converge",
    "Convergence in the physics step: one walk (the walk options, --params) at the default step "
    "(5/720 s / --substeps) and at 2x and 4x finer steps, each figure's value and the change of "
    "the default step's from the finest step's, against its tolerance: speed and slip 5% (slip "
    "at least 0.01), lateral 5% or 5 mm, rotation, gyro and sector 5% or 1 deg, whichever is "
    "larger. With --random N: N seeded random walks from each gait's space (basic and tripod, "
    "or --gait), walks infeasible at the default step redrawn, and the count that converged. "
    "Units: m/s, m, degrees",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      gaitlab::cli::add_walk_options(app, a->walk);
      gaitlab::cli::add_input_file(app, "--params", a->params,
                                   "Walk parameters file (TOML), over the preset");
      gaitlab::cli::add_count(app, "--random", a->random,
                              "Check this many seeded random walks per gait space instead of "
                              "one walk",
                              1, 10000);
      gaitlab::cli::add_seed(app, a->seed, "Seed of the --random draws");
      gaitlab::cli::add_threads(app, a->threads);
      gaitlab::cli::add_json(app, a->json, "Machine-readable output");
      app.callback([a] {
        using namespace gaitlab;
        cli::check_walk_options(a->walk);
        steve::RobotOptions ro;
        ro.urdf = a->walk.urdf;
        const auto robot = steve::Robot::load(ro);
        const steve::RolloutOptions opt = cli::rollout_options(a->walk);
        if (a->random == 0) {
          const steve::WalkParams p = cli::walk_params(a->walk, *robot, a->params);
          const auto r = steve::check_convergence(*robot, p, opt);
          if (a->json) {
            auto j = report_json(r);
            j["gait"] = p.gait;
            std::cout << j.dump() << "\n";
            return;
          }
          std::printf("%s walk, %.2f s, %s, servo %s\n", p.gait.c_str(), opt.seconds,
                      opt.physics.engine_description().c_str(),
                      opt.physics.servo_description().c_str());
          print_report(r);
          return;
        }
        if (!a->params.empty()) throw InputError("--params and --random exclude each other");
        std::vector<std::string> gaits{"basic", "tripod"};
        if (a->walk.gait_option && a->walk.gait_option->count() > 0) gaits = {a->walk.gait};
        nlohmann::json all;
        for (auto& gait : gaits) {
          const auto s =
              steve::converge_random_walks(robot, gait, a->random, a->seed, opt, a->threads);
          if (a->json) {
            nlohmann::json j{{"gait", gait},
                             {"walks", s.points.size()},
                             {"draws", s.draws},
                             {"converged", s.converged}};
            for (auto& r : s.reports) j["reports"].push_back(report_json(r));
            all.push_back(j);
            continue;
          }
          std::printf(
              "%s space: %zu of %zu random walks converged (%zu drawn, seed %llu, "
              "%s, servo %s)\n",
              gait.c_str(), s.converged, s.points.size(), s.draws,
              static_cast<unsigned long long>(a->seed), opt.physics.engine_description().c_str(),
              opt.physics.servo_description().c_str());
          for (std::size_t k = 0; k < s.reports.size(); ++k) {
            const auto& r = s.reports[k];
            const auto& base = r.runs.front().result;
            std::printf("  walk %2zu: speed %.4f m/s  gyro %7.2f deg  slip %.3f  %s\n", k + 1,
                        base.speed_mps, base.gyro_deg, base.slip_ratio,
                        r.converged ? "converged" : ("NOT CONVERGED: " + r.worst).c_str());
          }
        }
        if (a->json) std::cout << all.dump() << "\n";
      });
    }};
}  // namespace
