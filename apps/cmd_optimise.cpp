// gaitlab optimise: one optimiser on one problem, checkpointed into --out.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "core/error.hpp"
#include "objectives/objectives.hpp"
#include "optimisers/ga.hpp"
#include "results/optimise_job.hpp"

namespace {
struct Args {
  gaitlab::OptimiseJob job;
  std::string gait;
  std::string problem;
  std::string objectives;
  std::size_t population = 0;
  std::vector<std::string> constraints;
  std::string weights;
  bool json = false;
};

gaitlab::cli::Register reg{
    "optimise",
    "Run an optimiser (ga, nsga2, random, nlopt:ALGO) on a gait or benchmark problem; writes "
    "DIR/front.csv, DIR/history.csv, DIR/checkpoint/ and, for gaits, DIR/best.toml",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      app.add_option("--optimiser", a->job.optimiser,
                     "ga | nsga2 | random | nlopt:LN_BOBYQA|LN_COBYLA|LN_NELDERMEAD|LN_SBPLX")
          ->capture_default_str();
      app.add_option("--gait", a->gait, "basic | tripod (the problem gait-<gait>)");
      app.add_option(
          "--problem", a->problem,
          "Any problem: gait-basic, gait-tripod, sum-of-values, zdt1..zdt6, dtlz1..dtlz7");
      gaitlab::cli::add_input_file(app, "--space", a->job.problem_config.space,
                                   "Parameter space file (TOML; gait problems only)");
      app.add_option("--objectives", a->objectives,
                     "Gait objectives by name, each once: speed, lateral, rotation, gyro, fitness "
                     "(default: fitness for ga and nlopt, all four others for nsga2 and random)");
      gaitlab::cli::add_count(app, "--dtlz-objectives", a->job.problem_config.objectives,
                              "Number of objectives of a DTLZ problem", 2,
                              gaitlab::cli::kMaxObjectives);
      gaitlab::cli::add_count(app, "--population", a->population,
                              "Population size of ga, nsga2 and random (default: the optimiser's)",
                              1, gaitlab::cli::kMaxPopulation);
      gaitlab::cli::add_count(app, "--generations", a->job.generations,
                              "Generations after the initial one", 1, gaitlab::cli::kMaxGenerations)
          ->capture_default_str();
      gaitlab::cli::add_count(app, "--evaluations", a->job.evaluations,
                              "Evaluation budget (0: none)", 0, gaitlab::cli::kMaxEvaluations);
      gaitlab::cli::add_seed(app, a->job.seed);
      gaitlab::cli::add_threads(app, a->job.threads);
      gaitlab::cli::add_input_file(
          app, "--start", a->job.start,
          "Start point: walk parameters (.toml) or a front file (.csv, first row)");
      app.add_option("--constraint", a->constraints,
                     "nlopt:LN_COBYLA: objective no worse than a value, e.g. gyro<=40");
      app.add_option("--weights", a->weights, "nlopt: weighted sum of the objectives, w1,w2,...");
      app.add_flag("--around-start", a->job.optimiser_config.around_start,
                   "nsga2: initial population around the start point (default: uniform)");
      gaitlab::cli::add_out(app, a->job.out, "Run folder");
      app.add_flag("--resume", a->job.resume, "Continue the run in --out (generations may rise)");
      gaitlab::cli::add_json(app, a->json, "Machine-readable summary on stdout");
      app.callback([a] {
        using namespace gaitlab;
        auto& job = a->job;
        if (!a->gait.empty() && !a->problem.empty())
          throw InputError("give --gait or --problem, not both");
        if (!a->gait.empty()) {
          if (a->gait != "basic" && a->gait != "tripod")
            throw InputError("unknown gait '" + a->gait + "' (valid: basic, tripod)");
          job.problem = "gait-" + a->gait;
        } else if (!a->problem.empty()) {
          job.problem = a->problem;
        }
        const bool scalar = job.optimiser == "ga" || job.optimiser.rfind("nlopt:", 0) == 0;
        const bool nlopt = job.optimiser.rfind("nlopt:", 0) == 0;
        const bool gait = job.problem.rfind("gait-", 0) == 0;
        // Options the chosen optimiser or problem would silently ignore are mistakes.
        auto ignored = [](const std::string& flag, const std::string& applies) {
          throw InputError(flag + " applies to " + applies + " only");
        };
        if (!gait && !job.problem_config.space.empty())
          ignored("--space", "gait problems (not '" + job.problem + "')");
        if (!gait && !a->objectives.empty())
          ignored("--objectives", "gait problems (not '" + job.problem + "')");
        if (job.problem_config.objectives && job.problem.rfind("dtlz", 0) != 0)
          ignored("--dtlz-objectives", "DTLZ problems (not '" + job.problem + "')");
        if (nlopt && a->population) ignored("--population", "ga, nsga2 and random");
        if (!nlopt && !a->weights.empty()) ignored("--weights", "nlopt:* optimisers");
        if (job.optimiser != "nsga2" && job.optimiser_config.around_start)
          ignored("--around-start", "nsga2");
        if (job.optimiser == "ga" && a->population && a->population <= GaOptions{}.elites)
          throw InputError("--population " + std::to_string(a->population) +
                           " is too small for ga: it carries its best " +
                           std::to_string(GaOptions{}.elites) +
                           " over unchanged, so it needs --population >= " +
                           std::to_string(GaOptions{}.elites + 1));
        std::string objectives = !a->objectives.empty()
                                     ? a->objectives
                                     : (scalar ? "fitness" : "speed,lateral,rotation,gyro");
        const std::vector<std::string> names =
            gaitlab::cli::parse_names(objectives, "--objectives");
        for (auto& n : names) (void)rollout_objective(n);  // unknown names: exit 2 with the list
        job.problem_config.gait_objectives = names;
        job.optimiser_config.population = a->population;
        if (!a->weights.empty()) {
          job.optimiser_config.scalarisation = Scalarisation::weighted_sum;
          job.optimiser_config.weights =
              gaitlab::cli::parse_list(a->weights, "--weights", names.size());
        }
        for (auto& c : a->constraints) {
          const auto at = c.find("<=") != std::string::npos ? c.find("<=") : c.find(">=");
          if (at == std::string::npos)
            throw InputError("--constraint '" + c + "': expected NAME<=VALUE or NAME>=VALUE");
          const std::string name = c.substr(0, at);
          std::size_t k = names.size();
          for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) k = i;
          if (k == names.size())
            throw InputError("--constraint '" + c + "': '" + name + "' is not among --objectives");
          job.optimiser_config.constraints.push_back(
              {k, gaitlab::cli::parse_list(c.substr(at + 2), "--constraint", 1)[0]});
          job.optimiser_config.scalarisation = Scalarisation::constrained;
        }
        const auto out = run_job(job);
        nlohmann::ordered_json j{{"out", job.out},
                                 {"optimiser", job.optimiser},
                                 {"problem", job.problem},
                                 {"generations", out.run.generations},
                                 {"evaluations", out.run.evaluations},
                                 {"seconds", out.run.elapsed_s},
                                 {"population", out.run.population.size()},
                                 {"best_fitness", out.has_best ? nlohmann::json(out.best_fitness)
                                                               : nlohmann::json(nullptr)}};
        if (a->json)
          std::cout << j.dump() << "\n";
        else
          std::cout << "done: " << out.run.generations << " generations, " << out.run.evaluations
                    << " evaluations, " << out.run.elapsed_s << " s; best "
                    << (out.has_best ? std::to_string(out.best_fitness) : "none") << "; results in "
                    << job.out << "/\n";
      });
    }};
}  // namespace
