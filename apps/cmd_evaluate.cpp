// gaitlab evaluate: objective values of a benchmark problem at given decision vectors.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.hpp"
#include "benchmarks/problems.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"

namespace {

struct EvaluateArgs {
  std::string problem;                     // benchmark name
  std::size_t position = 0, distance = 0;  // WFG k and l, 0: default
  std::string in;                          // decision vectors, one per row
  std::string out;                         // objective values
  bool force = false;                      // replace an existing --out file
  bool json = false;
};

bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(b, ec) && fs::equivalent(a, b, ec)) return true;
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

void run(const EvaluateArgs& args) {
  gaitlab::cli::check_wfg_parameters(args.problem, args.position, args.distance);
  auto problem = gaitlab::make_benchmark(args.problem, 0, args.position, args.distance);
  if (same_file(args.in, args.out))
    throw gaitlab::InputError("--out '" + args.out +
                              "' is the input file; refusing to overwrite it");
  const std::size_t n = problem->dimension();
  const auto names = problem->variable_names();
  // A file of numbers only (no header) is all data: its columns are the variables in order.
  gaitlab::CsvOptions options;
  options.headerless_columns = names;
  const gaitlab::CsvTable table = gaitlab::read_csv(args.in, options);

  // Columns named x0..x{n-1} or, as in a front or population file, x.x0..x.x{n-1} (any order,
  // others ignored); else exactly n columns of other names, in order.
  std::vector<std::size_t> cols;
  auto all_named = [&](auto column_name) {
    for (auto& name : names)
      if (!table.has_column(column_name(name))) return false;
    for (auto& name : names) cols.push_back(table.column(column_name(name)));
    return true;
  };
  const bool named = all_named([](const std::string& v) { return v; }) ||
                     all_named([](const std::string& v) { return gaitlab::gene_column(v); });
  if (!named && table.columns.size() == n) {
    for (std::size_t i = 0; i < n; ++i) cols.push_back(i);
  } else if (!named) {
    throw gaitlab::InputError("'" + args.in + "' has " + std::to_string(table.columns.size()) +
                              " columns; " + problem->name() + " needs " + std::to_string(n) +
                              " decision variables (all columns, or columns x0..x" +
                              std::to_string(n - 1) + " or x.x0..x.x" + std::to_string(n - 1) +
                              ")");
  }
  if (table.rows.empty()) throw gaitlab::InputError("'" + args.in + "' has no data rows");

  const auto lo = problem->lower(), hi = problem->upper();
  const auto info = problem->objectives();
  gaitlab::CsvTable out;
  out.comments.push_back("gaitlab evaluate: objectives of " + problem->name() + " (" +
                         std::to_string(info.size()) + " objectives) at the decision vectors of " +
                         args.in);
  std::string spec;
  for (auto& o : info) spec += (spec.empty() ? "" : ",") + o.name + ":min";
  out.comments.push_back("objectives: " + spec);
  out.comments.push_back("units: dimensionless (-); one row per input row, same order");
  // A constrained benchmark's constraint functions g_j (met when <= 0), then Deb's verdict.
  const auto g_names = problem->metric_names();
  if (!g_names.empty())
    out.comments.push_back("constraints: " + std::to_string(g_names.size()) +
                           " functions g_j, met when g_j <= 0; feasible 1 or 0; violation: sum "
                           "over broken g_j of g_j / (g_j + 1) (core/constrained_problem.hpp)");
  for (auto& o : info) out.columns.push_back(o.name);
  for (auto& g : g_names) out.columns.push_back(g);
  if (!g_names.empty()) out.columns.insert(out.columns.end(), {"feasible", "violation"});
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    gaitlab::Vector x(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = table.number(r, cols[i]);  // NaN / text: InputError naming row and column
      if (x[i] < lo[i] || x[i] > hi[i])
        throw gaitlab::InputError("row " + std::to_string(r + 1) + ", column '" +
                                  table.columns[cols[i]] + "': " + gaitlab::format_double(x[i]) +
                                  " outside the bounds [" + gaitlab::format_double(lo[i]) + ", " +
                                  gaitlab::format_double(hi[i]) + "] of " + problem->name());
    }
    const auto e = problem->evaluate(x);
    std::vector<std::string> row;
    for (double f : e.objectives) row.push_back(gaitlab::format_double(f));
    if (!g_names.empty()) {
      for (double g : e.metrics) row.push_back(gaitlab::format_double(g));
      row.push_back(e.feasible ? "1" : "0");
      row.push_back(gaitlab::format_double(e.violation));
    }
    out.rows.push_back(row);
  }
  gaitlab::check_output_file(args.out, "--out", args.force);  // input errors are named first
  gaitlab::write_csv(args.out, out);
  if (args.json) {
    nlohmann::json j{{"problem", problem->name()},
                     {"objectives", info.size()},
                     {"variables", n},
                     {"rows", out.rows.size()},
                     {"headerless", table.headerless},
                     {"in", args.in},
                     {"out", args.out}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "read " << table.rows.size() << " rows of " << args.in
              << (table.headerless ? " (no header: columns are the variables in order)" : "")
              << "; evaluated " << out.rows.size() << " decision vectors of " << problem->name()
              << " -> " << args.out << "\n";
  }
}

gaitlab::cli::Register reg{
    "evaluate",
    "Evaluate a benchmark problem (ZDT/DTLZ/WFG/constrained) at decision vectors from a CSV",
    [](CLI::App& app) {
      auto args = std::make_shared<EvaluateArgs>();
      gaitlab::cli::add_benchmark_problem(app, args->problem, args->position, args->distance,
                                          "Benchmark problem")
          ->required();
      gaitlab::cli::add_input_file(
          app, "--in", args->in,
          "CSV of decision vectors: columns x0..x{n-1} (or x.x0.. as in front.csv), "
          "else n columns in order; a file of numbers only has no header")
          ->required();
      gaitlab::cli::add_out(app, args->out, "CSV of objective values to write");
      app.add_flag("--force", args->force, "Replace an existing --out file");
      app.add_flag("--json", args->json, "Print a JSON summary");
      app.callback([args] { run(*args); });
    }};

}  // namespace
