// libFuzzer target for the walk params TOML reader in robots/steve/walk.hpp (parse_walk_params),
// over a preset-like base as cmd_walk and optimise_job pass it. An InputError is the documented
// outcome; a parsed set must be valid and must read back from its own to_toml text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "fuzz_check.hpp"
#include "robots/steve/walk.hpp"

namespace {
gaitlab::steve::WalkParams base_params() {
  gaitlab::steve::WalkParams p;
  p.swing_duration.fill(90);
  for (int i = 0; i < gaitlab::steve::kLegCount; ++i) {
    p.swing_start[i] = 45.0 * i;
    p.start[i] = {0.2 * std::cos(i), 0.2 * std::sin(i)};
  }
  return p;
}
bool close(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(1.0, std::max(std::abs(a), std::abs(b)));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab::steve;
  static const WalkParams base = base_params();
  const std::string text(reinterpret_cast<const char*>(data), size);
  WalkParams p;
  try {
    p = parse_walk_params(text, "fuzz.toml", &base);
  } catch (const gaitlab::InputError&) {
    return 0;
  }
  FUZZ_CHECK(p.problems().empty(), "a parsed parameter set is valid");
  // best.toml files are written with to_toml and read back with the same parser.
  WalkParams back;
  try {
    back = parse_walk_params(to_toml(p), "to_toml", &base);
  } catch (const gaitlab::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    FUZZ_CHECK(false, "to_toml text of a valid parameter set reads back");
  }
  FUZZ_CHECK(back.gait == p.gait, "the name reads back");
  for (auto& n : WalkParams::names()) FUZZ_CHECK(close(back.get(n), p.get(n)), "values read back");
  return 0;
}
