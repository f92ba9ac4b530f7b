// gaitlab table: the thesis's results table, reproduced and extended (the main job).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "core/error.hpp"
#include "studies/thesis_table.hpp"

namespace {
gaitlab::cli::Register reg{
    "table",
    "Reproduce the thesis's results table (basic/tripod, default and GA-trained) and go past it "
    "(NSGA-II fronts, BOBYQA refinement, slip and support); writes table.md, table.csv, params/, "
    "front.png",
    [](CLI::App& app) {
      auto o = std::make_shared<gaitlab::TableOptions>();
      auto json = std::make_shared<bool>(false);
      auto no_plot = std::make_shared<bool>(false);
      auto no_honest = std::make_shared<bool>(false);
      auto no_robust = std::make_shared<bool>(false);
      auto physics = std::make_shared<gaitlab::cli::PhysicsChoice>();
      auto shard = std::make_shared<std::string>();
      gaitlab::cli::add_out(app, o->out,
                            "Output folder, required but with --shard (--out results/thesis "
                            "regenerates the committed table)",
                            false);
      gaitlab::cli::add_count(app, "--seeds", o->seeds, "Training seeds per gait", 1,
                              gaitlab::cli::kMaxSeeds)
          ->capture_default_str();
      gaitlab::cli::add_count(
          app, "--first-seed", o->first_seed,
          "First seed (seeds F..F+N-1), e.g. to check the figures on held-out seeds", 1,
          gaitlab::cli::kMaxSeed - gaitlab::cli::kMaxSeeds)
          ->capture_default_str();
      gaitlab::cli::add_count(app, "--generations", o->generations,
                              "GA generations (population 10)", 1, gaitlab::cli::kMaxGenerations)
          ->capture_default_str();
      gaitlab::cli::add_count(app, "--honest-population", o->honest_population,
                              "Honest rows: NSGA-II population", 4, gaitlab::cli::kMaxPopulation)
          ->capture_default_str();
      gaitlab::cli::add_count(app, "--honest-generations", o->honest_generations,
                              "Honest rows: NSGA-II generations after the initial one", 1,
                              gaitlab::cli::kMaxGenerations)
          ->capture_default_str();
      app.add_flag("--no-honest", *no_honest,
                   "Skip the honest rows (eq. 19 under slip, leg-contact, sector, support, "
                   "rotation and gyro constraints)");
      app.add_flag("--no-robust", *no_robust,
                   "Skip the robust rows (the honest runs scored on both engines by the worse; "
                   "only in a build with MuJoCo)");
      gaitlab::cli::add_physics_options(app, *physics);
      gaitlab::cli::add_threads(app, o->threads);
      app.add_option("--work", o->work, "Keep the run folders here (default: a temporary folder)");
      app.add_option("--shard", *shard,
                     "K/N: run only the K-th of N slices of the optimisation jobs into --work "
                     "(required) and write no table, for job arrays; then a run without --shard "
                     "over the same --work writes the table, finished jobs costing nothing");
      app.add_flag("--no-plot", *no_plot, "Skip front.png (no matplotlib needed)");
      gaitlab::cli::add_json(app, *json, "Machine-readable rows on stdout");
      gaitlab::cli::add_quiet(app, o->quiet);
      app.callback([o, json, no_plot, no_honest, no_robust, physics, shard] {
        using namespace gaitlab;
        if (!shard->empty()) cli::parse_shard(*shard, o->shard_index, o->shard_count);
        if (o->out.empty() && !o->shard_count)
          throw InputError("--out is required (but with --shard): the folder the table goes to");
        o->physics = cli::physics_options(*physics);
        o->plot = !*no_plot;
        o->honest = !*no_honest;
        o->robust = !*no_robust;
        const auto r = run_table(*o);
        if (o->shard_count) {  // no table: the shard's jobs only
          if (*json)
            std::cout << nlohmann::ordered_json{{"work", o->work},
                                                {"shard", *shard},
                                                {"resumed_jobs", r.resumed_jobs},
                                                {"seconds", r.seconds}}
                             .dump()
                      << "\n";
          else
            std::cout << "shard " << *shard << " done: its jobs are in " << o->work
                      << "/; `gaitlab table --work " << o->work
                      << " --out DIR` (no --shard) writes the table once every shard is done\n";
          return;
        }
        if (*json) {
          nlohmann::ordered_json rows = nlohmann::json::array();
          for (auto& row : r.rows)
            rows.push_back({{"outcome", row.outcome},
                            {"fitness", row.fitness},
                            {"forward_m", row.forward_m},
                            {"lateral_m", row.lateral_m},
                            {"rotation_deg", row.rotation_deg},
                            {"gyro_deg", row.gyro_deg},
                            {"speed_mps", row.speed_mps},
                            {"slip_ratio", row.slip_ratio},
                            {"support_ratio", row.support_ratio},
                            {"leg_contact_steps", row.leg_contact_steps},
                            {"max_sector_deg", row.max_sector_deg},
                            {"slides", row.slides},
                            {"left_sector", row.left_sector},
                            {"evaluations", row.evaluations},
                            {"feasible_seeds", row.feasible_seeds},
                            {"torque_reversals", row.torque_reversals},
                            {"chatters", row.chatters},
                            {"converged", row.converged},
                            {"worst", row.worst},
                            {"substeps_fine", row.substeps_fine},
                            {"speed_mps_fine", row.speed_fine},
                            {"lateral_m_fine", row.lateral_fine},
                            {"rotation_deg_fine", row.rotation_fine},
                            {"gyro_deg_fine", row.gyro_fine},
                            {"slip_ratio_fine", row.slip_fine},
                            {"max_sector_deg_fine", row.sector_fine}});
          nlohmann::ordered_json pareto = nlohmann::json::array();
          for (auto& p : r.pareto)
            pareto.push_back({{"gait", p.gait},
                              {"evaluations", p.evaluations},
                              {"hv_nsga2", p.hv_nsga2},
                              {"hv_ga", p.hv_ga},
                              {"seeds", o->seeds},
                              {"dominating_seeds", p.dominating_seeds},
                              {"fitter_seeds", p.fitter_seeds}});
          nlohmann::ordered_json honest = nlohmann::json::array();
          for (auto& h : r.honest) {
            nlohmann::ordered_json ladder = nlohmann::json::array();
            for (auto& s : h.ladder)
              ladder.push_back({{"commanded_mps", s.commanded_mps},
                                {"achieved_mps", s.achieved_mps},
                                {"broken", s.broken}});
            honest.push_back({{"gait", h.gait},
                              {"constraints", h.constraints},
                              {"speed_mps", h.speed_mps},
                              {"seed_speeds_mps", h.seed_speeds},
                              {"untrained_speed_mps", h.untrained_speed},
                              {"target_speed_mps", h.target_factor * h.untrained_speed},
                              {"ladder", ladder}});
          }
          std::cout << nlohmann::ordered_json{{"out", o->out},
                                              {"rows", rows},
                                              {"pareto", pareto},
                                              {"honest", honest},
                                              {"evaluations", r.evaluations},
                                              {"seconds", r.seconds}}
                           .dump()
                    << "\n";
          return;
        }
        std::ifstream in(o->out + "/table.md");
        std::cout << in.rdbuf() << "\nResults in " << o->out
                  << "/: table.md, table.csv, params/*.toml, front.png\n";
      });
    }};
}  // namespace
