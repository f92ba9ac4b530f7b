// libFuzzer target for the name grammar (core/names.hpp) that Python problems' names, objective
// and variable names and units, and experiment variants pass at the edge: whatever it accepts
// must survive every place gaitlab writes a name. A name is a CSV column that reads back as
// itself (with a unit in a comment line beside it), a TOML key, and a folder name that
// stays inside its parent; a check that accepts a duplicate or throws anything but an InputError
// is a finding.
#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/names.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  using namespace gaitlab;
  // "NAME\nUNIT": a name and a unit.
  const std::string text(reinterpret_cast<const char*>(bytes), size);
  const std::size_t nl = text.find('\n');
  const std::string name = text.substr(0, nl);
  const std::string unit = nl == std::string::npos ? "m" : text.substr(nl + 1);
  bool name_ok = true, unit_ok = true;
  try {
    check_name(name, "objective");
  } catch (const InputError&) {
    name_ok = false;
  }
  try {
    check_unit(unit, "objective");
  } catch (const InputError&) {
    unit_ok = false;
  }
  FUZZ_CHECK(name_ok == is_valid_name(name), "check_name and is_valid_name agree");
  if (!name_ok) return 0;
  try {
    check_names({name, name}, "objective");
    FUZZ_CHECK(false, "a name given twice is accepted");
  } catch (const InputError&) {
  }
  FUZZ_CHECK(name != "." && name != ".." && name.find('/') == std::string::npos,
             "a name is a folder name inside its parent");
  // As an objective, beside the columns the run files add: never one of them twice.
  try {
    check_objective_names({name}, "objective");
  } catch (const InputError&) {
    return 0;
  }
  CsvTable t;
  t.comments.push_back("objectives: " + name + ":min");
  if (unit_ok) t.comments.push_back("units: " + name + " " + unit);
  t.columns = {"generation", "individual", "x.a", name, "m.b", "feasible", "violation", "reason"};
  t.rows = {{"0", "0", "0.5", "1.5", "2", "1", "0", ""}};
  const CsvTable back = parse_csv(t.to_string(), "fuzz.csv");
  FUZZ_CHECK(back.columns == t.columns, "a name reads back as its CSV column");
  FUZZ_CHECK(back.comments == t.comments, "a unit reads back from its comment line");
  // As state.toml and the point files write keys: through toml++, which quotes a key that is
  // not bare ('.' and '+' are not).
  toml::table written;
  written.insert(name, 1);
  std::ostringstream out;
  out << toml::toml_formatter(written);
  toml::table parsed;
  try {
    parsed = toml::parse(out.str());
  } catch (const toml::parse_error&) {
    FUZZ_CHECK(false, "a name written as a TOML key parses");
  }
  FUZZ_CHECK(parsed.size() == 1 && parsed.contains(name), "a name reads back as its TOML key");
  return 0;
}
