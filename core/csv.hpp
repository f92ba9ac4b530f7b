#pragma once
// CSV in and out. Every gaitlab CSV starts with '#' comment lines (what the file is, units, and
// for front files an "# objectives: name:min,name:max" line naming the objective columns and their
// sense), then one header row naming each column once, then data rows. Fields never contain
// commas. A first row of numbers is never taken for a header: it is data when the reader says
// what the columns are (CsvOptions::headerless_columns), else an InputError.
#include <cstddef>
#include <string>
#include <vector>

namespace gaitlab {

struct CsvTable {
  std::vector<std::string> comments;  // without the leading "# "
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  bool headerless = false;  // the file had no header row; columns came from CsvOptions
  bool damaged = false;     // CsvOptions::keep_rows_before_damage dropped a torn tail
  std::string source;       // the file (parse_csv's `what`), named by number()'s errors

  // Index of a column; throws InputError naming the file's columns when absent.
  std::size_t column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  // Value parsed as a finite double; throws InputError naming the file, row and column otherwise.
  double number(std::size_t row, std::size_t col) const;
  // Value of a "# key: value" comment line, or empty when absent.
  std::string comment_value(const std::string& key) const;
  std::string to_string() const;
};

struct CsvOptions {
  // Names for the columns of a file without a header row (its first row all numbers), in order;
  // that row's width must match. Empty: such a file is an InputError.
  std::vector<std::string> headerless_columns;
  // For logs appended as a run goes: keep the rows before the first damaged line (wrong number
  // of fields, or a last line without its newline: a write a kill cut short) and drop the rest,
  // instead of an InputError. `damaged` is set when anything was dropped.
  bool keep_rows_before_damage = false;
};

// Reads a CSV file; a missing file, ragged rows, an empty or numeric header or a column named
// twice is an InputError naming the file (and the column).
CsvTable read_csv(const std::string& path, const CsvOptions& options = {});
// The same rules on text already in memory; `what` names it in errors.
CsvTable parse_csv(const std::string& text, const std::string& what,
                   const CsvOptions& options = {});
// True when every cell parses as a number (nan and inf included): a data row, never a header.
bool numeric_row(const std::vector<std::string>& cells);
// Whole-cell parses, false on anything else: a double (nan and inf accepted) and a count.
bool parse_number(const std::string& cell, double& value);
bool parse_count(const std::string& cell, std::size_t& value);
// Writes to a temporary file beside `path` (PATH.tmp.<pid>.<n>, unique to this writer) and renames
// it over, so a crash at any instant leaves either the old file or the new one, never half of one;
// the temporary is removed on every error. InputError naming `path` when it is a folder or cannot
// be written. (It replaces an existing file: callers decide whether that is allowed.)
void write_file_atomic(const std::string& path, const std::string& content);
void write_csv(const std::string& path, const CsvTable& table);
// Shortest text that reads back to the same double (round-trip exact, so files are bit-faithful).
std::string format_double(double v);

}  // namespace gaitlab
