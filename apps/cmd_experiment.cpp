// gaitlab experiment: the grid problem x optimiser x seed, resumable, with indicators and a
// statistical summary (studies/experiment.hpp).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "core/error.hpp"
#include "optimisers/registry.hpp"
#include "studies/experiment.hpp"

namespace {
struct Args {
  std::string problems, optimisers, preset;
  std::vector<std::string> variants, constraints;
  std::size_t seeds = 0;
  std::size_t evaluations = 0, generations = 0, population = 0;
  gaitlab::ExperimentOptions options;
  bool json = false;
  std::string shard;
  std::string engine = "bullet";
};

gaitlab::cli::Register reg{
    "experiment",
    "Run every optimiser on every problem for seeds 1..N (resumable), then write DIR/runs.csv, "
    "history.csv, summary.md/.csv (median, IQR, rank-sum p-values) and references.csv",
    [](CLI::App& app) {
      auto a = std::make_shared<Args>();
      app.add_option("--problems", a->problems,
                     "Comma-separated problems: zdt1..zdt6, dtlz1..dtlz7, sum-of-values, "
                     "gait-basic, gait-tripod; NAME:M for a scalable benchmark with M objectives "
                     "(dtlz2:5)");
      app.add_option("--optimisers", a->optimisers,
                     "Comma-separated optimisers, or names given by --variant: " +
                         gaitlab::optimiser_list_text());
      app.add_option(
          "--constraint", a->constraints,
          "NAME<=VALUE or NAME>=VALUE on an objective or metric, for every run (e.g. "
          "slip_ratio<=0.2 on a gait); fronts and indicators count feasible points only");
      app.add_option("--engine", a->engine,
                     "Physics engine of the gait problems' rollouts: bullet or mujoco")
          ->capture_default_str();
      app.add_option("--variant", a->variants,
                     "NAME=OPTIMISER:KEY=VALUE,KEY=VALUE: an optimiser with its own settings under "
                     "NAME, to list in --optimisers beside others (e.g. "
                     "nsga2-eta5=nsga2:eta_c=5,eta_m=5); repeatable. Settings: `gaitlab info "
                     "--settings`");
      gaitlab::cli::add_count(app, "--seeds", a->seeds,
                              "Runs per cell; run k uses seed k (k = 1..N)", 1,
                              gaitlab::cli::kMaxSeeds);
      gaitlab::cli::add_count(app, "--evaluations", a->evaluations, "Evaluation budget per run", 1,
                              gaitlab::cli::kMaxEvaluations);
      gaitlab::cli::add_count(app, "--generations", a->generations, "Generation budget per run", 1,
                              gaitlab::cli::kMaxGenerations);
      gaitlab::cli::add_count(app, "--population", a->population,
                              "Population size (default: each optimiser's)", 1,
                              gaitlab::cli::kMaxPopulation);
      gaitlab::cli::add_out(app, a->options.out, "Experiment folder");
      gaitlab::cli::add_threads(
          app, a->options.threads,
          "Threads (0: all cores): runs side by side, one thread each, when the grid has more runs "
          "than threads, else all of them for each run; results never depend on it");
      app.add_option("--baseline", a->options.baseline,
                     "Optimiser the rank-sum tests compare against (default: the first)");
      app.add_option("--preset", a->preset,
                     "deb2002: NSGA-II, population 100, 250 generations, 10 seeds on ZDT1-4, ZDT6 "
                     "and DTLZ2, compared with Deb et al. 2002 Tables II/III");
      app.add_option("--shard", a->shard,
                     "K/N: run only the K-th of N slices of the grid (every N-th run) into the "
                     "same folder, for job arrays; shards may run at once. Then --merge (or a run "
                     "without --shard) writes the summary files");
      app.add_flag("--merge", a->options.merge,
                   "Write runs.csv, summary.md, ... from the shards' runs; refuse if one is not "
                   "done");
      gaitlab::cli::add_json(app, a->json, "Machine-readable summary on stdout");
      gaitlab::cli::add_quiet(app, a->options.quiet);
      app.callback([a] {
        using namespace gaitlab;
        ExperimentOptions o;
        if (!a->preset.empty()) {
          if (a->preset != "deb2002")
            throw InputError("unknown preset '" + a->preset + "' (valid: deb2002)");
          if (!a->problems.empty() || !a->optimisers.empty() || a->seeds || a->evaluations ||
              a->generations || a->population || !a->variants.empty() || !a->constraints.empty())
            throw InputError(
                "--preset deb2002 fixes the grid: drop --problems, --optimisers, --seeds, "
                "--evaluations, --generations, --population, --variant and --constraint");
          o = deb2002_options();
        } else {
          o.problems = a->problems.empty() ? std::vector<std::string>{}
                                           : gaitlab::cli::parse_names(a->problems, "--problems");
          o.optimisers = a->optimisers.empty()
                             ? std::vector<std::string>{}
                             : gaitlab::cli::parse_names(a->optimisers, "--optimisers");
          o.seeds = a->seeds;
          o.evaluations = a->evaluations;
          o.generations = a->generations;
          o.population = a->population;
          o.constraints = a->constraints;
          o.engine = engine_from_name(a->engine, "--engine");
          for (const auto& text : a->variants) {
            auto [name, variant] = parse_variant(text, "--variant");
            if (!o.variants.emplace(name, variant).second)
              throw InputError("--variant: '" + name + "' given twice");
          }
        }
        o.out = a->options.out;
        o.threads = a->options.threads;
        o.baseline = a->options.baseline;
        o.quiet = a->options.quiet;
        o.merge = a->options.merge;
        if (!a->shard.empty()) cli::parse_shard(a->shard, o.shard_index, o.shard_count);
        const auto r = run_experiment(o);
        const std::string shard =
            o.shard_count ? std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count)
                          : "";
        if (a->json) {
          nlohmann::ordered_json refs = nlohmann::ordered_json::object();
          for (auto& [name, point] : r.references) refs[name] = point;
          nlohmann::ordered_json j{{"out", o.out},           {"runs", r.runs.size()},
                                   {"executed", r.executed}, {"resumed", r.resumed},
                                   {"skipped", r.skipped},   {"references", refs},
                                   {"files", r.files},       {"runs_by_rank", r.runs_by_rank}};
          if (!shard.empty()) {
            j["shard"] = shard;
            j["runs"] = r.shard_runs;
          }
          std::cout << j.dump() << "\n";
        } else if (!shard.empty()) {
          std::cout << "done: shard " << shard << ", " << r.shard_runs << " runs (" << r.executed
                    << " run now, " << r.resumed << " of them resumed, " << r.skipped
                    << " already complete); when every shard is done, `gaitlab experiment ... "
                       "--merge` writes "
                    << o.out << "/summary.md\n";
        } else {
          std::cout << "done: " << r.runs.size() << " runs (" << r.executed << " run now, "
                    << r.resumed << " of them resumed, " << r.skipped
                    << " already complete); summary in " << o.out << "/summary.md\n";
        }
      });
    }};
}  // namespace
