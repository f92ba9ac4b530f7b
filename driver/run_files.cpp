#include "driver/run_files.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "core/error.hpp"
#include "core/pareto.hpp"
#include "core/toml_guard.hpp"

static_assert(TOML_EXCEPTIONS, "run_files expects toml++ built with exceptions");

namespace gaitlab {

namespace {

const char* sense_word(Sense s) {
  return s == Sense::minimise ? "min" : "max";
}

// Like CsvTable::number but accepts nan/inf: an infeasible evaluation may hold them and the
// checkpoint must give them back.
double parse_double(const std::string& s, const std::string& where) {
  double v = 0;
  if (!parse_number(s, v)) throw InputError(where + ": '" + s + "' is not a number");
  return v;
}

std::size_t parse_size(const std::string& s, const std::string& where) {
  std::size_t v = 0;
  if (!parse_count(s, v)) throw InputError(where + ": '" + s + "' is not a non-negative integer");
  return v;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (auto& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

std::string objectives_comment(const Problem& problem) {
  std::string out = "objectives: ";
  bool first = true;
  for (auto& o : problem.objectives()) {
    out += (first ? "" : ",") + o.name + ":" + sense_word(o.sense);
    first = false;
  }
  return out;
}

void describe_columns(const Problem& problem, std::vector<std::string>& comments) {
  for (auto& o : problem.objectives())
    comments.push_back("objective " + o.name + ": " +
                       (o.sense == Sense::minimise ? "minimise" : "maximise") + ", unit " +
                       (o.unit.empty() ? "1" : o.unit));
  comments.push_back("columns: " + std::string(gene_prefix) +
                     "<name> a decision variable (gene), <name> an objective (listed above), " +
                     metric_prefix + "<name> a metric");
  if (!problem.metric_names().empty())
    comments.push_back("metrics (units in their names): " + join(problem.metric_names()));
  comments.push_back(
      "feasible: 1 or 0; violation: constraint violation >= 0 (Deb 2002); reason: why "
      "infeasible, percent-escaped (%2C comma, %25 percent, %0A newline)");
  comments.push_back("doubles are written round-trip exact; an empty cell is a value not recorded");
}

// How many genes, objectives and metrics a problem's rows hold (asked once per file: the
// problem's methods build vectors of names).
struct Shape {
  std::size_t genes, objectives, metrics;
  explicit Shape(const Problem& p)
      : genes(p.dimension()), objectives(p.objectives().size()), metrics(p.metric_names().size()) {}
};

// Cells for one individual: genes, objectives, metrics (empty cells for values not recorded).
void value_cells(const Problem& problem, const Shape& shape, const Individual& ind,
                 std::vector<std::string>& row) {
  const std::size_t n = shape.genes, m = shape.objectives, k = shape.metrics;
  if (ind.x.size() != n)
    throw std::logic_error("individual has " + std::to_string(ind.x.size()) + " genes, problem '" +
                           problem.name() + "' has " + std::to_string(n));
  if (ind.eval.objectives.size() > m || ind.eval.metrics.size() > k)
    throw std::logic_error("evaluation holds more objectives or metrics than problem '" +
                           problem.name() + "' declares");
  for (double v : ind.x) row.push_back(format_double(v));
  for (std::size_t i = 0; i < m; ++i)
    row.push_back(i < ind.eval.objectives.size() ? format_double(ind.eval.objectives[i]) : "");
  for (std::size_t i = 0; i < k; ++i)
    row.push_back(i < ind.eval.metrics.size() ? format_double(ind.eval.metrics[i]) : "");
}

void tail_cells(const Individual& ind, std::vector<std::string>& row) {
  row.push_back(ind.eval.feasible ? "1" : "0");
  row.push_back(format_double(ind.eval.violation));
  row.push_back(escape_field(ind.eval.reason));
}

// A run of optional values: leading non-empty cells, then only empty ones.
Vector optional_values(const std::vector<std::string>& row, std::size_t from, std::size_t count,
                       const std::string& where) {
  Vector out;
  bool ended = false;
  for (std::size_t i = 0; i < count; ++i) {
    const std::string& s = row[from + i];
    if (s.empty()) {
      ended = true;
      continue;
    }
    if (ended) throw InputError(where + ": a value follows an empty cell");
    out.push_back(parse_double(s, where));
  }
  return out;
}

// Parses genes..reason starting at column `from`; `skip` is a column index to ignore (or npos).
Individual parse_individual(const Problem& problem, const std::vector<std::string>& row,
                            std::size_t from, std::size_t skip, const std::string& where) {
  const std::size_t n = problem.dimension();
  const std::size_t m = problem.objectives().size();
  const std::size_t k = problem.metric_names().size();
  std::vector<std::string> cells;
  for (std::size_t i = from; i < row.size(); ++i)
    if (i != skip) cells.push_back(row[i]);
  Individual ind;
  for (std::size_t i = 0; i < n; ++i) ind.x.push_back(parse_double(cells[i], where));
  ind.eval.objectives = optional_values(cells, n, m, where);
  ind.eval.metrics = optional_values(cells, n + m, k, where);
  const std::string& f = cells[n + m + k];
  if (f != "0" && f != "1") throw InputError(where + ": feasible must be 1 or 0, got '" + f + "'");
  ind.eval.feasible = f == "1";
  ind.eval.violation = parse_double(cells[n + m + k + 1], where);
  ind.eval.reason = unescape_field(cells[n + m + k + 2]);
  return ind;
}

std::vector<std::string> value_columns(const Problem& problem) {
  std::vector<std::string> cols;
  for (auto& v : problem.variable_names()) cols.push_back(gene_column(v));
  for (auto& o : problem.objectives()) cols.push_back(o.name);
  for (auto& m : problem.metric_names()) cols.push_back(metric_column(m));
  return cols;
}

bool has_fitness(const Problem& problem) {
  for (auto& m : problem.metric_names())
    if (m == "fitness") return true;
  for (auto& o : problem.objectives())
    if (o.name == "fitness") return true;
  return false;
}

void check_header(const CsvTable& t, const std::vector<std::string>& expected,
                  const std::string& what, const Problem& problem) {
  if (t.columns == expected) return;
  // Files from before the x./m. prefixes: say so rather than list two long headers.
  const auto vars = problem.variable_names();
  if (!vars.empty() && t.has_column(vars.front()) && !t.has_column(gene_column(vars.front())))
    throw InputError("'" + what + "' has the columns of an older gaitlab (gene '" + vars.front() +
                     "' without the '" + gene_prefix +
                     "' prefix); it cannot be read safely: " + "rerun to rewrite it");
  throw InputError("'" + what + "' columns do not match problem '" + problem.name() +
                   "': expected " + join(expected) + "; found " + join(t.columns));
}

// 64-bit FNV-1a, streamable: fnv1a(fnv1a(kFnvBasis, a), b) is the hash of a + b.
constexpr std::uint64_t kFnvBasis = 14695981039346656037ull;
std::uint64_t fnv1a(std::uint64_t h, std::string_view bytes) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return h;
}
std::string hash_text(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::vector<std::string> history_columns() {
  return {"generation", "evaluations", "best", "median", "feasible_count", "elapsed_s"};
}

std::vector<std::string> history_cells(const HistoryRow& r) {
  return {
      std::to_string(r.generation), std::to_string(r.evaluations),    format_double(r.best),
      format_double(r.median),      std::to_string(r.feasible_count), format_double(r.elapsed_s)};
}

// The canonical text of every state.toml field, whose content_hash [checksums] holds.
std::map<std::string, std::string> state_fields(const CheckpointState& s) {
  std::string history, population;
  for (auto& [column, hash] : s.history) history += column + "=" + hash + "\n";
  for (auto& [column, hash] : s.population_columns) population += column + "=" + hash + "\n";
  return {{"generation", std::to_string(s.generation)},
          {"evaluations", std::to_string(s.evaluations)},
          {"seed", std::to_string(s.seed)},
          {"optimiser", s.optimiser},
          {"problem", s.problem},
          {"population_hash", s.population_hash},
          {"elapsed_s", format_double(s.elapsed_s)},
          {"rng_state", s.rng_state},
          {"config_text", s.config_text},
          {"history", history},
          {"population_columns", population}};
}

std::string field_checksum(const std::string& key, const std::string& value) {
  return content_hash(key + "\n" + value);
}

}  // namespace

// ---- population ----------------------------------------------------------------------------

std::vector<std::string> population_columns(const Problem& problem) {
  std::vector<std::string> cols = {"generation", "individual"};
  for (auto& c : value_columns(problem)) cols.push_back(c);
  for (const char* c : {"feasible", "violation", "reason"}) cols.push_back(c);
  return cols;
}

CsvTable population_table(const Problem& problem, const Population& population,
                          std::size_t generation) {
  CsvTable t;
  t.comments.push_back("gaitlab checkpoint population: problem " + problem.name() +
                       ", generation " + std::to_string(generation) + ", " +
                       std::to_string(population.size()) + " individuals");
  t.comments.push_back(objectives_comment(problem));
  describe_columns(problem, t.comments);
  t.columns = population_columns(problem);
  t.rows.reserve(population.size());
  const Shape shape(problem);
  for (std::size_t i = 0; i < population.size(); ++i) {
    std::vector<std::string> row;
    row.reserve(t.columns.size());
    row.push_back(std::to_string(generation));
    row.push_back(std::to_string(i));
    value_cells(problem, shape, population[i], row);
    tail_cells(population[i], row);
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string population_csv(const Problem& problem, const Population& population,
                           std::size_t generation) {
  return population_table(problem, population, generation).to_string();
}

Population parse_population_csv(const Problem& problem, const std::string& text,
                                const std::string& what, std::size_t& generation) {
  const CsvTable t = parse_csv(text, what);
  check_header(t, population_columns(problem), what, problem);
  Population pop;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string where = "'" + what + "' row " + std::to_string(r + 1);
    const std::size_t g = parse_size(t.rows[r][0], where + " generation");
    if (r == 0) generation = g;
    if (g != generation)
      throw InputError(where + ": generation " + std::to_string(g) + ", earlier rows have " +
                       std::to_string(generation));
    if (parse_size(t.rows[r][1], where + " individual") != r)
      throw InputError(where + ": individual should be " + std::to_string(r));
    pop.push_back(parse_individual(problem, t.rows[r], 2, std::string::npos, where));
  }
  if (pop.empty()) throw InputError("'" + what + "' holds no individuals");
  return pop;
}

Population read_population_csv(const Problem& problem, const std::string& path,
                               std::size_t& generation) {
  return parse_population_csv(problem, read_file_bytes(path), path, generation);
}

// ---- front ---------------------------------------------------------------------------------

std::vector<std::string> front_columns(const Problem& problem) {
  std::vector<std::string> cols = {"individual"};
  for (auto& c : value_columns(problem)) cols.push_back(c);
  if (!has_fitness(problem)) cols.push_back("fitness");
  for (const char* c : {"feasible", "violation", "reason"}) cols.push_back(c);
  return cols;
}

std::string front_csv(const Problem& problem, const Population& population,
                      const std::vector<std::size_t>& order) {
  const auto info = problem.objectives();
  CsvTable t;
  if (info.size() > 1)
    t.comments.push_back("gaitlab front: the final non-dominated feasible individuals of problem " +
                         problem.name() + ", best first objective first");
  else
    t.comments.push_back("gaitlab front: the final population of problem " + problem.name() +
                         ", feasible best first, then infeasible by violation");
  t.comments.push_back(objectives_comment(problem));
  describe_columns(problem, t.comments);
  t.comments.push_back("individual: index in the final population (checkpoint/population.csv)");
  const bool own_fitness = has_fitness(problem);
  if (!own_fitness)
    t.comments.push_back("fitness: the problem records no fitness; this column equals objective " +
                         info.at(0).name);
  t.columns = front_columns(problem);
  for (std::size_t i : order) {
    const Individual& ind = population.at(i);
    std::vector<std::string> row = {std::to_string(i)};
    value_cells(problem, Shape(problem), ind, row);
    if (!own_fitness)
      row.push_back(ind.eval.objectives.empty() ? "" : format_double(ind.eval.objectives[0]));
    tail_cells(ind, row);
    t.rows.push_back(std::move(row));
  }
  return t.to_string();
}

Population read_front_csv(const Problem& problem, const std::string& path) {
  const CsvTable t = parse_csv(read_file_bytes(path), path);
  check_header(t, front_columns(problem), path, problem);
  const std::size_t fitness_col = has_fitness(problem) ? std::string::npos : t.column("fitness");
  Population pop;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string where = "'" + path + "' row " + std::to_string(r + 1);
    Individual ind = parse_individual(problem, t.rows[r], 1, fitness_col, where);
    if (fitness_col != std::string::npos) {
      const std::string expect =
          ind.eval.objectives.empty() ? "" : format_double(ind.eval.objectives[0]);
      if (t.rows[r][fitness_col] != expect)
        throw InputError(where + ": fitness '" + t.rows[r][fitness_col] +
                         "' differs from the first objective '" + expect + "'");
    }
    pop.push_back(std::move(ind));
  }
  return pop;
}

std::string front_point_file(std::size_t row) {
  char name[32];
  std::snprintf(name, sizeof name, "front/%03zu.toml", row);
  return name;
}

FrontMember read_front_member(const std::string& dir, std::size_t row) {
  const std::string path = (std::filesystem::path(dir) / "front.csv").string();
  if (!std::filesystem::is_regular_file(path))
    throw InputError("'" + path + "' is missing: not a finished run folder");
  const CsvTable t = parse_csv(read_file_bytes(path), path);
  FrontMember m;
  m.row = row;
  m.rows = t.rows.size();
  if (row >= t.rows.size())
    throw InputError("'" + path + "' has no row " + std::to_string(row) + " (" +
                     (t.rows.empty() ? std::string("it has no rows")
                                     : "rows 0 to " + std::to_string(t.rows.size() - 1)) +
                     ")");
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    double v;
    if (parse_number(t.rows[row][c], v)) m.values.emplace_back(t.columns[c], v);
  }
  m.point_file = (std::filesystem::path(dir) / front_point_file(row)).string();
  if (!std::filesystem::is_regular_file(m.point_file))
    throw InputError("'" + m.point_file + "' is missing: only a multi-objective run writes a " +
                     "point file per front row (a single-objective run keeps best.toml)");
  return m;
}

namespace {
// `indices` without repeats (same decision vector and same objectives: a copy an optimiser kept
// twice), the first of each kept, order unchanged.
std::vector<std::size_t> distinct_genes(const Population& population,
                                        const std::vector<std::size_t>& indices) {
  std::vector<std::size_t> out;
  for (std::size_t i : indices) {
    bool seen = false;
    for (std::size_t j : out)
      seen = seen || (population[j].x == population[i].x &&
                      population[j].eval.objectives == population[i].eval.objectives);
    if (!seen) out.push_back(i);
  }
  return out;
}
}  // namespace

std::vector<std::size_t> nondominated_feasible(const Problem& problem,
                                               const Population& population) {
  const auto info = problem.objectives();
  std::vector<std::size_t> feasible;
  std::vector<Vector> f;
  for (std::size_t i = 0; i < population.size(); ++i)
    if (population[i].eval.feasible && population[i].eval.objectives.size() == info.size()) {
      feasible.push_back(i);
      f.push_back(minimised(population[i].eval, info));
    }
  if (f.empty()) return {};
  // core/pareto's first front is ascending in `f`'s order, i.e. in population order.
  std::vector<std::size_t> out;
  const std::vector<Front> fronts = non_dominated_sort(f);
  for (std::size_t j : fronts.front()) out.push_back(feasible[j]);
  return distinct_genes(population, out);
}

std::vector<std::size_t> front_order(const Problem& problem, const Population& population) {
  const auto info = problem.objectives();
  auto first = [&](std::size_t i) { return minimised(population[i].eval, info).at(0); };
  std::vector<std::size_t> order;
  if (info.size() > 1) {
    order = nondominated_feasible(problem, population);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return first(a) < first(b); });
    return order;
  }
  order.resize(population.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  order = distinct_genes(population, order);
  auto usable = [&](std::size_t i) {
    return population[i].eval.feasible && !population[i].eval.objectives.empty() &&
           !std::isnan(population[i].eval.objectives[0]);
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const bool fa = usable(a), fb = usable(b);
    if (fa != fb) return fa;
    if (fa) return first(a) < first(b);
    return population[a].eval.violation < population[b].eval.violation;
  });
  return order;
}

// ---- history -------------------------------------------------------------------------------

HistoryRow history_row(const Problem& problem, const Population& population, std::size_t generation,
                       std::size_t evaluations, double elapsed_s) {
  const auto info = problem.objectives();
  HistoryRow row;
  row.generation = generation;
  row.evaluations = evaluations;
  row.elapsed_s = elapsed_s;
  Vector values;
  for (auto& ind : population)
    if (ind.eval.feasible && !ind.eval.objectives.empty() && !std::isnan(ind.eval.objectives[0]))
      values.push_back(ind.eval.objectives[0]);
  row.feasible_count = values.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (values.empty()) {
    row.best = row.median = nan;
    return row;
  }
  std::sort(values.begin(), values.end());
  row.best = info.at(0).sense == Sense::minimise ? values.front() : values.back();
  const std::size_t h = values.size() / 2;
  row.median = values.size() % 2 ? values[h] : 0.5 * (values[h - 1] + values[h]);
  return row;
}

std::string history_csv(const Problem& problem, const std::vector<HistoryRow>& rows) {
  const ObjectiveInfo o = problem.objectives().at(0);
  const std::string unit = o.unit.empty() ? "1" : o.unit;
  CsvTable t;
  t.comments.push_back("gaitlab run history: problem " + problem.name() +
                       ", one row per generation (0 = initial population)");
  t.comments.push_back(objectives_comment(problem));
  t.comments.push_back("evaluations: total single evaluations so far");
  t.comments.push_back("best: objective " + o.name + " [" + unit + "], best (" +
                       (o.sense == Sense::minimise ? "minimum" : "maximum") +
                       ") over feasible individuals; nan when none is feasible");
  t.comments.push_back("median: objective " + o.name + " [" + unit +
                       "], median over feasible individuals; nan when none is feasible");
  t.comments.push_back("feasible_count: feasible individuals in the generation");
  t.comments.push_back(
      "elapsed_s: wall time since the run began, summed over resumed sessions [s]");
  t.columns = history_columns();
  for (auto& r : rows) t.rows.push_back(history_cells(r));
  return t.to_string();
}

std::vector<HistoryRow> read_history_csv(const std::string& path) {
  const CsvTable t = parse_csv(read_file_bytes(path), path);
  if (t.columns != history_columns())
    throw InputError("'" + path + "' is not a run history: columns " + join(t.columns));
  std::vector<HistoryRow> rows;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string where = "'" + path + "' row " + std::to_string(r + 1);
    const auto& c = t.rows[r];
    HistoryRow h;
    h.generation = parse_size(c[0], where);
    h.evaluations = parse_size(c[1], where);
    h.best = parse_double(c[2], where);
    h.median = parse_double(c[3], where);
    h.feasible_count = parse_size(c[4], where);
    h.elapsed_s = parse_double(c[5], where);
    if (!std::isfinite(h.elapsed_s) || h.elapsed_s < 0)
      throw InputError(where + ": elapsed_s must be finite and >= 0, got '" + c[5] + "'");
    if (std::isinf(h.best) || std::isinf(h.median))
      throw InputError(where + ": best and median must be finite or nan");
    rows.push_back(h);
  }
  return rows;
}

std::map<std::string, std::string> history_checksums(const std::vector<HistoryRow>& rows) {
  const auto columns = history_columns();
  std::vector<std::string> text(columns.size());
  for (auto& r : rows) {
    const auto cells = history_cells(r);
    for (std::size_t i = 0; i < cells.size(); ++i) text[i] += cells[i] + "\n";
  }
  std::map<std::string, std::string> out;
  for (std::size_t i = 0; i < columns.size(); ++i) out[columns[i]] = content_hash(text[i]);
  return out;
}

HistoryFile::HistoryFile(const Problem& problem)
    : text_(history_csv(problem, {})), hashes_(history_columns().size(), kFnvBasis) {}

void HistoryFile::add(const HistoryRow& row) {
  const auto cells = history_cells(row);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) text_ += ',';
    text_ += cells[i];
    hashes_[i] = fnv1a(fnv1a(hashes_[i], cells[i]), "\n");
  }
  text_ += '\n';
}

std::map<std::string, std::string> HistoryFile::checksums() const {
  const auto columns = history_columns();
  std::map<std::string, std::string> out;
  for (std::size_t i = 0; i < columns.size(); ++i) out[columns[i]] = hash_text(hashes_[i]);
  return out;
}

// ---- state ---------------------------------------------------------------------------------

std::string state_toml(const CheckpointState& s) {
  if (s.generation > static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max()) ||
      s.evaluations > static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max()))
    throw std::logic_error("checkpoint counts exceed TOML's integer range");
  toml::table t;
  t.insert("generation", static_cast<std::int64_t>(s.generation));
  t.insert("evaluations", static_cast<std::int64_t>(s.evaluations));
  t.insert("seed", std::to_string(s.seed));  // a string: TOML integers are signed 64-bit
  t.insert("optimiser", s.optimiser);
  t.insert("problem", s.problem);
  t.insert("population_hash", s.population_hash);
  t.insert("elapsed_s", s.elapsed_s);
  t.insert("rng_state", s.rng_state);
  t.insert("config_text", s.config_text);
  toml::table history, population, checksums;
  for (auto& [column, hash] : s.history) history.insert(column, hash);
  t.insert("history", history);
  for (auto& [column, hash] : s.population_columns) population.insert(column, hash);
  t.insert("population_columns", population);
  for (auto& [key, value] : state_fields(s)) checksums.insert(key, field_checksum(key, value));
  t.insert("checksums", checksums);
  std::ostringstream out;
  out << "# gaitlab checkpoint state: the generation in population.csv (matched by\n"
         "# population_hash), the RNG state after it, the run's configuration, checksums of\n"
         "# history.csv's columns up to the generation, and a checksum of every field.\n"
      // Escaped basic strings only: toml++ 3.3's default formatter writes literal strings
      // without checking them for ''' (config text holding one would not parse back).
      << toml::toml_formatter(t, toml::format_flags::none) << "\n";
  return out.str();
}

CheckpointState parse_state_toml(const std::string& text, const std::string& what) {
  if (const auto why = toml_unsafe_text(text); !why.empty())
    throw InputError("'" + what + "' is not valid TOML: " + why);
  toml::table t;
  try {
    t = toml::parse(text, what);
  } catch (const toml::parse_error& e) {
    throw InputError("'" + what + "' is not valid TOML: " + std::string(e.description()) +
                     " (line " + std::to_string(e.source().begin.line) + ")");
  }
  auto integer = [&](const char* key) {
    // An integer node only: toml++ casts a float past int64 to int64 unchecked (UB, found by
    // checkpoint_fuzz: generation = 1e25).
    auto v = t[key].value_exact<std::int64_t>();
    if (!v || *v < 0)
      throw InputError("'" + what + "': '" + key + "' is missing or not a non-negative integer");
    return static_cast<std::size_t>(*v);
  };
  auto string = [&](const char* key) {
    auto v = t[key].value<std::string>();
    if (!v) throw InputError("'" + what + "': '" + key + "' is missing or not a string");
    return *v;
  };
  CheckpointState s;
  s.generation = integer("generation");
  s.evaluations = integer("evaluations");
  const std::string seed = string("seed");
  auto [ptr, ec] = std::from_chars(seed.data(), seed.data() + seed.size(), s.seed);
  if (seed.empty() || ec != std::errc() || ptr != seed.data() + seed.size())
    throw InputError("'" + what + "': seed '" + seed + "' is not an unsigned integer");
  s.optimiser = string("optimiser");
  s.problem = string("problem");
  s.population_hash = string("population_hash");
  auto el = t["elapsed_s"].value<double>();
  if (!el || !(*el >= 0))
    throw InputError("'" + what + "': 'elapsed_s' is missing or not a number >= 0");
  s.elapsed_s = *el;
  s.rng_state = string("rng_state");
  s.config_text = string("config_text");
  auto string_table = [&](const char* key, std::map<std::string, std::string>& into) {
    const toml::table* table = t[key].as_table();
    if (!table) throw InputError("'" + what + "': '" + key + "' is missing or not a table");
    for (auto& [name, value] : *table) {
      auto v = value.value<std::string>();
      if (!v)
        throw InputError("'" + what + "': '" + key + "." + std::string(name.str()) +
                         "' is not a string");
      into[std::string(name.str())] = *v;
    }
  };
  string_table("history", s.history);
  string_table("population_columns", s.population_columns);
  const toml::table* checksums = t["checksums"].as_table();
  if (!checksums)
    throw InputError("'" + what +
                     "': 'checksums' is missing (a damaged file, or one written before "
                     "checkpoints were checksummed)");
  for (auto& [key, value] : state_fields(s)) {
    auto stored = (*checksums)[key].value<std::string>();
    if (!stored)
      throw InputError("'" + what + "': 'checksums." + key + "' is missing or not a string");
    if (*stored != field_checksum(key, value))
      throw InputError("'" + what + "': '" + key +
                       "' does not match its checksum (the field was edited or damaged)");
  }
  return s;
}

// ---- small helpers -------------------------------------------------------------------------

std::string content_hash(const std::string& bytes) {
  return hash_text(fnv1a(kFnvBasis, bytes));
}

std::map<std::string, std::string> column_checksums(const CsvTable& table) {
  std::map<std::string, std::string> out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::uint64_t h = kFnvBasis;  // of the cells joined by newlines, streamed
    for (auto& row : table.rows) h = fnv1a(fnv1a(h, row[c]), "\n");
    out[table.columns[c]] = hash_text(h);
  }
  return out;
}

std::string escape_field(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%')
      out += "%25";
    else if (c == ',')
      out += "%2C";
    else if (c == '\n')
      out += "%0A";
    else if (c == '\r')
      out += "%0D";
    else if (c == ' ' && (i == 0 || i + 1 == text.size()))
      out += "%20";
    else
      out += c;
  }
  return out;
}

std::string unescape_field(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '%') {
      out += text[i];
      continue;
    }
    const std::string code = text.substr(i + 1, 2);
    if (code == "25")
      out += '%';
    else if (code == "2C")
      out += ',';
    else if (code == "0A")
      out += '\n';
    else if (code == "0D")
      out += '\r';
    else if (code == "20")
      out += ' ';
    else
      throw InputError("bad escape '%" + code + "' in field '" + text + "'");
    i += 2;
  }
  return out;
}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read '" + path + "': no such file or not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("failed reading '" + path + "'");
  return ss.str();
}

}  // namespace gaitlab
