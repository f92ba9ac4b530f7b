#pragma once
// table.md without its "Produced by" line (wall time, threads or ranks, resumed jobs): what two
// tables of the same options must share byte for byte however they were run.
#include <sstream>
#include <string>

namespace gaitlab::testing {

inline std::string table_md_body(const std::string& md) {
  std::istringstream in(md);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("Produced by", 0) != 0) out += line + "\n";
  return out;
}

}  // namespace gaitlab::testing
