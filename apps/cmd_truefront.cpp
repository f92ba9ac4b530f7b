// gaitlab truefront: a sample of a benchmark problem's analytic Pareto front (for plots).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "benchmarks/problems.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "driver/run_folder.hpp"

namespace {

struct TruefrontArgs {
  std::string problem;                     // benchmark name
  std::size_t position = 0, distance = 0;  // WFG k and l, 0: default
  std::size_t points = 0;                  // requested sample size (> 0)
  std::string out;                         // CSV to write
  bool force = false;                      // replace an existing --out file
  bool json = false;
};

// ", k 4, l 20" for WFG, else nothing.
std::string settings_words(const gaitlab::Problem& problem) {
  std::string out;
  for (const auto& [key, value] : problem.settings())
    out += ", " +
           std::string(key == "position"   ? "k "
                       : key == "distance" ? "l "
                                           : key + " ") +
           value;
  return out;
}

void run(const TruefrontArgs& args) {
  gaitlab::cli::check_wfg_parameters(args.problem, args.position, args.distance);
  auto problem = gaitlab::make_benchmark(args.problem, 0, args.position, args.distance);
  if (args.points == 0) throw gaitlab::InputError("--points must be at least 1, got 0");
  gaitlab::check_output_file(args.out, "--out", args.force);
  const auto front = problem->true_front(args.points);
  const auto info = problem->objectives();
  gaitlab::CsvTable t;
  t.comments.push_back("gaitlab truefront: analytic Pareto front of " + problem->name() + " (" +
                       std::to_string(info.size()) + " objectives), " +
                       std::to_string(front.size()) + " points (" + std::to_string(args.points) +
                       " requested)" + settings_words(*problem));
  std::string spec;
  for (auto& o : info) spec += (spec.empty() ? "" : ",") + o.name + ":min";
  t.comments.push_back("objectives: " + spec);
  t.comments.push_back("units: dimensionless (-)");
  for (auto& o : info) t.columns.push_back(o.name);
  for (auto& p : front) {
    std::vector<std::string> row;
    for (double v : p) row.push_back(gaitlab::format_double(v));
    t.rows.push_back(row);
  }
  gaitlab::write_csv(args.out, t);
  if (args.json)
    std::cout << nlohmann::json{{"problem", problem->name()},
                                {"objectives", info.size()},
                                {"points", front.size()},
                                {"requested", args.points},
                                {"out", args.out}}
                     .dump(2)
              << "\n";
  else
    std::cout << "wrote " << front.size() << " points of the " << problem->name()
              << " Pareto front -> " << args.out << "\n";
}

gaitlab::cli::Register reg{
    "truefront", "Write a sample of a benchmark problem's analytic Pareto front to CSV",
    [](CLI::App& app) {
      auto args = std::make_shared<TruefrontArgs>();
      gaitlab::cli::add_benchmark_problem(app, args->problem, args->position, args->distance,
                                          "Benchmark problem")
          ->required();
      gaitlab::cli::add_count(
          app, "--points", args->points,
          "Number of points (DTLZ1-4, WFG4-9: largest lattice <= N; WFG1-3, C2-DTLZ2: at most N)",
          1, gaitlab::cli::kMaxFrontPoints)
          ->required();
      gaitlab::cli::add_out(app, args->out, "CSV file to write");
      app.add_flag("--force", args->force, "Replace an existing --out file");
      gaitlab::cli::add_json(app, args->json, "Print a JSON summary");
      app.callback([args] { run(*args); });
    }};

}  // namespace
