#include "results/experiment.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "benchmarks/catalogue.hpp"
#include "benchmarks/indicators.hpp"
#include "benchmarks/problems.hpp"
#include "benchmarks/stats.hpp"
#include "core/constrained_problem.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/mpi.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "optimisers/registry.hpp"
#include "results/optimise_job.hpp"
#include "results/run_files.hpp"
#include "results/run_folder.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string join(const std::vector<std::string>& v, const std::string& sep = ",") {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// "NA" for not applicable, else round-trip exact text.
std::string field(double v) {
  return std::isnan(v) ? "NA" : format_double(v);
}

// Short text for the markdown summary.
std::string brief(double v) {
  if (std::isnan(v)) return "NA";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool scalar_optimiser(const std::string& name) {
  return name == "ga" || name.rfind("nlopt:", 0) == 0;
}
bool gait_problem(const std::string& name) {
  return name.rfind("gait-", 0) == 0;
}

// The registry optimiser behind a grid name (a variant's base, else the name itself).
std::string base_optimiser(const ExperimentOptions& o, const std::string& name) {
  const auto it = o.variants.find(name);
  return it == o.variants.end() ? name : it->second.optimiser;
}

ProblemConfig problem_config(const ExperimentOptions& o, const std::string& problem,
                             const std::string& optimiser) {
  ProblemConfig c;
  c.objectives = split_problem_spec(problem).second;
  if (gait_problem(problem) && scalar_optimiser(base_optimiser(o, optimiser)))
    c.gait_objectives = {"fitness"};
  return c;
}

std::string seed_dir(std::size_t k) {
  std::ostringstream s;
  s << "seed" << k;
  return s.str();
}

fs::path run_dir(const ExperimentOptions& o, const std::string& problem,
                 const std::string& optimiser, std::size_t seed) {
  // ':' (nlopt:LN_BOBYQA, dtlz2:5) is not portable in a folder name.
  auto folder = [](std::string name) {
    std::replace(name.begin(), name.end(), ':', '-');
    return name;
  };
  return fs::path(o.out) / "runs" / folder(problem) / folder(optimiser) / seed_dir(seed);
}

// ---- the indicator space ---------------------------------------------------------------------

// How a problem's individuals become minimised indicator vectors (see experiment.hpp).
struct Space {
  std::vector<std::string> columns;  // neg_<name> for maximised objectives
  std::vector<int> metric;           // gait: metric index per column, else empty
  std::vector<bool> negate, absolute;

  Vector point(const Individual& ind) const {
    Vector v(columns.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      double x = metric.empty() ? ind.eval.objectives[i] : ind.eval.metrics[metric[i]];
      if (absolute[i]) x = std::abs(x);
      v[i] = negate[i] ? -x : x;
    }
    return v;
  }
  std::vector<Vector> front(const Population& pop) const {
    std::vector<Vector> pts;
    for (auto& ind : pop)
      if (ind.eval.feasible) pts.push_back(point(ind));
    return nondominated(pts);
  }
};

Space space_of(const std::string& name, const Problem& problem) {
  Space s;
  if (gait_problem(name)) {
    const auto metrics = problem.metric_names();
    auto index = [&](const std::string& m) {
      for (std::size_t i = 0; i < metrics.size(); ++i)
        if (metrics[i] == m) return static_cast<int>(i);
      throw std::logic_error("gait problem lacks metric " + m);
    };
    s.columns = {"neg_speed", "lateral", "rotation", "gyro"};
    s.metric = {index("speed_mps"), index("lateral_m"), index("rotation_deg"), index("gyro_deg")};
    s.negate = {true, false, false, false};
    s.absolute = {false, true, false, false};
    return s;
  }
  for (auto& o : problem.objectives()) {
    const bool neg = o.sense == Sense::maximise;
    s.columns.push_back(neg ? "neg_" + o.name : o.name);
    s.negate.push_back(neg);
    s.absolute.push_back(false);
  }
  return s;
}

// ---- generations.csv: per-generation fronts, appended as the run goes -------------------------

struct Block {
  std::size_t generation = 0, evaluations = 0;
  std::vector<Vector> points;
  std::vector<std::string> lines;  // the block's text lines, to keep them on a rewrite
};

std::string log_header(const Space& s) {
  std::string objectives;
  for (auto& c : s.columns) objectives += (objectives.empty() ? "" : ",") + c + ":min";
  return "# Per-generation feasible non-dominated fronts of one run (gaitlab experiment), in the\n"
         "# indicator space: every objective column minimised (maximised ones negated: neg_*),\n"
         "# in the objective's unit. evaluations: total so far; size: points in that generation's\n"
         "# front (a generation with none has one row of NA).\n# objectives: " +
         objectives + "\ngeneration,evaluations,size," + join(s.columns) + "\n";
}

// The complete generations of a log, in order. core/csv reads it, keeping the rows before a
// torn tail (a write a kill cut short); reading stops at the first malformed or incomplete
// block. A header other than this space's columns is another run's log: an InputError.
std::vector<Block> read_log(const std::string& path, const Space& space) {
  std::vector<Block> blocks;
  if (!fs::exists(path)) return blocks;
  CsvOptions options;
  options.keep_rows_before_damage = true;
  const CsvTable t = read_csv(path, options);
  const std::size_t dims = space.columns.size();
  if (t.columns.empty()) return blocks;  // torn inside the header
  std::vector<std::string> expected = {"generation", "evaluations", "size"};
  for (auto& c : space.columns) expected.push_back(c);
  if (t.columns != expected)
    throw InputError("'" + path + "' is not this run's generation log: columns " + join(t.columns) +
                     ", expected " + join(expected));
  Block cur;
  std::size_t want = 0;
  bool open = false;
  for (const auto& f : t.rows) {
    std::size_t g = 0, e = 0, n = 0;
    if (!parse_count(f[0], g) || !parse_count(f[1], e) || !parse_count(f[2], n)) break;
    Vector v(dims);
    bool ok = true;
    for (std::size_t i = 0; i < dims; ++i)
      ok = ok && (n == 0 ? f[3 + i] == "NA" : parse_number(f[3 + i], v[i]));
    if (!ok) break;
    if (open && g != cur.generation) break;  // previous block ended short
    if (!open) {
      if (!blocks.empty() && g <= blocks.back().generation) break;
      cur = Block{g, e, {}, {}};
      want = std::max<std::size_t>(n, 1);
      open = true;
    }
    if (n > 0) cur.points.push_back(v);
    cur.lines.push_back(join(f));
    if (cur.lines.size() == want) {
      blocks.push_back(std::move(cur));
      cur = Block{};
      open = false;
    }
  }
  return blocks;
}

// Appends each generation's front; its first call in a session drops every stored generation
// from that one on (a resumed run restarts at the checkpoint generation, results/run.hpp).
class GenerationLog {
 public:
  GenerationLog(std::string path, Space space) : path_(std::move(path)), space_(std::move(space)) {}
  void record(std::size_t generation, std::size_t evaluations, const Population& pop) {
    if (!started_) {
      std::string text = log_header(space_);
      for (auto& b : read_log(path_, space_))
        if (b.generation < generation)
          for (auto& l : b.lines) text += l + "\n";
      write_file_atomic(path_, text);
      started_ = true;
    }
    const auto front = space_.front(pop);
    std::string text;
    const std::string head = std::to_string(generation) + "," + std::to_string(evaluations) + "," +
                             std::to_string(front.size());
    if (front.empty()) {
      text = head;
      for (std::size_t i = 0; i < space_.columns.size(); ++i) text += ",NA";
      text += "\n";
    }
    for (auto& p : front) {
      text += head;
      for (double x : p) {
        text += ',';
        text += format_double(x);
      }
      text += "\n";
    }
    std::ofstream out(path_, std::ios::app | std::ios::binary);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot append to " + path_);
  }

 private:
  std::string path_;
  Space space_;
  bool started_ = false;
};

// ---- grid -------------------------------------------------------------------------------------

struct Cell {
  std::string problem, optimiser;
  std::size_t seed = 0;
  fs::path dir;
};

struct ProblemInfo {
  Space space;
  std::vector<Vector> truth;  // empty: no true front
  Vector reference;           // empty until known
  bool derived = false;       // reference derived from the runs
};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? kNaN : s / static_cast<double>(v.size());
}
// Sample variance (n - 1 denominator).
double variance(const std::vector<double>& v) {
  if (v.size() < 2) return kNaN;
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / static_cast<double>(v.size() - 1);
}

std::string vector_text(const Vector& v) {
  std::vector<std::string> t;
  for (double x : v) t.push_back(format_double(x));
  return join(t, " ");
}

// A shard's hold on DIR: a shared flock on DIR/gaitlab.lock, so shards run side by side while a
// run without a shard (RunFolder's exclusive flock) cannot start, nor a shard during one.
class SharedLock {
 public:
  explicit SharedLock(const fs::path& dir) {
    const std::string lock = (dir / "gaitlab.lock").string();
    fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) throw InputError("--out '" + dir.string() + "': cannot open " + lock);
    if (::flock(fd_, LOCK_SH | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError("--out '" + dir.string() +
                       "' is in use by another gaitlab command (not a --shard of this "
                       "experiment); wait for it to finish");
    }
  }
  ~SharedLock() { ::close(fd_); }
  SharedLock(const SharedLock&) = delete;
  SharedLock& operator=(const SharedLock&) = delete;

 private:
  int fd_ = -1;
};

void write(ExperimentResult& r, const fs::path& path, const std::string& text) {
  write_file_atomic(path.string(), text);
  r.files.push_back(path.string());
}

std::vector<Cell> grid_cells(const ExperimentOptions& o) {
  std::vector<Cell> cells;
  for (auto& p : o.problems)
    for (auto& opt : o.optimisers)
      for (std::size_t k = 1; k <= o.seeds; ++k)
        cells.push_back({p, opt, k, run_dir(o, p, opt, k)});
  return cells;
}

// One run of the grid, fresh or resumed, appending its generations.csv; true when it resumed.
// on_generation (optional): called after each generation with (generation, evaluations).
bool run_cell(const ExperimentOptions& o, const Cell& c, const Space& space,
              std::size_t& evaluations,
              const std::function<void(std::size_t, std::size_t)>& on_generation = {},
              unsigned threads = 0) {
  OptimiseJob job;
  job.optimiser = base_optimiser(o, c.optimiser);
  if (const auto v = o.variants.find(c.optimiser); v != o.variants.end())
    job.optimiser_config.settings = v->second.settings;
  job.problem = c.problem;
  job.problem_config = problem_config(o, c.problem, c.optimiser);
  if (const auto it = o.problem_objects.find(c.problem); it != o.problem_objects.end()) {
    job.problem_object = it->second.problem;
    job.constraints = it->second.constraints;
  } else {
    job.problem = split_problem_spec(c.problem).first;
  }
  job.constraints.insert(job.constraints.end(), o.constraints.begin(), o.constraints.end());
  job.optimiser_config.population = o.population;  // objective 0 for ga / nlopt (default)
  job.generations = o.generations ? o.generations : std::max<std::size_t>(o.evaluations, 1);
  job.evaluations = o.evaluations;
  job.seed = c.seed;
  job.threads = threads ? threads : o.threads;
  job.out = c.dir.string();
  job.quiet = true;
  job.resume = fs::exists(c.dir / "checkpoint" / "state.toml");
  // No committed generation: whatever a killed first generation left is discarded.
  if (!job.resume && fs::exists(c.dir)) fs::remove_all(c.dir);
  fs::create_directories(c.dir);
  auto log = std::make_shared<GenerationLog>((c.dir / "generations.csv").string(), space);
  job.on_generation = [log, on_generation](std::size_t g, std::size_t e, const Population& pop) {
    log->record(g, e, pop);
    if (on_generation) on_generation(g, e);
  };
  evaluations = run_job(job).run.evaluations;
  return job.resume;
}

// The problem `name` of the grid: the user's object, else the catalogue's (problem config of
// the first optimiser, which fixes the indicator space).
std::shared_ptr<const Problem> grid_problem(const ExperimentOptions& o, const std::string& name) {
  const auto it = o.problem_objects.find(name);
  if (it != o.problem_objects.end()) return it->second.problem;
  return make_problem(split_problem_spec(name).first,
                      problem_config(o, name, o.optimisers.front()));
}

// The indicator space of `name` as run_experiment sets it up.
Space problem_space(const ExperimentOptions& o, const std::string& name) {
  return space_of(name, *grid_problem(o, name));
}

// The grid's result-changing fields as TOML: experiment.toml's body and an MPI task's start.
toml::table grid_table(const ExperimentOptions& o) {
  toml::table t;
  toml::array problems, optimisers;
  for (auto& p : o.problems) problems.push_back(p);
  for (auto& p : o.optimisers) optimisers.push_back(p);
  t.insert("problems", problems);
  t.insert("optimisers", optimisers);
  t.insert("seeds", static_cast<int64_t>(o.seeds));
  t.insert("evaluations", static_cast<int64_t>(o.evaluations));
  t.insert("generations", static_cast<int64_t>(o.generations));
  t.insert("population", static_cast<int64_t>(o.population));
  t.insert("preset", o.preset);
  t.insert("truth_points", static_cast<int64_t>(o.truth_points));
  if (!o.constraints.empty()) {  // only then, so experiment.toml files from before still match
    toml::array constraints;
    for (auto& c : o.constraints) constraints.push_back(c);
    t.insert("constraints", constraints);
  }
  if (!o.variants.empty()) {
    toml::table variants;
    for (const auto& [name, v] : o.variants) {
      toml::table settings;
      for (const auto& [key, value] : v.settings) settings.insert(key, value);
      variants.insert(name, toml::table{{"optimiser", v.optimiser}, {"settings", settings}});
    }
    t.insert("variants", variants);
  }
  return t;
}

// An MPI task (run_experiment under mpirun): the grid, the folder, the threads and the cell.
std::string task_text(const ExperimentOptions& o, std::size_t cell) {
  toml::table t = grid_table(o);
  t.insert("threads", static_cast<int64_t>(o.threads));
  t.insert("out", o.out);
  t.insert("cell", static_cast<int64_t>(cell));
  std::ostringstream s;
  s << toml::toml_formatter(t, toml::format_flags::none);
  return s.str();
}

}  // namespace

// ---- public -----------------------------------------------------------------------------------

const std::vector<std::string>& indicator_names() {
  static const std::vector<std::string> names{"hypervolume", "igd",         "igd_plus",
                                              "gd",          "convergence", "spread"};
  return names;
}

bool larger_is_better(const std::string& indicator) {
  return indicator == "hypervolume";
}

double indicator_value(const Indicators& v, const std::string& name) {
  if (name == "hypervolume") return v.hypervolume;
  if (name == "igd") return v.igd;
  if (name == "igd_plus") return v.igd_plus;
  if (name == "gd") return v.gd;
  if (name == "convergence") return v.convergence;
  if (name == "spread") return v.spread;
  throw InputError("unknown indicator '" + name + "' (valid: " + join(indicator_names()) + ")");
}

Indicators compute_indicators(const std::vector<Vector>& front, const Vector& reference,
                              const std::vector<Vector>& truth) {
  Indicators v;
  v.hypervolume = reference.empty() ? kNaN : hypervolume(front, reference);
  if (truth.empty()) {
    v.igd = v.igd_plus = v.gd = v.convergence = v.spread = kNaN;
    return v;
  }
  v.igd = igd(front, truth);
  v.igd_plus = igd_plus(front, truth);
  v.gd = gd(front, truth);
  v.convergence = convergence(front, truth);
  v.spread = truth[0].size() == 2 ? spread(front, truth) : kNaN;
  return v;
}

void validate(const ExperimentOptions& o) {
  auto check_list = [](const std::vector<std::string>& list, const std::vector<std::string>& valid,
                       const std::string& what) {
    if (list.empty())
      throw InputError(what + " must name at least one (valid: " + join(valid, ", ") + ")");
    std::set<std::string> seen;
    for (auto& n : list) {
      if (std::find(valid.begin(), valid.end(), n) == valid.end())
        throw InputError("unknown " + what.substr(0, what.size() - 1) + " '" + n +
                         "' (valid: " + join(valid, ", ") + ")");
      if (!seen.insert(n).second) throw InputError(what + " names '" + n + "' twice");
    }
  };
  std::vector<std::string> problems = problem_names();
  for (auto& [name, object] : o.problem_objects) {
    if (!object.problem) throw InputError("problem '" + name + "' has no problem object");
    problems.push_back(name);
  }
  {
    // NAME:M: the catalogue name must be known and take M objectives.
    std::vector<std::string> bases;  // each once: dtlz2:3 and dtlz2:5 share one
    for (const auto& p : o.problems)
      if (const std::string b = split_problem_spec(p).first;
          std::find(bases.begin(), bases.end(), b) == bases.end())
        bases.push_back(b);
    check_list(bases, problems, "problems");
    std::set<std::string> seen;
    for (const auto& p : o.problems)
      if (!seen.insert(p).second) throw InputError("problems names '" + p + "' twice");
    for (const auto& p : o.problems)
      if (split_problem_spec(p).second > 0) {
        if (o.problem_objects.count(p))
          throw InputError("problem '" + p + "': a problem object has its own objectives");
        (void)make_problem(p);  // NAME:M for a problem that takes M
      }
  }
  for (const auto& p : o.problems)
    for (const auto& text : o.constraints) try {
        (void)parse_constraint(*grid_problem(o, p), text);
      } catch (const InputError& e) {
        throw InputError("constraint on problem '" + p + "': " + e.what());
      }
  const std::vector<std::string> known = optimiser_names();
  std::vector<std::string> optimisers = known;
  for (const auto& [name, v] : o.variants) {
    if (std::find(known.begin(), known.end(), name) != known.end())
      throw InputError("variant '" + name + "' has the name of an optimiser; give it its own");
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWX"
                                               "YZ0123456789-_.+") != std::string::npos)
      throw InputError("variant '" + name + "': names hold letters, digits and - _ . + only");
    if (std::find(known.begin(), known.end(), v.optimiser) == known.end())
      throw InputError("variant '" + name + "': unknown optimiser '" + v.optimiser +
                       "' (valid: " + join(known, ", ") + ")");
    if (std::find(o.optimisers.begin(), o.optimisers.end(), name) == o.optimisers.end())
      throw InputError("variant '" + name + "' is not among the optimisers (" + join(o.optimisers) +
                       "); list it there or drop it");
    optimisers.push_back(name);
  }
  check_list(o.optimisers, optimisers, "optimisers");
  if (o.seeds < 1) throw InputError("seeds must be >= 1 (got 0)");
  if ((o.evaluations > 0) == (o.generations > 0))
    throw InputError("give exactly one budget: evaluations or generations (got " +
                     std::string(o.evaluations ? "both" : "neither") + ")");
  if (o.shard_count > 0 && (o.shard_index < 1 || o.shard_index > o.shard_count))
    throw InputError("--shard " + std::to_string(o.shard_index) + "/" +
                     std::to_string(o.shard_count) + ": need 1 <= K <= N");
  if (o.shard_count > 0 && o.merge) throw InputError("give --shard or --merge, not both");
  if (!o.baseline.empty() &&
      std::find(o.optimisers.begin(), o.optimisers.end(), o.baseline) == o.optimisers.end())
    throw InputError("baseline '" + o.baseline + "' is not among the optimisers (" +
                     join(o.optimisers) + ")");
  if (!o.preset.empty() && o.preset != "deb2002")
    throw InputError("unknown preset '" + o.preset + "' (valid: deb2002)");
  if (o.truth_points < 2) throw InputError("truth_points must be >= 2");
  if (o.out.empty()) throw InputError("out must not be empty");
  // Optimiser options the optimisers themselves reject (e.g. an odd nsga2 population).
  for (auto& n : o.optimisers) {
    OptimiserConfig c;
    c.population = o.population;
    if (const auto v = o.variants.find(n); v != o.variants.end()) c.settings = v->second.settings;
    try {
      (void)make_optimiser(base_optimiser(o, n), c);
    } catch (const InputError& e) {
      throw InputError(n == base_optimiser(o, n) ? e.what() : "variant '" + n + "': " + e.what());
    }
  }
}

std::pair<std::string, OptimiserVariant> parse_variant(const std::string& text,
                                                       const std::string& what) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(what + ": expected NAME=OPTIMISER:KEY=VALUE,..., got '" + text + "'");
  const std::string name = text.substr(0, eq), rest = text.substr(eq + 1);
  // nlopt:ALGO holds a ':' of its own; the settings start after the last ':' that precedes '='.
  const auto first_eq = rest.find('=');
  const auto colon = rest.rfind(':', first_eq);
  OptimiserVariant v;
  std::vector<std::string> texts;
  if (first_eq == std::string::npos) {
    v.optimiser = rest;
  } else {
    if (colon == std::string::npos)
      throw InputError(what + ": expected NAME=OPTIMISER:KEY=VALUE,..., got '" + text + "'");
    v.optimiser = rest.substr(0, colon);
    std::size_t begin = colon + 1;
    while (true) {
      const auto comma = rest.find(',', begin);
      texts.push_back(rest.substr(begin, comma - begin));
      if (comma == std::string::npos) break;
      begin = comma + 1;
    }
  }
  const auto known = optimiser_names();
  if (std::find(known.begin(), known.end(), v.optimiser) == known.end())
    throw InputError(what + " '" + name + "': unknown optimiser '" + v.optimiser +
                     "' (valid: " + join(known, ", ") + ")");
  v.settings = canonical_settings(v.optimiser, texts, what + " '" + name + "'");
  return {name, v};
}

ExperimentOptions deb2002_options() {
  ExperimentOptions o;
  o.problems = {"zdt1", "zdt2", "zdt3", "zdt4", "zdt6", "dtlz2"};
  o.optimisers = {"nsga2"};
  o.seeds = 10;
  o.generations = 250;
  o.population = 100;
  o.preset = "deb2002";
  return o;
}

std::string experiment_config(const ExperimentOptions& o) {
  const toml::table t = grid_table(o);
  std::ostringstream s;
  s << "# gaitlab experiment grid (runs use seeds 1..seeds; a rerun must match this file)\n";
  s << toml::toml_formatter(t, toml::format_flags::none) << "\n";
  return s.str();
}

ExperimentResult run_experiment(const ExperimentOptions& o) {
  validate(o);
  const fs::path out(o.out);
  const std::string config = experiment_config(o);
  // Locked for the whole experiment (shared by the shards); its files are only ever written into
  // a folder that is empty or already this experiment's (experiment.toml equal to the grid).
  const bool sharded = o.shard_count > 0;
  std::unique_ptr<RunFolder> folder;
  std::unique_ptr<SharedLock> shard_lock;
  std::vector<std::string> entries;
  if (sharded) {
    fs::create_directories(out);
    shard_lock = std::make_unique<SharedLock>(out);
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      if (name != "gaitlab.lock") entries.push_back(name + (e.is_directory() ? "/" : ""));
    }
    std::sort(entries.begin(), entries.end());
  } else {
    folder = std::make_unique<RunFolder>(o.out, "experiment");
    entries = folder->entries();
  }
  const fs::path config_path = out / "experiment.toml";
  if (fs::exists(config_path)) {
    const std::string stored = read_file_bytes(config_path.string());
    if (stored != config)
      throw InputError("'" + o.out + "' holds a different experiment (" +
                       first_difference(config, stored, "requested", "stored") +
                       " in experiment.toml); use another --out");
  } else {
    const std::string why =
        "it holds no gaitlab experiment (no experiment.toml) and nothing in it is overwritten; "
        "use another --out";
    for (auto& e : entries)
      if (!is_temporary_name(e))
        throw InputError(folder
                             ? folder->refusal(why)
                             : "--out '" + o.out + "' holds " + list_entries(entries) + ": " + why);
  }
  if (folder) folder->claim();
  ExperimentResult result;
  write(result, config_path, config);

  // Problems: indicator space, true front, reference.
  std::map<std::string, ProblemInfo> info;
  for (auto& name : o.problems) {
    const auto problem = grid_problem(o, name);
    ProblemInfo pi;
    pi.space = space_of(name, *problem);
    if (auto* b = dynamic_cast<const BenchmarkProblem*>(problem.get())) {
      pi.truth = b->true_front(o.truth_points);
      pi.reference = b->default_reference();
    } else if (!problem->reference_point().empty()) {
      pi.reference = problem->reference_point();  // a user problem's own convention
    } else {
      pi.derived = true;
    }
    info[name] = std::move(pi);
  }

  const std::vector<Cell> cells = grid_cells(o);

  // Which runs are complete: front.csv written and generations.csv holding every generation up to
  // the checkpoint's.
  auto state_of = [](const Cell& c) {
    const fs::path s = c.dir / "checkpoint" / "state.toml";
    return parse_state_toml(read_file_bytes(s.string()), s.string());
  };
  auto complete = [&](const Cell& c) {
    if (!fs::exists(c.dir / "front.csv") || !fs::exists(c.dir / "checkpoint" / "state.toml"))
      return false;
    const auto blocks = read_log((c.dir / "generations.csv").string(), info.at(c.problem).space);
    const std::size_t g = state_of(c).generation;
    if (blocks.empty() || blocks.back().generation != g || blocks.size() != g + 1)
      throw InputError("run folder '" + c.dir.string() +
                       "' is finished but its generations.csv is incomplete; delete the folder "
                       "to run it again");
    return true;
  };
  // A shard's slice: every shard_count-th cell, so each slice mixes problems and optimisers.
  auto mine = [&](std::size_t i) { return !sharded || i % o.shard_count == o.shard_index - 1; };
  std::vector<bool> done(cells.size());
  std::size_t todo = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    done[i] = !mine(i) || complete(cells[i]);
    if (mine(i)) todo += !done[i];
  }
  if (o.merge && todo > 0) {
    const auto first = std::find(done.begin(), done.end(), false) - done.begin();
    throw InputError("--merge: " + std::to_string(todo) + " of " + std::to_string(cells.size()) +
                     " runs are not done (the first: '" + cells[first].dir.string() +
                     "'); finish their shards (--shard K/N), or drop --merge to run them here");
  }

  std::unique_ptr<Progress> progress;
  if (todo > 0) {
    ProgressOptions po;
    po.label = "run";
    po.total = todo;
    po.quiet = o.quiet;
    po.out = o.log;
    progress = std::make_unique<Progress>(po);
  }
  std::vector<bool> executed(cells.size());
  std::vector<std::size_t> to_run;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!mine(i)) continue;
    ++result.shard_runs;
    if (done[i])
      ++result.skipped;
    else
      to_run.push_back(i);
  }
  std::size_t step = 0;
  auto finished = [&](std::size_t i, bool resumed, std::size_t evaluations) {
    const Cell& c = cells[i];
    executed[i] = true;
    ++result.executed;
    result.resumed += resumed;
    if (progress)
      progress->report(++step, evaluations,
                       c.problem + " " + c.optimiser + " seed " + std::to_string(c.seed) +
                           (resumed ? " (resumed)" : ""));
  };
  if (mpi::active() && to_run.size() > 1 && o.problem_objects.empty()) {
    // Under mpirun: whole runs to the worker ranks (experiment_task), each into its own folder;
    // rank 0 keeps the lock on DIR and writes the summary from disk below, as after a resume.
    std::vector<std::string> tasks;
    for (std::size_t i : to_run) tasks.push_back(task_text(o, i));
    mpi::run_tasks(tasks, [&](std::size_t k, const std::string& reply) {
      const toml::table r = toml::parse(reply);
      finished(to_run[k], r["resumed"].value_or(false),
               static_cast<std::size_t>(r["evaluations"].value_or(int64_t{0})));
    });
  } else {
    // More runs than threads: the runs side by side, one thread each (a run's files do not
    // depend on its thread count, core/evaluator.hpp), else one after another with all of them.
    // A problem written in Python evaluates its batches on the calling thread with the GIL held,
    // so such a grid keeps one run at a time.
    const unsigned total =
        o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    const unsigned side_by_side =
        o.problem_objects.empty()
            ? static_cast<unsigned>(std::min<std::size_t>(total, to_run.size()))
            : 1u;
    const unsigned run_threads = side_by_side > 1 ? std::max(1u, total / side_by_side) : o.threads;
    std::mutex progress_mutex;                        // runs report from their own threads
    std::vector<double> running(to_run.size(), 0.0);  // done fraction of each running run
    run_concurrently(to_run.size(), side_by_side, [&](std::size_t k) {
      const std::size_t i = to_run[k];
      const Cell& c = cells[i];
      // Progress inside the run too: a gait run can take minutes between two runs' lines.
      const std::string what = c.problem + " " + c.optimiser + " seed " + std::to_string(c.seed);
      const std::size_t gens =
          o.generations ? o.generations : std::max<std::size_t>(o.evaluations, 1);
      auto in_run = [&, k, what](std::size_t g, std::size_t e) {
        if (!progress) return;
        const double f = o.generations
                             ? double(g) / double(gens)
                             : double(e) / double(std::max<std::size_t>(o.evaluations, 1));
        std::lock_guard lock(progress_mutex);
        running[k] = std::min(1.0, f);
        double sum = 0;
        for (double r : running) sum += r;
        progress->report_partial(step, sum, e,
                                 "in " + what + ": generation " + std::to_string(g) +
                                     (o.generations ? "/" + std::to_string(o.generations) : ""));
      };
      std::size_t evaluations = 0;
      const bool resumed =
          run_cell(o, c, info.at(c.problem).space, evaluations, in_run, run_threads);
      std::lock_guard lock(progress_mutex);
      running[k] = 0;
      finished(i, resumed, evaluations);
    });
  }

  if (sharded) return result;  // the summary needs every run: a run without --shard merges

  // Every run's generations, from disk (so executed and skipped runs are treated alike).
  std::vector<std::vector<Block>> logs(cells.size());
  std::vector<CheckpointState> states(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    states[i] = state_of(c);
    logs[i] = read_log((c.dir / "generations.csv").string(), info.at(c.problem).space);
    if (logs[i].size() != states[i].generation + 1)
      throw std::logic_error("generations.csv of " + c.dir.string() + " is incomplete");
  }
  // Derived references: nadir of the union of final fronts + 10% of its range.
  for (auto& [name, pi] : info) {
    if (!pi.derived) continue;
    std::vector<Vector> all;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (cells[i].problem == name)
        all.insert(all.end(), logs[i].back().points.begin(), logs[i].back().points.end());
    if (all.empty()) continue;  // nothing feasible anywhere: hypervolume NA
    pi.reference = nadir_reference(all);
  }
  for (auto& [name, pi] : info)
    if (!pi.reference.empty()) result.references[name] = pi.reference;

  // runs.csv and history.csv.
  const auto& names = indicator_names();
  std::ostringstream runs, history;
  const std::string units =
      "# Indicators on feasible non-dominated fronts in the indicator space (minimised; see\n"
      "# results/experiment.hpp), dimensionless or in the objectives' units; NA = not\n"
      "# applicable (no true front, or spread with other than 2 objectives). hypervolume:\n"
      "# references.csv. convergence = Deb 2002 Upsilon, spread = Deb 2002 Delta.\n";
  runs << "# One row per run of the experiment grid (gaitlab experiment); run k uses seed k.\n"
       << units
       << "# generations: final generation number; evaluations: total; front_size: points in the\n"
       << "# final front; seconds: wall time of the run over all sessions [s].\n"
       << "problem,optimiser,seed,generations,evaluations,front_size," << join(names)
       << ",seconds\n";
  history << "# Indicators of every generation's front, per run (gaitlab experiment).\n"
          << units << "# evaluations: total after that generation.\n"
          << "problem,optimiser,seed,generation,evaluations,front_size," << join(names) << "\n";
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    const ProblemInfo& pi = info.at(c.problem);
    RunRecord r;
    r.problem = c.problem;
    r.optimiser = c.optimiser;
    r.seed = c.seed;
    r.generations = states[i].generation;
    r.evaluations = states[i].evaluations;
    r.seconds = states[i].elapsed_s;
    r.executed = executed[i];
    const std::string key = c.problem + "," + c.optimiser + "," + std::to_string(c.seed) + ",";
    for (auto& b : logs[i]) {
      const Indicators v = compute_indicators(b.points, pi.reference, pi.truth);
      history << key << b.generation << "," << b.evaluations << "," << b.points.size();
      for (auto& n : names) history << "," << field(indicator_value(v, n));
      history << "\n";
      r.indicators = v;
      r.front_size = b.points.size();
    }
    runs << key << r.generations << "," << r.evaluations << "," << r.front_size;
    for (auto& n : names) runs << "," << field(indicator_value(r.indicators, n));
    runs << "," << format_double(r.seconds) << "\n";
    result.runs.push_back(r);
  }
  write(result, out / "runs.csv", runs.str());
  write(result, out / "history.csv", history.str());

  std::ostringstream refs;
  refs << "# Hypervolume reference point per problem, minimised indicator space.\n"
       << "# source: default_reference (benchmark) or derived (nadir of the union of all final\n"
       << "# fronts of the problem + 10% of their range); point: space-separated coordinates.\n"
       << "problem,source,objectives,point\n";
  for (auto& name : o.problems) {
    const auto& pi = info.at(name);
    refs << name << "," << (pi.derived ? "derived" : "default_reference") << ","
         << join(pi.space.columns, " ") << ","
         << (pi.reference.empty() ? "NA" : vector_text(pi.reference)) << "\n";
  }
  write(result, out / "references.csv", refs.str());

  // Summary statistics.
  const std::string baseline = o.baseline.empty() ? o.optimisers.front() : o.baseline;
  constexpr double kAlpha = 0.05;  // significance level of the markers
  std::ostringstream csv, md, tex;
  csv << "# Median and quartiles (Hyndman-Fan type 7) of each indicator over the runs of each\n"
      << "# (problem, optimiser); runs: runs with a value (NA excluded); best: 1 for the best "
         "median\n"
      << "# of the (problem, indicator) (hypervolume larger, others smaller); p_value: two-sided\n"
      << "# Wilcoxon rank-sum against the baseline optimiser (NA for the baseline itself);\n"
      << "# p_holm: p_value Holm-adjusted over the (problem, indicator)'s comparisons with the\n"
      << "# baseline; a12: Vargha-Delaney A12, the probability that a run of this optimiser beats\n"
      << "# one of the baseline's on this indicator (ties count half; 0.5: no effect); marker:\n"
      << "# + better / - worse than the baseline at p_holm < 0.05, = neither. Units as runs.csv.\n"
      << "problem,indicator,optimiser,runs,median,q1,q3,iqr,best,p_value,p_holm,a12,marker,"
         "baseline\n";
  md << "# Experiment summary\n\n"
     << "Grid: problems " << join(o.problems, ", ") << "; optimisers " << join(o.optimisers, ", ")
     << "; seeds 1.." << o.seeds << " (run k uses seed k); budget "
     << (o.evaluations ? std::to_string(o.evaluations) + " evaluations"
                       : std::to_string(o.generations) + " generations")
     << "; population " << (o.population ? std::to_string(o.population) : "optimiser default")
     << ".\n\n";
  if (!o.variants.empty()) {
    md << "Variants:";
    std::string sep = " ";
    for (const auto& [name, v] : o.variants) {
      md << sep << "`" << name << "` = " << v.optimiser << " with "
         << (v.settings.empty() ? "its defaults" : settings_text(v.settings));
      sep = "; ";
    }
    md << " (other settings at their defaults: `gaitlab info --settings`).\n\n";
  }
  md << "Cells: median (IQR) over the runs of the final fronts; **bold**: best median of the row "
        "(hypervolume: largest; the others: smallest); ▲ / ▽: better / worse than the baseline `"
     << baseline
     << "` at Holm-adjusted p < 0.05 (two-sided Wilcoxon rank-sum, Holm over the row's "
        "comparisons with the baseline), = neither; A: Vargha-Delaney A12, the probability that a "
        "run beats one of the baseline's (0.5 no effect; |A - 0.5| >= 0.21 large). Indicators in "
        "the minimised indicator space (results/experiment.hpp); single-objective optimisers (ga, "
        "nlopt) optimise objective 0 (benchmarks) or fitness (gaits) and are measured on all "
        "objectives. NA: not applicable. The same tables in LaTeX: `summary.tex`.\n";
  // What the design can and cannot show, said before any table.
  {
    const double p_min = min_rank_sum_p(o.seeds, o.seeds);
    if (o.optimisers.size() > 1 && p_min >= kAlpha)
      md << "\n**No comparison can be significant:** with " << o.seeds
         << " runs per optimiser the smallest p the rank-sum test can give is " << brief(p_min)
         << " (complete separation), not below " << kAlpha
         << "; every marker is =. At least 4 runs each are needed (p >= 0.029), more for several "
            "comparisons after Holm's correction.\n";
    for (auto& problem : o.problems) {
      std::map<std::string, std::vector<double>> used;
      for (auto& r : result.runs)
        if (r.problem == problem) used[r.optimiser].push_back(double(r.evaluations));
      std::string spread;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (auto& opt : o.optimisers) {
        if (used[opt].empty()) continue;
        const double m = median(used[opt]);
        lo = std::min(lo, m), hi = std::max(hi, m);
        spread += (spread.empty() ? "" : ", ") + opt + " " + brief(m);
      }
      if (hi > lo)
        md << "\n**Budgets differ on " << problem << "** (median evaluations per run: " << spread
           << "): an optimiser's generation size sets where it stops; compare at equal "
              "evaluations (`--evaluations`) to rule this out.\n";
    }
  }
  tex << "% gaitlab experiment: median (IQR) per problem and indicator; $\\blacktriangle$ / "
         "$\\triangledown$: better / worse than\n"
      << "% the baseline (" << baseline
      << ") at Holm-adjusted p < 0.05 (Wilcoxon rank-sum), = neither. Needs amssymb.\n";
  auto tex_escape = [](std::string t) {
    std::string out;
    for (char ch : t) {
      if (ch == '_' || ch == '&' || ch == '%' || ch == '#') out += '\\';
      out += ch;
    }
    return out;
  };
  // Friedman over problems: each optimiser's median per problem and indicator.
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> medians;
  for (auto& problem : o.problems) {
    const auto& pi = info.at(problem);
    md << "\n## " << problem << "\n\nHypervolume reference ("
       << (pi.derived ? "derived: nadir of all final fronts + 10% of range" : "default_reference")
       << ", " << join(pi.space.columns, ", ")
       << "): " << (pi.reference.empty() ? "NA" : vector_text(pi.reference)) << "\n\n";
    md << "| indicator |";
    tex << "\n\\begin{table}\n\\centering\n\\caption{" << tex_escape(problem)
        << "}\n\\begin{tabular}{l" << std::string(o.optimisers.size(), 'l')
        << "}\n\\hline\nindicator";
    for (auto& opt : o.optimisers) {
      md << " " << opt << (opt == baseline ? " (baseline)" : "") << " |";
      tex << " & " << tex_escape(opt) << (opt == baseline ? " (baseline)" : "");
    }
    tex << " \\\\\n\\hline\n";
    md << "\n|---|";
    for (std::size_t j = 0; j < o.optimisers.size(); ++j) md << "---|";
    md << "\n";
    for (auto& ind : names) {
      std::map<std::string, std::vector<double>> samples;
      for (auto& r : result.runs)
        if (r.problem == problem) {
          const double v = indicator_value(r.indicators, ind);
          if (!std::isnan(v)) samples[r.optimiser].push_back(v);
        }
      std::map<std::string, Quartiles> q;
      double best = kNaN;
      for (auto& opt : o.optimisers)
        if (!samples[opt].empty()) {
          q[opt] = quartiles(samples[opt]);
          const double m = q[opt].median;
          medians[ind][problem][opt] = m;
          if (std::isnan(best) || (larger_is_better(ind) ? m > best : m < best)) best = m;
        }
      // The row's comparisons with the baseline, then Holm over them.
      std::map<std::string, double> p, a12, holm;
      std::vector<std::string> compared;
      std::vector<double> family;
      for (auto& opt : o.optimisers) {
        const auto& s = samples[opt];
        if (opt == baseline || s.empty() || samples[baseline].empty()) continue;
        p[opt] = rank_sum_test(s, samples[baseline]).p;
        a12[opt] = larger_is_better(ind) ? vargha_delaney_a12(s, samples[baseline])
                                         : vargha_delaney_a12(samples[baseline], s);
        compared.push_back(opt);
        family.push_back(p[opt]);
      }
      const std::vector<double> adjusted = holm_adjust(family);
      for (std::size_t k = 0; k < compared.size(); ++k) holm[compared[k]] = adjusted[k];
      md << "| " << ind << " |";
      tex << tex_escape(ind);
      for (auto& opt : o.optimisers) {
        const auto& s = samples[opt];
        const bool is_best = !s.empty() && q[opt].median == best;
        const bool has = p.count(opt) > 0;
        const char* marker = !has                                   ? ""
                             : holm[opt] < kAlpha && a12[opt] > 0.5 ? "+"
                             : holm[opt] < kAlpha && a12[opt] < 0.5 ? "-"
                                                                    : "=";
        csv << problem << "," << ind << "," << opt << "," << s.size() << ","
            << (s.empty() ? "NA,NA,NA,NA"
                          : field(q[opt].median) + "," + field(q[opt].q1) + "," + field(q[opt].q3) +
                                "," + field(q[opt].iqr()))
            << "," << (is_best ? 1 : 0) << "," << (has ? field(p[opt]) : "NA") << ","
            << (has ? field(holm[opt]) : "NA") << "," << (has ? field(a12[opt]) : "NA") << ","
            << (has ? marker : "NA") << "," << baseline << "\n";
        std::string cell =
            s.empty() ? "NA" : brief(q[opt].median) + " (" + brief(q[opt].iqr()) + ")";
        std::string tcell =
            s.empty() ? "NA" : brief(q[opt].median) + " (" + brief(q[opt].iqr()) + ")";
        if (is_best) cell = "**" + cell + "**", tcell = "\\textbf{" + tcell + "}";
        if (has) {
          const std::string m = marker;
          cell += m == "+" ? " ▲" : m == "-" ? " ▽" : " =";
          cell += " p=" + brief(p[opt]) + " A=" + brief(a12[opt]);
          tcell += m == "+" ? " $\\blacktriangle$" : m == "-" ? " $\\triangledown$" : " =";
        }
        md << " " << cell << " |";
        tex << " & " << tcell;
      }
      md << "\n";
      tex << " \\\\\n";
    }
    tex << "\\hline\n\\end{tabular}\n\\end{table}\n";
  }
  // Friedman average ranks across problems (needs every optimiser on every problem).
  if (o.problems.size() >= 2 && o.optimisers.size() >= 2) {
    md << "\n## Average ranks across problems (Friedman)\n\n"
       << "Rank 1 = best median on a problem (mid-ranks for ties), averaged over the "
       << o.problems.size()
       << " problems; p: Friedman's test (chi-square with the ties correction) that all "
          "optimisers rank alike. Few problems make it weak.\n\n| indicator |";
    for (auto& opt : o.optimisers) md << " " << opt << " |";
    md << " p |\n|---|";
    for (std::size_t j = 0; j <= o.optimisers.size(); ++j) md << "---|";
    md << "\n";
    for (auto& ind : names) {
      std::vector<std::vector<double>> blocks;
      for (auto& problem : o.problems) {
        std::vector<double> row;
        for (auto& opt : o.optimisers) {
          auto it = medians[ind][problem].find(opt);
          if (it == medians[ind][problem].end()) break;
          row.push_back(it->second);
        }
        if (row.size() == o.optimisers.size()) blocks.push_back(row);
      }
      if (blocks.size() < 2) continue;
      const FriedmanResult fr = friedman_test(blocks, larger_is_better(ind));
      md << "| " << ind << " (" << blocks.size() << " problems) |";
      for (double r : fr.average_rank) md << " " << brief(r) << " |";
      md << " " << brief(fr.p) << " |\n";
    }
  }

  if (o.preset == "deb2002") {
    // Deb, Pratap, Agarwal, Meyarivan 2002, Tables II (Upsilon) and III (Delta).
    const std::string ref_path = source_path("results/reference/deb2002.csv");
    const CsvTable published = read_csv(ref_path);
    std::ostringstream cmp;
    cmp << "# Deb, Pratap, Agarwal, Meyarivan 2002 (IEEE TEC 6(2)) Tables II/III against this\n"
        << "# reproduction: real-coded NSGA-II, population 100, 250 generations, SBX eta 20, PM "
           "eta\n"
        << "# 20, p_c 0.9, p_m 1/n, seeds 1..10; 500 true-front points. Means and sample "
           "variances\n"
        << "# (n - 1) over the runs' final fronts; dimensionless. *_ok: 1 when our mean is no "
           "worse\n"
        << "# than the published mean + 3 published standard deviations (sqrt(var)).\n"
        << "problem,runs,upsilon_mean,upsilon_var,published_upsilon_mean,published_upsilon_var,"
           "upsilon_ok,delta_mean,delta_var,published_delta_mean,published_delta_var,delta_ok\n";
    md << "\n## Deb et al. 2002, Tables II and III\n\n"
       << "NSGA-II (real-coded), population 100, 250 generations, seeds 1..10; mean and sample "
          "variance over the runs. Published values from `results/reference/deb2002.csv`. ok: our "
          "mean <= published mean + 3 sqrt(published variance).\n\n"
       << "| problem | Υ mean | Υ var | published Υ mean | published Υ var | Υ ok | Δ mean | "
          "Δ var | published Δ mean | published Δ var | Δ ok |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    const std::size_t pc = published.column("problem");
    for (std::size_t row = 0; row < published.rows.size(); ++row) {
      const std::string problem = published.rows[row][pc];
      if (std::find(o.problems.begin(), o.problems.end(), problem) == o.problems.end()) continue;
      std::vector<double> ups, del;
      for (auto& r : result.runs)
        if (r.problem == problem && r.optimiser == "nsga2")
          ups.push_back(r.indicators.convergence), del.push_back(r.indicators.spread);
      const double pu = published.number(row, published.column("upsilon_mean"));
      const double pv = published.number(row, published.column("upsilon_var"));
      const double pd = published.number(row, published.column("delta_mean"));
      const double pdv = published.number(row, published.column("delta_var"));
      const bool uok = mean(ups) <= pu + 3 * std::sqrt(pv);
      const bool dok = mean(del) <= pd + 3 * std::sqrt(pdv);
      cmp << problem << "," << ups.size() << "," << field(mean(ups)) << "," << field(variance(ups))
          << "," << field(pu) << "," << field(pv) << "," << uok << "," << field(mean(del)) << ","
          << field(variance(del)) << "," << field(pd) << "," << field(pdv) << "," << dok << "\n";
      md << "| " << problem << " | " << brief(mean(ups)) << " | " << brief(variance(ups)) << " | "
         << brief(pu) << " | " << brief(pv) << " | " << (uok ? "yes" : "NO") << " | "
         << brief(mean(del)) << " | " << brief(variance(del)) << " | " << brief(pd) << " | "
         << brief(pdv) << " | " << (dok ? "yes" : "NO") << " |\n";
    }
    write(result, out / "deb2002_comparison.csv", cmp.str());

    // Hypervolume at 25,000 evaluations: the first generation whose total reaches it (generation
    // 249: 100 initial + 249 x 100), and at the end (generation 250, 25,100 evaluations).
    std::ostringstream hv;
    hv << "# NSGA-II hypervolume (default reference: 1.1 per objective) over seeds 1..10, at the\n"
       << "# first generation reaching 25000 evaluations and at the final generation; "
          "dimensionless.\n"
       << "problem,runs,evaluations,median,q1,q3,final_evaluations,final_median\n";
    md << "\n## NSGA-II hypervolume at 25,000 evaluations\n\n"
       << "Reference point 1.1 in every objective; median (IQR) over seeds 1..10 at the first "
          "generation reaching 25,000 evaluations, and the median at the end of the run. "
          "Acceptance: ZDT1 >= 0.868.\n\n"
       << "| problem | evaluations | median HV (IQR) | final evaluations | final median HV |\n"
       << "|---|---|---|---|---|\n";
    for (auto& problem : o.problems) {
      const auto& pi = info.at(problem);
      std::vector<double> at, fin;
      std::size_t evals = 0, final_evals = 0;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].problem != problem || cells[i].optimiser != "nsga2") continue;
        for (auto& b : logs[i])
          if (b.evaluations >= 25000) {
            at.push_back(hypervolume(b.points, pi.reference));
            evals = b.evaluations;
            break;
          }
        fin.push_back(hypervolume(logs[i].back().points, pi.reference));
        final_evals = logs[i].back().evaluations;
      }
      if (at.empty() || fin.empty()) continue;
      const Quartiles q = quartiles(at);
      hv << problem << "," << at.size() << "," << evals << "," << field(q.median) << ","
         << field(q.q1) << "," << field(q.q3) << "," << final_evals << "," << field(median(fin))
         << "\n";
      md << "| " << problem << " | " << evals << " | " << brief(q.median) << " (" << brief(q.iqr())
         << ") | " << final_evals << " | " << brief(median(fin)) << " |\n";
    }
    write(result, out / "deb2002_hypervolume.csv", hv.str());
  }

  write(result, out / "summary.csv", csv.str());
  write(result, out / "summary.md", md.str());
  write(result, out / "summary.tex", tex.str());
  return result;
}

std::string experiment_task(const std::string& task) {
  const toml::table t = toml::parse(task);
  ExperimentOptions o;
  auto names = [&](const char* key) {
    std::vector<std::string> v;
    if (const auto* a = t[key].as_array())
      for (const auto& n : *a) v.push_back(n.value_or(std::string()));
    return v;
  };
  auto count = [&](const char* key) {
    return static_cast<std::size_t>(t[key].value_or(int64_t{0}));
  };
  o.problems = names("problems");
  o.optimisers = names("optimisers");
  o.seeds = count("seeds");
  o.evaluations = count("evaluations");
  o.generations = count("generations");
  o.population = count("population");
  o.preset = t["preset"].value_or(std::string());
  o.truth_points = count("truth_points");
  o.constraints = names("constraints");
  if (const auto* variants = t["variants"].as_table())
    for (const auto& [name, node] : *variants) {
      const toml::table& v = *node.as_table();
      OptimiserVariant variant;
      variant.optimiser = v["optimiser"].value_or(std::string());
      if (const auto* settings = v["settings"].as_table())
        for (const auto& [key, value] : *settings)
          variant.settings.push_back({std::string(key.str()), value.value_or(std::string())});
      o.variants[std::string(name.str())] = variant;
    }
  o.threads = static_cast<unsigned>(count("threads"));
  o.out = t["out"].value_or(std::string());
  o.quiet = true;
  validate(o);
  const std::vector<Cell> cells = grid_cells(o);
  const Cell& c = cells.at(count("cell"));
  std::size_t evaluations = 0;
  const bool resumed = run_cell(o, c, problem_space(o, c.problem), evaluations);
  toml::table r;
  r.insert("resumed", resumed);
  r.insert("evaluations", static_cast<int64_t>(evaluations));
  std::ostringstream s;
  s << toml::toml_formatter(r, toml::format_flags::none);
  return s.str();
}

}  // namespace gaitlab
