#include "studies/experiment.hpp"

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

#include "analysis/indicators.hpp"
#include "analysis/stats.hpp"
#include "benchmarks/catalogue.hpp"
#include "benchmarks/problems.hpp"
#include "core/constrained_problem.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/evaluator.hpp"
#include "core/mpi.hpp"
#include "core/names.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "driver/optimise_job.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"
#include "optimisers/registry.hpp"
#include "studies/batch.hpp"
#include "studies/experiment_report.hpp"
#include "studies/experiment_summary.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The registry optimiser behind a grid name (a variant's base, else the name itself).
std::string base_optimiser(const ExperimentOptions& o, const std::string& name) {
  const auto it = o.variants.find(name);
  return it == o.variants.end() ? name : it->second.optimiser;
}

ProblemConfig problem_config(const ExperimentOptions& o, const std::string& problem,
                             const std::string& optimiser) {
  ProblemConfig c;
  c.objectives = split_problem_spec(problem).second;
  c.rollout.physics.engine = o.engine;
  if (!o.problem_objects.count(problem))  // a user's object has its own objectives
    give_objectives_for(c, problem, optimiser_kind(base_optimiser(o, optimiser)));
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

// How a problem's individuals become minimised indicator vectors (Problem::indicator_space).
struct Space {
  std::vector<IndicatorAxis> axes;
  std::vector<std::string> columns;

  Vector point(const Individual& ind) const {
    Vector v(axes.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = axes[i].value(ind.eval);
    return v;
  }
  std::vector<Vector> front(const Population& pop) const {
    std::vector<Vector> pts;
    for (auto& ind : pop)
      if (ind.eval.feasible) pts.push_back(point(ind));
    return nondominated(pts);
  }
};

Space space_of(const Problem& problem) {
  Space s;
  s.axes = problem.indicator_space();
  for (auto& a : s.axes) s.columns.push_back(a.name);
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
// from that one on (a resumed run restarts at the checkpoint generation, driver/run.hpp).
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

// A shard's hold on DIR: a shared flock on DIR/gaitlab.lock, so shards run side by side while a
// run without a shard (RunFolder's exclusive flock) cannot start, nor a shard during one; and an
// exclusive one on DIR/gaitlab.lock.shard-K-of-N, so the same shard twice at once is refused
// (its pid named) before either touches a run.
class ShardLock {
 public:
  ShardLock(const fs::path& dir, std::size_t index, std::size_t count)
      : own_path_(dir / ("gaitlab.lock.shard-" + std::to_string(index) + "-of-" +
                         std::to_string(count))) {
    const std::string where = "--out '" + dir.string() + "'";
    shared_ = take_lock_file(dir / "gaitlab.lock", LOCK_SH, where);
    if (shared_ < 0)
      throw InputError(where +
                       " is in use by another gaitlab command (not a --shard of this "
                       "experiment); wait for it to finish");
    std::string pid;
    try {
      own_ = take_lock_file(own_path_, LOCK_EX, where, &pid);
    } catch (...) {
      ::close(shared_);
      throw;
    }
    if (own_ < 0) {
      ::close(shared_);
      throw InputError(where + ": shard " + std::to_string(index) + "/" + std::to_string(count) +
                       " is already running there (pid " + pid + ")");
    }
    const std::string text = "pid " + std::to_string(::getpid()) + "\n";
    if (::ftruncate(own_, 0) != 0 ||
        ::pwrite(own_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      ::close(own_);
      ::close(shared_);
      throw InputError(where + ": cannot write " + own_path_.filename().string());
    }
  }
  ~ShardLock() {
    if (own_ >= 0) ::close(own_);
    ::close(shared_);
  }
  // The shard has ended well: its own lock file goes. gaitlab.lock stays (other shards may hold
  // it) until the merge, which finishes the folder.
  void finish() {
    drop_lock_file(own_, own_path_);
    own_ = -1;
  }
  ShardLock(const ShardLock&) = delete;
  ShardLock& operator=(const ShardLock&) = delete;

 private:
  fs::path own_path_;
  int shared_ = -1, own_ = -1;
};

// gaitlab.lock and the shards' locks: the folder's own, never listed as its contents.
bool is_lock_name(const std::string& name) {
  return name.rfind("gaitlab.lock", 0) == 0;
}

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
  // No committed generation: whatever a killed first generation left is discarded, under the
  // run's lock (a live writer's folder is refused, its pid named) and keeping the lock file, which
  // another process may hold.
  if (!job.resume && fs::exists(c.dir)) {
    const RunFolder held(c.dir.string(), "optimise", "run folder");
    for (const auto& e : fs::directory_iterator(c.dir))
      if (e.path().filename() != "gaitlab.lock") fs::remove_all(e.path());
  }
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
  return space_of(*grid_problem(o, name));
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
  // Only when not the default, so experiment.toml files from before still match.
  if (o.engine != PhysicsOptions::Engine::bullet) t.insert("engine", engine_name(o.engine));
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
  t.insert("study", "experiment");  // studies/study_task.hpp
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
    if (o.engine != PhysicsOptions::Engine::bullet &&
        std::none_of(bases.begin(), bases.end(), [&](const std::string& b) {
          return !o.problem_objects.count(b) && problem_traits(b).physics;
        }))
      throw InputError("--engine applies to gait problems, and the grid has none");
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
    check_name(name, "variant");  // a folder name under runs/: never "..", never a path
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
  // A merge reads what shards wrote: a folder without their experiment.toml is refused before
  // anything is created or written in it.
  if (o.merge && !fs::exists(out / "experiment.toml"))
    throw InputError("--merge: '" + o.out +
                     "' holds no experiment (no experiment.toml); run its shards first (--shard "
                     "K/N), or drop --merge");
  std::unique_ptr<RunFolder> folder;
  std::unique_ptr<ShardLock> shard_lock;
  std::vector<std::string> entries;
  if (sharded) {
    fs::create_directories(out);
    shard_lock = std::make_unique<ShardLock>(out, o.shard_index, o.shard_count);
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      if (!is_lock_name(name)) entries.push_back(name + (e.is_directory() ? "/" : ""));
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
    pi.space = space_of(*problem);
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
  // The runs (studies/batch.hpp): under mpirun whole runs to the worker ranks (experiment_task),
  // each into its own folder, rank 0 keeping the lock on DIR and writing the summary from disk
  // below, as after a resume. A problem written in Python evaluates its batches on the calling
  // thread with the GIL held, so such a grid keeps one run at a time, on rank 0.
  std::vector<BatchItem> items;
  for (std::size_t i : to_run) {
    const Cell& c = cells[i];
    BatchItem item;
    item.what = c.problem + " " + c.optimiser + " seed " + std::to_string(c.seed);
    item.generations = o.generations;
    item.evaluations = o.evaluations;
    if (o.problem_objects.empty()) item.task = task_text(o, i);
    items.push_back(std::move(item));
  }
  BatchOptions bo;
  bo.threads = o.threads;
  bo.side_by_side = o.problem_objects.empty();
  bo.quiet = o.quiet;
  bo.log = o.log;
  run_batch(
      items, bo,
      [&](std::size_t k, unsigned threads, const InRun& in_run) {
        const Cell& c = cells[to_run[k]];
        BatchDone d;
        d.resumed = run_cell(o, c, info.at(c.problem).space, d.evaluations, in_run, threads);
        return d;
      },
      [&](std::size_t k, const BatchDone& d) {
        executed[to_run[k]] = true;
        ++result.executed;
        result.resumed += d.resumed;
        if (result.runs_by_rank.size() <= d.rank) result.runs_by_rank.resize(d.rank + 1, 0);
        ++result.runs_by_rank[d.rank];
      });

  if (sharded) {  // the summary needs every run: a run without --shard merges
    shard_lock->finish();
    return result;
  }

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
      "# studies/experiment.hpp), dimensionless or in the objectives' units; NA = not\n"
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

  // Analyse and render (studies/experiment_summary.hpp, studies/experiment_report.hpp).
  std::vector<ProblemReference> references;
  for (auto& name : o.problems) {
    const auto& pi = info.at(name);
    references.push_back({name, pi.derived, pi.space.columns, pi.reference});
  }
  write(result, out / "references.csv", references_csv(references));
  const ExperimentSummary summary = summarise(o, result.runs);
  ExperimentDesign design;
  design.problems = o.problems;
  design.optimisers = o.optimisers;
  design.seeds = o.seeds;
  design.evaluations = o.evaluations;
  design.generations = o.generations;
  design.population = o.population;
  design.variants = o.variants;
  design.deb2002 = o.preset == "deb2002";
  std::vector<Deb2002Row> deb2002;
  std::vector<HypervolumeAt> hv;
  if (design.deb2002) {
    deb2002 = compare_deb2002(o.problems, result.runs,
                              read_csv(source_path("data/reference/deb2002.csv")));
    write(result, out / "deb2002_comparison.csv", deb2002_comparison_csv(deb2002));
    // Hypervolume at 25,000 evaluations: the first generation whose total reaches it
    // (generation 249: 100 initial + 249 x 100), and at the end (generation 250, 25,100).
    for (auto& problem : o.problems) {
      const auto& pi = info.at(problem);
      std::vector<double> at, fin;
      HypervolumeAt h;
      h.problem = problem;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].problem != problem || cells[i].optimiser != "nsga2") continue;
        for (auto& b : logs[i])
          if (b.evaluations >= 25000) {
            at.push_back(hypervolume(b.points, pi.reference));
            h.evaluations = b.evaluations;
            break;
          }
        fin.push_back(hypervolume(logs[i].back().points, pi.reference));
        h.final_evaluations = logs[i].back().evaluations;
      }
      if (at.empty() || fin.empty()) continue;
      h.runs = at.size();
      h.q = quartiles(at);
      h.final_median = median(fin);
      hv.push_back(h);
    }
    write(result, out / "deb2002_hypervolume.csv", deb2002_hypervolume_csv(hv));
  }
  write(result, out / "summary.csv", summary_csv(summary));
  write(result, out / "summary.md", summary_md(design, summary, references, deb2002, hv));
  write(result, out / "summary.tex", summary_tex(summary));
  folder->finish();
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
  o.engine = engine_from_name(t["engine"].value_or(std::string("bullet")), "engine");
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
  BatchDone d;
  d.resumed = run_cell(o, c, problem_space(o, c.problem), d.evaluations);
  return batch_reply(d);
}

}  // namespace gaitlab
