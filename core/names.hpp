#pragma once
// The grammar of the names gaitlab writes into file headers, TOML keys and folder names:
// objective, variable, metric and problem names. A name is 1 to 64 characters from
// [A-Za-z0-9_.+-], the first a letter or '_' (so it can be a CSV column, a TOML key (quoted by
// toml++ when it holds '.' or '+') and a folder name other than "." and "..", and never a
// number); a unit is 1 to 32 printable ASCII characters without ',' or
// '#'. Checked where names enter (a Python problem, a space file), so every file written reads
// back.
#include <set>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace gaitlab {

inline bool is_valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  const auto letter = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  };
  if (!letter(name[0])) return false;
  for (char c : name)
    if (!letter(c) && !(c >= '0' && c <= '9') && c != '.' && c != '+' && c != '-') return false;
  return true;
}

// InputError "<what> 'NAME': ..." for a name outside the grammar.
inline void check_name(const std::string& name, const std::string& what) {
  if (!is_valid_name(name))
    throw InputError(what + " '" + name +
                     "' is not a name: 1 to 64 of A-Z a-z 0-9 _ . + -, starting with a letter or "
                     "_ (it becomes a CSV column and a TOML key)");
}

// Every name checked, and each only once.
inline void check_names(const std::vector<std::string>& names, const std::string& what) {
  std::set<std::string> seen;
  for (const std::string& n : names) {
    check_name(n, what);
    if (!seen.insert(n).second) throw InputError(what + " '" + n + "' is given twice");
  }
}

// Objective names, which stand bare beside the columns the run files add (population.csv,
// front.csv: driver/run_files.cpp) and beside the genes' and metrics' prefixed ones: checked as
// names, and none may be one of those columns or carry those prefixes.
inline void check_objective_names(const std::vector<std::string>& names, const std::string& what) {
  check_names(names, what);
  for (const std::string& n : names) {
    for (const char* taken : {"generation", "individual", "feasible", "violation", "reason"})
      if (n == taken)
        throw InputError(what + " '" + n +
                         "' is a column the run files hold already (generation, individual, "
                         "feasible, violation, reason); give it another name");
    if (n.rfind("x.", 0) == 0 || n.rfind("m.", 0) == 0)
      throw InputError(what + " '" + n +
                       "' starts like a gene ('x.') or metric ('m.') column; give it another name");
  }
}

inline void check_unit(const std::string& unit, const std::string& what) {
  bool ok = !unit.empty() && unit.size() <= 32;
  for (char c : unit) ok = ok && c >= 0x20 && c < 0x7f && c != ',' && c != '#';
  if (!ok)
    throw InputError(what + " unit '" + unit +
                     "' must be 1 to 32 printable ASCII characters without ',' or '#'");
}

}  // namespace gaitlab
