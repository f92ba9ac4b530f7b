// gaitlab optimise: one optimiser on one problem, checkpointed into --out.
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <tuple>

#include "apps/command.hpp"
#include "apps/walk_options.hpp"
#include "benchmarks/problems.hpp"
#include "core/error.hpp"
#include "core/mpi.hpp"
#include "driver/optimise_job.hpp"
#include "objectives/objectives.hpp"
#include "optimisers/ga.hpp"
#include "optimisers/registry.hpp"

namespace {
struct Args {
  gaitlab::OptimiseJob job;
  gaitlab::cli::PhysicsChoice physics;
  std::vector<std::string> engines;  // --engines
  std::string gait;
  std::string problem;
  std::string objectives;
  std::size_t population = 0;
  std::vector<std::string> constraints;
  std::string weights;
  std::vector<std::string> settings;
  bool json = false;
  bool no_cache = false;
  CLI::Option* every = nullptr;    // --checkpoint-every
  CLI::Option* seconds = nullptr;  // --checkpoint-seconds
};

gaitlab::cli::Register reg{
    "optimise",
    "Run an optimiser (--optimiser lists them) on a gait or benchmark problem; writes "
    "DIR/front.csv, DIR/history.csv, DIR/checkpoint/ and, for gaits, DIR/best.toml (and "
    "DIR/front/<row>.toml for every front row of a multi-objective run)",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      app.footer(gaitlab::mpi::compiled()
                     ? "MPI: this build has MPI. Under `mpirun -np N` or `srun`, rank 0 runs the "
                       "optimiser and writes every file; ranks 1..N-1 evaluate (--threads each); "
                       "results are bit-identical for any rank and thread count."
                     : "MPI: this build has no MPI (CMake did not find it): one process, "
                       "--threads only.");
      app.add_option("--optimiser", a->job.optimiser, gaitlab::optimiser_list_text())
          ->capture_default_str();
      app.add_option("--gait", a->gait, "basic | tripod (the problem gait-<gait>)");
      app.add_option(
          "--problem", a->problem,
          "Any problem: gait-basic, gait-tripod, sum-of-values, zdt1..zdt6, dtlz1..dtlz7, "
          "wfg1..wfg9, c1-dtlz1, c2-dtlz2, bnh, osy; NAME:M for a DTLZ, WFG or C-DTLZ problem "
          "with M objectives (dtlz2:5)");
      gaitlab::cli::add_wfg_parameters(app, a->job.problem_config.position,
                                       a->job.problem_config.distance);
      gaitlab::cli::add_input_file(app, "--space", a->job.problem_config.space,
                                   "Parameter space file (TOML; gait problems only)");
      gaitlab::cli::add_physics_options(app, a->physics);
      app.add_option("--engines", a->engines,
                     "Robust over engines: every point runs on each (bullet,mujoco) and is "
                     "scored by the worst of them, objectives and honesty metrics alike "
                     "(gait problems; instead of --engine)")
          ->delimiter(',');
      app.add_option(
          "--objectives", a->objectives,
          "Gait objectives by name, each once: speed, lateral, rotation, gyro, fitness "
          "(default: fitness for a single-objective optimiser, the four others for the rest)");
      gaitlab::cli::add_count(
          app, "--population", a->population,
          "Population size of " + gaitlab::optimisers_taking("population") +
              " (default: the optimiser's; nsga3 and moead: from their reference directions)",
          1, gaitlab::cli::kMaxPopulation);
      gaitlab::cli::add_count(
          app, "--generations", a->job.generations,
          "Generations after the initial one (default 10, none with --evaluations)", 1,
          gaitlab::cli::kMaxGenerations);
      gaitlab::cli::add_count(
          app, "--evaluations", a->job.evaluations,
          "Evaluation budget, never exceeded (the last generation is cut to fit; 0: none)", 0,
          gaitlab::cli::kMaxEvaluations);
      gaitlab::cli::add_seed(app, a->job.seed);
      gaitlab::cli::add_threads(app, a->job.threads);
      gaitlab::cli::add_input_file(
          app, "--start", a->job.start,
          "Start point: walk parameters (.toml) or a front file (.csv, first row)");
      app.add_option("--constraint", a->constraints,
                     "NAME<=VALUE or NAME>=VALUE on an objective or metric (e.g. gyro<=40, "
                     "slip_ratio<=0.2), in its own unit; points that break one are infeasible "
                     "(an optimiser that cannot take constraints refuses them, exit 2)");
      app.add_option("--weights", a->weights,
                     "nlopt: minimise the weighted sum of the objectives (maximised ones "
                     "negated), w1,w2,...; with --constraint, subject to the constraints");
      app.add_flag("--around-start", a->job.optimiser_config.around_start,
                   "nsga2: initial population around the start point (default: uniform)");
      app.add_option("--set", a->settings,
                     "KEY=VALUE: one of the optimiser's own settings, repeatable (default in "
                     "brackets). " +
                         gaitlab::cli::settings_help());
      gaitlab::cli::add_out(app, a->job.out, "Run folder");
      app.add_flag("--resume", a->job.resume, "Continue the run in --out (generations may rise)");
      a->every = gaitlab::cli::add_count(
          app, "--checkpoint-every", a->job.checkpoint_every,
          "Checkpoint at least every N generations (the first and last always): a kill loses at "
          "most N - 1, --resume ends the same; given alone, it replaces the 1 s default",
          1, gaitlab::cli::kMaxGenerations);
      a->seconds =
          app.add_option("--checkpoint-seconds", a->job.checkpoint_seconds,
                         "Checkpoint a generation ending S s or more after the last checkpoint "
                         "(default 1: every generation of a gait run; 0: every generation)")
              ->check(gaitlab::cli::real_in(0, 1e6, "s"));
      app.add_flag("--no-cache", a->no_cache,
                   "Simulate every requested point, repeats too (outputs are the same either way)");
      gaitlab::cli::add_json(app, a->json, "Machine-readable summary on stdout");
      gaitlab::cli::add_quiet(app, a->job.quiet);
      app.callback([a] {
        using namespace gaitlab;
        auto& job = a->job;
        // --checkpoint-every alone means exactly that cadence, without the 1 s time rule.
        if (a->every->count() && !a->seconds->count())
          job.checkpoint_seconds = std::numeric_limits<double>::infinity();
        if (!a->gait.empty() && !a->problem.empty())
          throw InputError("give --gait or --problem, not both");
        if (!a->gait.empty()) {
          if (a->gait != "basic" && a->gait != "tripod")
            throw InputError("unknown gait '" + a->gait + "' (valid: basic, tripod)");
          job.problem = "gait-" + a->gait;
        } else if (!a->problem.empty()) {
          job.problem = a->problem;
        }
        const auto kind = optimiser_kind(job.optimiser);  // unknown: exit 2 with the list
        const ProblemTraits traits = problem_traits(job.problem);
        // Options the chosen optimiser or problem would silently ignore are mistakes.
        auto ignored = [](const std::string& flag, const std::string& applies) {
          throw InputError(flag + " applies to " + applies + " only");
        };
        if (!traits.space_file && !job.problem_config.space.empty())
          ignored("--space", "gait problems (not '" + job.problem + "')");
        if (!traits.objective_choice && !a->objectives.empty())
          ignored("--objectives", "gait problems (not '" + job.problem + "')");
        job.problem_config.rollout.physics = cli::physics_options(a->physics);
        for (const auto& name : a->engines)
          job.problem_config.engines.push_back(engine_from_name(name, "--engines"));
        if (!a->engines.empty() && !traits.physics)
          ignored("--engines", "gait problems (not '" + job.problem + "')");
        if (a->engines.size() == 1)
          throw InputError("--engines needs two engines (bullet,mujoco); one is --engine");
        if (!a->engines.empty() &&
            job.problem_config.rollout.physics.engine != PhysicsOptions{}.engine)
          throw InputError("--engine and --engines: give one of them");
        {
          const PhysicsOptions d, &p = job.problem_config.rollout.physics;
          if (!traits.physics && (p.engine != d.engine || p.substeps != d.substeps ||
                                  p.servo != d.servo || p.kp != d.kp || p.kd != d.kd))
            ignored("--engine, --substeps, --servo, --kp and --kd",
                    "gait problems (not '" + job.problem + "')");
        }
        // NAME:M (dtlz2:5): stored as the name and M, as the experiment stores its runs.
        if (split_problem_spec(job.problem).second) (void)make_problem(job.problem);  // takes M?
        std::tie(job.problem, job.problem_config.objectives) = split_problem_spec(job.problem);
        gaitlab::cli::check_wfg_parameters(job.problem, job.problem_config.position,
                                           job.problem_config.distance);
        if (a->population && !optimiser_takes(job.optimiser, "population"))
          ignored("--population", optimisers_taking("population"));
        if (!a->weights.empty() && !optimiser_takes(job.optimiser, "weights"))
          ignored("--weights", optimisers_taking("weights") + " (not '" + job.optimiser + "')");
        if (job.optimiser_config.around_start && !optimiser_takes(job.optimiser, "around_start"))
          ignored("--around-start", optimisers_taking("around_start"));
        if (job.optimiser == "ga" && a->population && a->population <= GaOptions{}.elites)
          throw InputError("--population " + std::to_string(a->population) +
                           " is too small for ga: it carries its best " +
                           std::to_string(GaOptions{}.elites) +
                           " over unchanged, so it needs --population >= " +
                           std::to_string(GaOptions{}.elites + 1));
        if (a->objectives.empty()) {
          give_objectives_for(job.problem_config, job.problem, kind);
        } else {
          const auto names = gaitlab::cli::parse_names(a->objectives, "--objectives");
          for (auto& n : names) (void)rollout_objective(n);  // unknown: exit 2 with the list
          job.problem_config.gait_objectives = names;
        }
        job.optimiser_config.population = a->population;
        if (!a->weights.empty()) {
          // With --constraint: the weighted sum subject to the constraints.
          job.optimiser_config.scalarisation = Scalarisation::weighted_sum;
          // One per objective of the problem (run_job checks the count against it).
          job.optimiser_config.weights = gaitlab::cli::parse_list(a->weights, "--weights");
        }
        job.optimiser_config.settings = canonical_settings(job.optimiser, a->settings, "--set");
        if (!a->settings.empty()) try {  // ranges, some against the population
            (void)make_optimiser(job.optimiser, job.optimiser_config);
          } catch (const InputError& e) {
            throw InputError(std::string("--set: ") + e.what());
          }
        job.constraints = a->constraints;
        job.cache = !a->no_cache;
        const auto out = run_job(job);
        const auto info = out.problem->objectives();
        nlohmann::ordered_json best = nullptr;
        if (out.has_best) {
          const auto& e = out.run.population[out.best].eval;
          nlohmann::ordered_json objectives;
          for (std::size_t k = 0; k < info.size(); ++k)
            objectives[info[k].name] = {
                {"value", e.objectives[k]},
                {"unit", info[k].unit},
                {"sense", info[k].sense == Sense::maximise ? "maximise" : "minimise"}};
          best = {{"individual", out.best}, {"value", out.best_value}, {"objectives", objectives}};
        }
        nlohmann::ordered_json j{{"out", job.out},
                                 {"optimiser", job.optimiser},
                                 {"problem", job.problem},
                                 {"generations", out.run.generations},
                                 {"evaluations", out.run.evaluations},
                                 {"session_evaluations", out.run.session_evaluations},
                                 {"cache_hits", out.run.cache_hits},
                                 {"stopped_by", describe(out.run.stop)},
                                 {"seconds", out.run.elapsed_s},
                                 {"population", out.run.population.size()},
                                 {"criterion", out.criterion.describe(*out.problem)},
                                 {"front_size", out.front_size},
                                 {"best", best},
                                 {"summary", out.best_text}};
        if (!std::isnan(out.hypervolume))
          j["hypervolume"] = {{"value", out.hypervolume}, {"reference", out.reference}};
        if (!out.start_source.empty()) j["start"] = out.start_source;
        if (a->json) {
          std::cout << j.dump() << "\n";
          return;
        }
        if (!out.start_source.empty()) std::cout << "start: " << out.start_source << "\n";
        std::cout << "done: " << out.run.generations << " generations, " << out.run.evaluations
                  << " evaluations (this session " << out.run.session_evaluations << ", "
                  << out.run.cache_hits << " of them cache hits), " << out.run.elapsed_s
                  << " s; stopped by the " << describe(out.run.stop) << "; " << out.best_text
                  << "; results in " << job.out << "/\n";
      });
    }};
}  // namespace
