#pragma once
// CSV in and out. Every gaitlab CSV starts with '#' comment lines (what the file is, units, and
// for front files an "# objectives: name:min,name:max" line naming the objective columns and their
// sense), then one header row, then data rows. Fields never contain commas.
#include <cstddef>
#include <string>
#include <vector>

namespace gaitlab {

struct CsvTable {
  std::vector<std::string> comments;  // without the leading "# "
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  // Index of a column; throws InputError naming the file's columns when absent.
  std::size_t column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  // Value parsed as a finite double; throws InputError naming row and column otherwise.
  double number(std::size_t row, std::size_t col) const;
  // Value of a "# key: value" comment line, or empty when absent.
  std::string comment_value(const std::string& key) const;
  std::string to_string() const;
};

// Reads a CSV file; a missing file, ragged rows or an empty header is an InputError naming it.
CsvTable read_csv(const std::string& path);
// The same rules on text already in memory; `what` names it in errors.
CsvTable parse_csv(const std::string& text, const std::string& what);
// Writes to a temporary file beside `path` (PATH.tmp.<pid>.<n>, unique to this writer) and renames
// it over, so a crash at any instant leaves either the old file or the new one, never half of one;
// the temporary is removed on every error. InputError naming `path` when it is a folder or cannot
// be written. (It replaces an existing file: callers decide whether that is allowed.)
void write_file_atomic(const std::string& path, const std::string& content);
void write_csv(const std::string& path, const CsvTable& table);
// Shortest text that reads back to the same double (round-trip exact, so files are bit-faithful).
std::string format_double(double v);

}  // namespace gaitlab
