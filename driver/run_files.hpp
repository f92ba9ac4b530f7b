#pragma once
// The files of an optimisation run (written by driver/run.cpp), their writers and readers:
//   checkpoint/population.csv  the last complete generation, every double round-trip exact
//   checkpoint/state.toml      generation, evaluations, RNG state, population hash, config,
//                              history checksums, and a checksum of every one of its fields
//   history.csv                one row per generation
//   front.csv                  the final non-dominated feasible set
// Writers return the file's text; the driver writes it atomically. Readers throw InputError
// naming the file and the problem; reading back what a writer wrote gives bit-identical doubles.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/csv.hpp"
#include "core/problem.hpp"

namespace gaitlab {

// ---- population / front CSV ----------------------------------------------------------------
// Every column name appears once: genes are "x.<variable name>", objectives their plain names
// (listed with their senses in the "# objectives:" comment), metrics "m.<metric name>". So a
// gait's gene `speed` (commanded) and objective `speed` (achieved), or a fitness objective and
// the fitness metric, never share a name. Readers pick objectives from "# objectives:".
inline constexpr const char* gene_prefix = "x.";
inline constexpr const char* metric_prefix = "m.";
inline std::string gene_column(const std::string& variable) {
  return gene_prefix + variable;
}
inline std::string metric_column(const std::string& metric) {
  return metric_prefix + metric;
}

// Columns of checkpoint/population.csv: generation, individual, one per gene (variable_names),
// one per objective, one per metric (metric_names), feasible (1/0), violation, reason.
std::vector<std::string> population_columns(const Problem& problem);
std::string population_csv(const Problem& problem, const Population& population,
                           std::size_t generation);
// The same as a table: population_csv is its to_string(), and column_checksums of it equal those
// of the parsed text (the driver hashes the cells it wrote instead of parsing them back).
CsvTable population_table(const Problem& problem, const Population& population,
                          std::size_t generation);
// Parses population CSV text; `what` names the source in error messages. The header must equal
// population_columns(problem) and every row's generation must be the same; returns it in
// `generation`.
Population parse_population_csv(const Problem& problem, const std::string& text,
                                const std::string& what, std::size_t& generation);
Population read_population_csv(const Problem& problem, const std::string& path,
                               std::size_t& generation);

// Columns of front.csv: individual, genes, objectives, metrics, then "fitness" (a copy of the
// first objective) unless a metric or objective already has that name, feasible, violation,
// reason.
std::vector<std::string> front_columns(const Problem& problem);
// Rows in the order given by `order` (indices into population).
std::string front_csv(const Problem& problem, const Population& population,
                      const std::vector<std::size_t>& order);
// Reads a front written by front_csv back into individuals (the added fitness column is
// checked to equal the first objective and dropped).
Population read_front_csv(const Problem& problem, const std::string& path);

// "front/007.toml": a run folder's point file of front.csv's row `row` (row 0 = its first data
// row), written by a multi-objective run of a problem with point files (driver/optimise_job).
std::string front_point_file(std::size_t row);
// One row of DIR's front, to replay it: front.csv's numeric cells by column, in file order, and
// the row's point file (DIR/front_point_file(row)). InputError naming the file when DIR/front.csv
// is missing or damaged, has no row `row` (saying how many it has), or the point file is absent
// (a single-objective run keeps only best.toml).
struct FrontMember {
  std::size_t row = 0, rows = 0;  // the row, and how many front.csv holds
  std::string point_file;         // path of its point file
  std::vector<std::pair<std::string, double>> values;
};
FrontMember read_front_member(const std::string& dir, std::size_t row);

// The indices front.csv holds, each point once (a repeated decision vector with the same
// objectives is dropped, the first in population order kept):
// multi-objective, the non-dominated feasible individuals sorted by the first objective (best
// first, ties in population order); single-objective, the whole population, feasible ones best
// first then infeasible ones by increasing violation.
std::vector<std::size_t> front_order(const Problem& problem, const Population& population);

// Indices (in population order) of feasible individuals that no other feasible individual
// dominates (core/pareto's first front on the minimised objectives), each point once: a copy an
// optimiser kept twice (same decision vector, same objectives) counts once, the first kept.
std::vector<std::size_t> nondominated_feasible(const Problem& problem,
                                               const Population& population);

// ---- history.csv ---------------------------------------------------------------------------
struct HistoryRow {
  std::size_t generation = 0;
  std::size_t evaluations = 0;  // total so far
  double best = 0.0;            // first objective, best in its sense over feasible; NaN if none
  double median = 0.0;          // first objective, median over feasible; NaN if none
  std::size_t feasible_count = 0;
  double elapsed_s = 0.0;  // wall time since the run began, over all sessions [s]
};
HistoryRow history_row(const Problem& problem, const Population& population, std::size_t generation,
                       std::size_t evaluations, double elapsed_s);
std::string history_csv(const Problem& problem, const std::vector<HistoryRow>& rows);
// Reads history.csv; elapsed_s must be finite and >= 0, best and median finite or nan.
std::vector<HistoryRow> read_history_csv(const std::string& path);
// content_hash of each history.csv column over `rows` (as history_csv writes them), by column
// name: state.toml keeps them so an edited history value is found and named on resume.
std::map<std::string, std::string> history_checksums(const std::vector<HistoryRow>& rows);
// history.csv built a row at a time, so a run's checkpoint formats and hashes only its new row:
// after add() of rows r, text() == history_csv(problem, r) and checksums() ==
// history_checksums(r).
class HistoryFile {
 public:
  explicit HistoryFile(const Problem& problem);
  void add(const HistoryRow& row);
  const std::string& text() const { return text_; }
  std::map<std::string, std::string> checksums() const;

 private:
  std::string text_;
  std::vector<std::uint64_t> hashes_;  // running FNV-1a state of each column's cells
};

// ---- checkpoint/state.toml -----------------------------------------------------------------
struct CheckpointState {
  std::size_t generation = 0;
  std::size_t evaluations = 0;
  std::uint64_t seed = 0;
  std::string optimiser;        // Optimiser::name()
  std::string problem;          // Problem::name()
  std::string rng_state;        // Rng::state()
  std::string population_hash;  // content_hash of checkpoint/population.csv
  double elapsed_s = 0.0;       // wall time of all sessions up to this checkpoint [s]
  std::string config_text;      // the run's configuration (TOML text), compared on resume
  // history_checksums() of history.csv's rows of generations 0..generation.
  std::map<std::string, std::string> history;
  // column_checksums() of population.csv: names the column of an edited population file.
  std::map<std::string, std::string> population_columns;
};
// The text also holds [checksums]: content_hash of every field above (name and canonical text),
// so an edit of any field by hand is caught. Not cryptographic: it finds edits and damage.
std::string state_toml(const CheckpointState& state);
// `what` names the source in error messages; a missing key, a wrong type or a field that does
// not match its checksum is an InputError naming the key.
CheckpointState parse_state_toml(const std::string& text, const std::string& what);

// 64-bit FNV-1a of the bytes, as 16 lowercase hex digits: detects a population file that does
// not belong to its state file (not a cryptographic check).
std::string content_hash(const std::string& bytes);
// content_hash of each column of a CSV text (cells joined by newlines), by its header name.
std::map<std::string, std::string> column_checksums(const CsvTable& table);

// Reversible escaping of a free-text field (e.g. an infeasibility reason) so it never holds a
// comma, newline or edge space: '%' -> %25, ',' -> %2C, '\n' -> %0A, '\r' -> %0D, edge ' ' -> %20.
std::string escape_field(const std::string& text);
std::string unescape_field(const std::string& text);

// Whole file as bytes; InputError naming it when unreadable.
std::string read_file_bytes(const std::string& path);

}  // namespace gaitlab
