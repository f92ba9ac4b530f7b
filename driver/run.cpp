#include "driver/run.hpp"

#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/rng.hpp"
#include "driver/run_files.hpp"
#include "driver/run_folder.hpp"

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

struct Paths {
  fs::path dir, checkpoint, population, pending, state, history, front;
  explicit Paths(const std::string& out)
      : dir(out),
        checkpoint(dir / "checkpoint"),
        population(checkpoint / "population.csv"),
        pending(checkpoint / "population.pending.csv"),
        state(checkpoint / "state.toml"),
        history(dir / "history.csv"),
        front(dir / "front.csv") {}
};

// The files, relative to the run folder.
constexpr const char* kHistory = "history.csv";
constexpr const char* kFront = "front.csv";
constexpr const char* kCheckpoint = "checkpoint";
constexpr const char* kPopulation = "checkpoint/population.csv";
constexpr const char* kPending = "checkpoint/population.pending.csv";
constexpr const char* kState = "checkpoint/state.toml";

struct Loaded {
  CheckpointState state;
  Population population;
  std::vector<HistoryRow> history;
  bool finish_pending = false;  // the kill fell between state.toml and the pending rename
};

// What the format guarantees of a population the driver wrote: genes finite, inside the bounds,
// whole where the problem says integer; violation finite and >= 0; a feasible individual has all
// its objectives, finite. A file breaking this was edited, even when its hash was recomputed.
void check_population_values(const Problem& problem, const Population& pop,
                             const std::string& where) {
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const auto genes = problem.variable_names();
  const auto objectives = problem.objectives();
  for (std::size_t r = 0; r < pop.size(); ++r) {
    const Individual& ind = pop[r];
    const std::string row = where + " row " + std::to_string(r + 1);
    for (std::size_t i = 0; i < ind.x.size(); ++i) {
      const double x = ind.x[i];
      const std::string gene = row + ", gene '" + genes.at(i) + "': " + format_double(x);
      if (!std::isfinite(x)) throw InputError(gene + " is not finite");
      if (x < lo.at(i) || x > hi.at(i))
        throw InputError(gene + " is outside its bounds [" + format_double(lo[i]) + ", " +
                         format_double(hi[i]) + "]");
      if (i < integer.size() && integer[i] && x != std::round(x))
        throw InputError(gene + " is not a whole number (the gene is an integer)");
    }
    if (!std::isfinite(ind.eval.violation) || ind.eval.violation < 0)
      throw InputError(row + ", violation: " + format_double(ind.eval.violation) +
                       " is not finite and >= 0");
    if (!ind.eval.feasible) continue;
    if (ind.eval.objectives.size() != objectives.size())
      throw InputError(row + ": a feasible individual lacks objective values");
    for (std::size_t k = 0; k < objectives.size(); ++k)
      if (!std::isfinite(ind.eval.objectives[k]))
        throw InputError(row + ", objective '" + objectives[k].name +
                         "': " + format_double(ind.eval.objectives[k]) +
                         " is not finite in a feasible individual");
  }
}

// Everything a resume needs, checked before a single byte is written.
Loaded load_checkpoint(const Paths& p, const Optimiser& optimiser, const Problem& problem,
                       const RunOptions& options) {
  const std::string dir = p.dir.string();
  if (!fs::exists(p.state)) {
    if (fs::exists(p.checkpoint))
      throw InputError("cannot resume '" + dir + "': checkpoint/state.toml is missing");
    throw InputError("cannot resume '" + dir + "': it holds no run (no checkpoint/state.toml)");
  }
  Loaded l;
  l.state = parse_state_toml(read_file_bytes(p.state.string()), p.state.string());
  const CheckpointState& s = l.state;
  const std::string where = "cannot resume '" + dir + "': ";
  if (s.problem != problem.name())
    throw InputError(where + "the checkpoint is of problem '" + s.problem + "', not '" +
                     problem.name() + "'");
  if (s.optimiser != optimiser.name())
    throw InputError(where + "the checkpoint is of optimiser '" + s.optimiser + "', not '" +
                     optimiser.name() + "'");
  if (s.seed != options.seed)
    throw InputError(where + "the checkpoint has seed " + std::to_string(s.seed) + ", not " +
                     std::to_string(options.seed));
  if (s.config_text != options.config_text)
    throw InputError(
        where + "the configuration differs from the checkpoint's (" +
        first_difference(options.config_text, s.config_text, "here", "in the checkpoint") + ")");
  if (options.generations > 0 && s.generation > options.generations)
    throw InputError(where + "the checkpoint is at generation " + std::to_string(s.generation) +
                     ", beyond generations " + std::to_string(options.generations));
  if (options.max_evaluations > 0 && s.evaluations > options.max_evaluations)
    throw InputError(where + "the checkpoint has spent " + std::to_string(s.evaluations) +
                     " evaluations, beyond the budget of " +
                     std::to_string(options.max_evaluations));

  // The population the state belongs to: population.csv, or the pending file when a kill fell
  // between committing state.toml and renaming the pending file.
  std::string bytes;
  std::string source = p.population.string();
  bool found = false;
  if (fs::exists(p.population)) {
    bytes = read_file_bytes(p.population.string());
    found = content_hash(bytes) == s.population_hash;
  }
  if (!found && fs::exists(p.pending)) {
    std::string pending = read_file_bytes(p.pending.string());
    if (content_hash(pending) == s.population_hash) {
      bytes = std::move(pending);
      source = p.pending.string();
      found = l.finish_pending = true;
    }
  }
  if (!found) {
    if (!fs::exists(p.population)) throw InputError(where + "checkpoint/population.csv is missing");
    // Name the first column that differs, when the file still parses.
    std::string detail = "the file was edited, truncated or belongs to another generation";
    try {
      const auto sums = column_checksums(parse_csv(bytes, kPopulation));
      for (auto& [column, hash] : s.population_columns) {
        const auto it = sums.find(column);
        if (it == sums.end() || it->second != hash) {
          detail = "column '" + column + "' was edited or damaged";
          break;
        }
      }
    } catch (const InputError& e) {
      detail = std::string("the file is damaged: ") + e.what();
    }
    throw InputError(where + "checkpoint/population.csv does not match state.toml (hash " +
                     content_hash(bytes) + ", expected " + s.population_hash + "): " + detail);
  }
  std::size_t generation = 0;
  l.population = parse_population_csv(problem, bytes, source, generation);
  if (generation != s.generation)
    throw InputError(where + source + " holds generation " + std::to_string(generation) +
                     ", state.toml says " + std::to_string(s.generation));
  check_population_values(problem, l.population, where + source);

  Rng rng;
  rng.set_state(s.rng_state);  // InputError when unreadable
  if (rng.state() != s.rng_state)
    throw InputError(where +
                     "corrupt RNG state in checkpoint/state.toml (does not re-serialise "
                     "to itself)");

  if (!fs::exists(p.history)) throw InputError(where + "history.csv is missing");
  auto rows = read_history_csv(p.history.string());
  for (std::size_t g = 0; g <= s.generation; ++g)
    if (g >= rows.size() || rows[g].generation != g)
      throw InputError(where + "history.csv lacks the row of generation " + std::to_string(g));
  rows.resize(s.generation + 1);  // rows of generations after the checkpoint are dropped
  const auto sums = history_checksums(rows);
  if (s.history.empty()) throw InputError(where + "state.toml holds no history checksums");
  for (auto& [column, hash] : s.history) {
    const auto it = sums.find(column);
    if (it == sums.end())
      throw InputError(where + "state.toml has a checksum of history column '" + column +
                       "', which history.csv lacks");
    if (it->second != hash)
      throw InputError(where + "history.csv column '" + column + "' (generations 0.." +
                       std::to_string(s.generation) +
                       ") does not match its checksum in state.toml: the file was edited");
  }
  if (rows.back().evaluations != s.evaluations)
    throw InputError(where + "history.csv says " + std::to_string(rows.back().evaluations) +
                     " evaluations at generation " + std::to_string(s.generation) +
                     ", state.toml says " + std::to_string(s.evaluations));
  l.history = std::move(rows);
  return l;
}

// A fresh run writes into an empty folder, or into one holding only what a killed first
// generation of this command left (history.csv, the pending population: nothing committed),
// which it removes. Anything else is refused with the folder untouched.
void prepare_fresh(RunFolder& folder) {
  const std::string dir = folder.dir().string();
  for (const char* f : {kState, kPopulation, kFront})
    if (fs::exists(folder.path(f)))
      throw InputError("'" + dir + "' already holds a run (" + f +
                       "); use --resume or another --out");
  // A killed writer's temporaries are nobody's data, whoever owns the folder.
  std::vector<std::string> entries;
  for (auto& e : folder.entries())
    if (!is_temporary_name(e)) entries.push_back(e);
  bool own = folder.previous_command() == "optimise";
  for (auto& e : entries) own = own && (e == kHistory || e == std::string(kCheckpoint) + "/");
  for (auto& e : folder.entries(kCheckpoint))
    own = own && (e == "population.pending.csv" || is_temporary_name(e));
  if (!entries.empty() && !own)
    throw InputError(folder.refusal(
        "it is not a gaitlab optimise run and nothing in it is overwritten; use another --out"));
  folder.claim();
  for (const char* f : {kHistory, kCheckpoint})
    if (fs::exists(folder.path(f))) folder.remove(f);
}

std::string default_summary(const Problem& problem, const Population& pop) {
  const auto row = history_row(problem, pop, 0, 0, 0.0);
  const auto o = problem.objectives().at(0);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", row.best);
  return "best " + o.name + " " + buf + (o.unit.empty() ? "" : " " + o.unit) + "  feasible " +
         std::to_string(row.feasible_count) + "/" + std::to_string(pop.size());
}

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

const char* describe(StopReason reason) {
  switch (reason) {
    case StopReason::generations:
      return "generation limit";
    case StopReason::evaluations:
      return "evaluation budget";
    case StopReason::optimiser:
      return "optimiser's own stopping rule";
  }
  return "?";
}

void validate(const RunOptions& o) {
  if (o.generations < 1 && o.max_evaluations < 1)
    throw InputError(
        "generations and max_evaluations are both 0: give a generation limit or a budget");
  if (o.out_dir.empty()) throw InputError("out_dir must not be empty");
  if (std::isnan(o.checkpoint_seconds) || o.checkpoint_seconds < 0)
    throw InputError("checkpoint_seconds must be >= 0 (infinity: no time rule), got " +
                     format_double(o.checkpoint_seconds));
  if (!(o.progress_interval_s >= 0))
    throw InputError("progress_interval_s must be >= 0, got " +
                     format_double(o.progress_interval_s));
  try {
    (void)toml::parse(o.config_text, std::string("config_text"));
  } catch (const toml::parse_error& e) {
    throw InputError("config_text is not valid TOML: " + std::string(e.description()));
  }
}

RunResult run_optimisation(const Optimiser& optimiser, const Problem& problem, Evaluator& evaluator,
                           const RunOptions& options, const Vector& start) {
  validate(options);
  const double t0 = now_s();
  const Paths p(options.out_dir);
  if (options.resume && !fs::exists(p.dir))
    throw InputError("cannot resume '" + options.out_dir + "': no such folder");
  std::unique_ptr<RunFolder> own_folder;
  if (!options.folder) own_folder = std::make_unique<RunFolder>(options.out_dir, "optimise");
  RunFolder& folder = options.folder ? *options.folder : *own_folder;
  if (folder.dir() != p.dir)
    throw std::logic_error("RunOptions::folder is '" + folder.dir().string() + "', out_dir '" +
                           options.out_dir + "'");

  // The cache lives for this call: a later run on the same Evaluator starts without it.
  struct CacheScope {
    Evaluator& e;
    ~CacheScope() { e.set_cache(false); }
  } cache_scope{evaluator};
  evaluator.set_cache(options.cache);

  RunResult result;
  Rng rng(options.seed);
  std::vector<HistoryRow> history;
  double elapsed_before = 0.0;
  std::size_t generation = 0;
  Population pop;

  auto elapsed = [&] { return elapsed_before + (now_s() - t0); };
  std::unique_ptr<HistoryFile> history_file;  // history.csv's text, a row at a time
  auto start_history = [&] {
    history_file = std::make_unique<HistoryFile>(problem);
    for (const HistoryRow& row : history) history_file->add(row);
  };
  std::size_t last_checkpoint = 0;  // generation
  double last_checkpoint_s = 0.0;   // now_s() of it
  // Atomic writes in commit order (see run.hpp).
  auto commit = [&] {
    folder.write(kHistory, history_file->text());
    const CsvTable table = population_table(problem, pop, generation);
    const std::string csv = table.to_string();
    folder.write(kPending, csv);
    CheckpointState s;
    s.generation = generation;
    s.evaluations = evaluator.count();
    s.seed = options.seed;
    s.optimiser = optimiser.name();
    s.problem = problem.name();
    s.rng_state = rng.state();
    s.population_hash = content_hash(csv);
    s.elapsed_s = history.back().elapsed_s;
    s.config_text = options.config_text;
    s.history = history_file->checksums();
    s.population_columns = column_checksums(table);
    try {
      folder.write(kState, state_toml(s));
    } catch (const InputError&) {
      // Not committed (a full disk, say): the pending population is nobody's, and goes.
      std::error_code ec;
      fs::remove(folder.path(kPending), ec);
      throw;
    }
    folder.rename(kPending, kPopulation);
    last_checkpoint = generation;
    last_checkpoint_s = now_s();
  };
  auto end_generation = [&](bool checkpoint) {
    history.push_back(history_row(problem, pop, generation, evaluator.count(), elapsed()));
    history_file->add(history.back());
    if (checkpoint) commit();
    if (options.on_generation) options.on_generation(generation, evaluator.count(), pop);
  };
  auto check_population = [&](const char* step) {
    if (pop.empty())
      throw std::logic_error("optimiser '" + optimiser.name() + "' returned an empty population (" +
                             step + ")");
  };

  if (options.resume) {
    // A finished folder has no lock file naming its command: an experiment's is known by its
    // experiment.toml, a table's by its table.csv.
    std::string owner = folder.previous_command();
    if (owner.empty() && fs::exists(folder.path("experiment.toml"))) owner = "experiment";
    if (owner.empty() && fs::exists(folder.path("table.csv"))) owner = "table";
    if (!owner.empty() && owner != "optimise")
      throw InputError("cannot resume '" + options.out_dir + "': it is a gaitlab " + owner +
                       " folder, not an optimise run");
    Loaded l = load_checkpoint(p, optimiser, problem, options);
    // Checked: from here on writing is allowed.
    folder.claim();
    if (l.finish_pending) folder.rename(kPending, kPopulation);
    rng.set_state(l.state.rng_state);
    evaluator.set_count(l.state.evaluations);
    evaluator.set_limit(options.max_evaluations);
    pop = std::move(l.population);
    generation = l.state.generation;
    history = std::move(l.history);
    elapsed_before = l.state.elapsed_s;
    last_checkpoint = generation;
    last_checkpoint_s = now_s();
    result.resumed = true;
    if (options.on_generation) options.on_generation(generation, evaluator.count(), pop);
  } else {
    prepare_fresh(folder);
  }
  const std::size_t evaluations_before = result.resumed ? evaluator.count() : 0;

  // With no generation limit the progress steps are evaluations, so the ETA counts the budget.
  const bool by_evaluations = options.generations == 0;
  ProgressOptions po;
  po.label = by_evaluations ? "evaluation" : "generation";
  po.total = by_evaluations ? options.max_evaluations : options.generations;
  po.start = by_evaluations ? evaluator.count() : generation;
  if (!options.resume) po.start = 0;
  po.steps_per_report_vary = by_evaluations;
  po.quiet = options.quiet;
  po.out = options.log;
  // `last`: no generation follows. An optimiser that stops by its own rule (NLopt's tolerances)
  // ends before the generation limit or budget the ETA counts down to, so its last line must
  // not still project the steps it will never run.
  po.min_interval_s = options.progress_interval_s;
  Progress progress(po);
  auto report = [&](bool last) {
    if (options.quiet) return;
    // Built only for a line that prints: the summary (a front's hypervolume, say) is not free.
    auto summary = [&] {
      std::string s = options.summary ? options.summary(pop) : default_summary(problem, pop);
      return by_evaluations ? "generation " + std::to_string(generation) + "  " + s : s;
    };
    progress.report(by_evaluations ? evaluator.count() : generation, evaluator.count(), summary,
                    last);
  };

  auto budget_reached = [&] {
    return options.max_evaluations > 0 && evaluator.count() >= options.max_evaluations;
  };
  auto generations_left = [&] {
    return options.generations == 0 || generation < options.generations;
  };
  auto more = [&] {
    return generations_left() && !budget_reached() && !optimiser.done(problem, pop);
  };
  start_history();
  if (!options.resume) {
    evaluator.set_count(0);
    evaluator.set_limit(options.max_evaluations);
    pop = optimiser.initialise(problem, start, evaluator, rng);
    check_population("initialise");
    end_generation(true);
    report(!more());
  }
  for (bool go = more(); go;) {
    pop = optimiser.evolve(problem, pop, evaluator, rng);
    check_population("evolve");
    ++generation;
    go = more();
    const bool due = !go ||
                     (options.checkpoint_every > 0 &&
                      generation - last_checkpoint >= options.checkpoint_every) ||
                     now_s() - last_checkpoint_s >= options.checkpoint_seconds;
    end_generation(due);
    report(!go);
  }
  // Dropped history rows (resume) must not linger even when no generation was run.
  if (result.resumed) folder.write(kHistory, history_file->text());
  folder.write(kFront, front_csv(problem, pop, front_order(problem, pop)));

  result.generations = generation;
  result.evaluations = evaluator.count();
  result.session_evaluations = evaluator.count() - evaluations_before;
  result.cache_hits = evaluator.cache_hits();
  result.optimiser_done = optimiser.done(problem, pop);
  result.budget_reached = budget_reached();
  result.stop = result.optimiser_done   ? StopReason::optimiser
                : result.budget_reached ? StopReason::evaluations
                                        : StopReason::generations;
  result.session_s = now_s() - t0;
  result.elapsed_s = elapsed_before + result.session_s;
  result.population = std::move(pop);
  if (own_folder) own_folder->finish();
  return result;
}

std::string first_difference(const std::string& a, const std::string& b, const std::string& label_a,
                             const std::string& label_b) {
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  for (std::size_t line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(ia, la));
    const bool gb = static_cast<bool>(std::getline(ib, lb));
    if (!ga && !gb) return "they differ in line endings";
    if (!ga) la = "<end>";
    if (!gb) lb = "<end>";
    if (!ga || !gb || la != lb)
      return "line " + std::to_string(line) + ": '" + la + "' " + label_a + ", '" + lb + "' " +
             label_b;
  }
}

}  // namespace gaitlab
