// libFuzzer target for core/csv.hpp parse_csv: any text. An InputError (ragged rows, no header,
// a cell that is not a number) is the documented outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  gaitlab::CsvTable t;
  try {
    t = gaitlab::parse_csv(text, "fuzz.csv");
  } catch (const gaitlab::InputError&) {
    return 0;
  }
  FUZZ_CHECK(!t.columns.empty(), "a parsed table has a header");
  for (auto& row : t.rows) FUZZ_CHECK(row.size() == t.columns.size(), "rows are not ragged");
  // The accessors readers use on every file.
  (void)t.comment_value("objectives");
  for (auto& c : t.columns) FUZZ_CHECK(t.has_column(c), "has_column finds a header cell");
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      try {
        (void)t.number(r, c);
      } catch (const gaitlab::InputError&) {
      }
    }
  (void)t.to_string();
  return 0;
}
