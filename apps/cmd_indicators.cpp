// gaitlab indicators: hypervolume and distance indicators of an obtained front.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "analysis/indicators.hpp"
#include "apps/command.hpp"
#include "benchmarks/problems.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"

namespace {

struct IndicatorArgs {
  std::string front;    // CSV of objective vectors
  std::string problem;  // benchmark whose true front the distance indicators need
  std::size_t position = 0, distance = 0;  // WFG k and l, 0: default
  std::string reference;   // "r1,r2,..." in the file's units and senses; empty: default
  bool normalise = false;  // map by the true front's ideal/nadir first (needs --problem)
  bool json = false;
};

constexpr std::size_t truth_points = 500;  // Deb 2002's 500 uniformly spaced true-front points

struct Front {
  std::vector<std::string> names;
  std::vector<bool> maximised;
  std::vector<gaitlab::Vector> points;  // minimised: maximised columns negated, each point once
  std::vector<std::size_t> row_of;      // file row (0-based) of each point
  std::size_t rows = 0;                 // data rows read (points plus repeated points)
};

// A gaitlab front file names its objective columns and senses in "# objectives:" (every other
// column, genes included, is ignored); any other CSV is taken to be all objectives, minimised.
// A front is a set: a repeated objective vector would weigh twice in GD, IGD and spread, so it
// is kept once (its first row).
Front read_front(const std::string& path) {
  const gaitlab::CsvTable t = gaitlab::read_csv(path);
  Front f;
  std::vector<std::size_t> cols;
  const std::string spec = t.comment_value("objectives");
  if (spec.empty()) {
    for (std::size_t i = 0; i < t.columns.size(); ++i) {
      cols.push_back(i);
      f.names.push_back(t.columns[i]);
      f.maximised.push_back(false);
    }
  } else {
    std::stringstream in(spec);
    std::string item;
    while (std::getline(in, item, ',')) {
      while (!item.empty() && item.front() == ' ') item.erase(item.begin());
      while (!item.empty() && item.back() == ' ') item.pop_back();
      const auto colon = item.rfind(':');
      const std::string sense = colon == std::string::npos ? "" : item.substr(colon + 1);
      if (sense != "min" && sense != "max")
        throw gaitlab::InputError("'" + path + "': objective '" + item +
                                  "' in '# objectives:' is not name:min or name:max");
      const std::string name = item.substr(0, colon);
      cols.push_back(t.column(name));
      f.names.push_back(name);
      f.maximised.push_back(sense == "max");
    }
  }
  if (t.rows.empty()) throw gaitlab::InputError("'" + path + "' has no data rows");
  std::set<gaitlab::Vector> seen;  // O(N log N): a million rows take seconds, not hours
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    gaitlab::Vector p;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const double v = t.number(r, cols[i]);  // NaN / text: InputError naming row and column
      p.push_back(f.maximised[i] ? -v : v);
    }
    if (seen.insert(p).second) {
      f.points.push_back(std::move(p));
      f.row_of.push_back(r);
    }
  }
  f.rows = t.rows.size();
  return f;
}

// Every printed number is finite: an indicator that overflows is the input's fault (values near
// the double range, whose differences or products exceed it). Names the input that causes it.
void require_finite(double v, const char* indicator, const Front& front, const IndicatorArgs& args,
                    const gaitlab::Vector& ref) {
  if (std::isfinite(v)) return;
  const gaitlab::Normalisation box = gaitlab::normalisation_of(front.points);
  bool front_overflows = false;
  for (std::size_t i = 0; i < box.ideal.size(); ++i)
    front_overflows = front_overflows || !std::isfinite(box.nadir[i] - box.ideal[i]);
  bool ref_finite = true;
  for (double r : ref) ref_finite = ref_finite && std::isfinite(r);
  const std::string cause = !args.reference.empty() && !front_overflows
                                ? "--reference " + args.reference
                                : "'" + args.front + "'";
  throw gaitlab::InputError(cause + ": " + indicator + " is not finite (" +
                            gaitlab::format_double(v) + "): " +
                            (ref_finite ? "objective values and reference are so far apart that "
                                          "their differences or products overflow a double"
                                        : "the default reference overflows a double") +
                            "; rescale the objectives or use --normalise");
}

void run(const IndicatorArgs& args) {
  std::unique_ptr<gaitlab::BenchmarkProblem> problem;
  if ((args.position != 0 || args.distance != 0) && args.problem.empty())
    throw gaitlab::InputError(std::string(args.position != 0 ? "--position" : "--distance") +
                              " needs --problem (a WFG problem's k and l)");
  gaitlab::cli::check_wfg_parameters(args.problem, args.position, args.distance);
  if (!args.problem.empty())
    problem = gaitlab::make_benchmark(args.problem, 0, args.position, args.distance);
  if (args.normalise && !problem)
    throw gaitlab::InputError("--normalise needs --problem (it uses the true front's ideal/nadir)");
  Front front = read_front(args.front);
  const std::size_t m = front.names.size();
  if (problem && problem->objectives().size() != m)
    throw gaitlab::InputError("'" + args.front + "' has " + std::to_string(m) +
                              " objective columns; " + problem->name() + " has " +
                              std::to_string(problem->objectives().size()));

  auto to_min = [&](gaitlab::Vector r) {
    for (std::size_t i = 0; i < m; ++i)
      if (front.maximised[i]) r[i] = -r[i];
    return r;
  };
  std::vector<gaitlab::Vector> truth;
  if (problem) truth = problem->true_front(truth_points);
  std::optional<gaitlab::Normalisation> norm;
  if (args.normalise) norm = gaitlab::normalisation_of(truth);

  // Reference, minimised and (if asked) normalised, plus where it came from.
  gaitlab::Vector ref;
  std::string source;
  if (!args.reference.empty()) {
    ref = to_min(gaitlab::cli::parse_list(args.reference, "--reference", m));
    source = "given";
  } else if (problem) {
    ref = norm ? gaitlab::Vector(m, 1.1) : problem->default_reference();
    source = norm ? "1.1 in every normalised objective" : "problem default";
  } else {
    ref = gaitlab::nadir_reference(front.points);
    source = "nadir of the front + 10% of its range";
  }
  std::vector<gaitlab::Vector> points = front.points;
  gaitlab::Vector hv_ref = ref;
  if (norm) {
    points = norm->apply(points);
    truth = norm->apply(truth);
    if (!args.reference.empty()) hv_ref = norm->apply(ref);
  }
  if (!args.reference.empty()) {
    if (auto bad = gaitlab::point_not_dominating(points, hv_ref))
      throw gaitlab::InputError("--reference " + args.reference + " is not strictly worse than " +
                                "every point of the front (row " +
                                std::to_string(front.row_of[*bad] + 1) + ")");
  }
  std::size_t outside = 0;
  for (auto& p : points)
    for (std::size_t i = 0; i < m; ++i)
      if (!(p[i] < hv_ref[i])) {
        ++outside;
        break;
      }

  nlohmann::json j;
  auto put = [&](const char* key, double v) {
    require_finite(v, key, front, args, hv_ref);
    j[key] = v;
  };
  // As used: in the file's own units and senses, or normalised and minimised with --normalise.
  const gaitlab::Vector shown = norm ? hv_ref : to_min(hv_ref);
  for (double r : shown) require_finite(r, "the reference point", front, args, hv_ref);
  put("hypervolume", gaitlab::hypervolume(points, hv_ref));
  for (const char* key : {"igd", "igd_plus", "gd", "convergence", "spread"}) j[key] = nullptr;
  if (problem) {
    put("igd", gaitlab::igd(points, truth));
    put("igd_plus", gaitlab::igd_plus(points, truth));
    put("gd", gaitlab::gd(points, truth));
    put("convergence", gaitlab::convergence(points, truth));
    if (m == 2) put("spread", gaitlab::spread(points, truth));
  }
  if (norm) source += " (normalised, minimised)";
  j["reference"] = shown;
  j["reference_source"] = source;
  j["normalised"] = args.normalise;
  j["rows"] = front.rows;       // data rows read from the file
  j["points"] = points.size();  // distinct objective vectors, the ones every indicator used
  j["front"] = args.front;
  j["points_beyond_reference"] = outside;
  j["objectives"] = front.names;
  j["problem"] = problem ? nlohmann::json(problem->name()) : nullptr;
  j["true_front_points"] = truth.size();
  if (args.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << "read " << front.rows << " rows of " << args.front << "; " << points.size()
            << " distinct points used";
  if (points.size() < front.rows)
    std::cout << " (" << front.rows - points.size() << " repeated objective vectors dropped)";
  std::cout << "\n";
  for (const char* key : {"hypervolume", "igd", "igd_plus", "gd", "convergence", "spread"})
    std::cout << key << " "
              << (j[key].is_null() ? "n/a" : gaitlab::format_double(j[key].get<double>())) << "\n";
  std::cout << "reference";
  for (double r : shown) std::cout << " " << gaitlab::format_double(r);
  std::cout << " (" << source << ")\n";
  if (outside)
    std::cout << outside << " of " << points.size()
              << " points do not strictly dominate the reference and add nothing\n";
}

gaitlab::cli::Register reg{
    "indicators",
    "Quality indicators of a front: hypervolume, IGD, IGD+, GD, Deb's convergence and spread",
    [](CLI::App& app) {
      auto args = std::make_shared<IndicatorArgs>();
      gaitlab::cli::add_input_file(
          app, "--front", args->front,
          "Front CSV: all columns minimised objectives, or a gaitlab front file whose "
          "'# objectives: name:min,name:max' line names them")
          ->required();
      gaitlab::cli::add_benchmark_problem(app, args->problem, args->position, args->distance,
                                          "Benchmark problem for the true-front indicators");
      app.add_option(
          "--reference", args->reference,
          "Hypervolume reference r1,r2,... in the file's units and senses; must be "
          "strictly worse than every point. Default: the problem's (1.1 per objective for "
          "ZDT/DTLZ, 2m + 1 in objective m for WFG, nadir + 10% for bnh/osy), "
          "else the front's nadir + 10% of its range");
      app.add_flag("--normalise", args->normalise,
                   "Normalise by the true front's ideal and nadir first (needs --problem)");
      app.add_flag("--json", args->json, "Print JSON");
      app.callback([args] { run(*args); });
    }};

}  // namespace
