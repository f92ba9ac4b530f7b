// libFuzzer target for core/param_space.hpp's space-file parser (ParamSpace::parse), with STEVE's
// gene names, legs and defaults as objectives/gait_problem.cpp passes them. An InputError is
// the documented outcome; on success the space must decode its own default and bounds.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/param_space.hpp"
#include "fuzz_check.hpp"
#include "robots/steve/walk.hpp"

namespace {
gaitlab::steve::WalkParams base_params() {
  gaitlab::steve::WalkParams p;
  p.swing_duration.fill(90);
  for (int i = 0; i < gaitlab::steve::kLegCount; ++i) p.swing_start[i] = 45.0 * i;
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  static const steve::WalkParams base = base_params();
  static const std::vector<std::string> names = steve::WalkParams::names();
  static const std::vector<std::string> legs(steve::kLegNames.begin(), steve::kLegNames.end());
  const std::string text(reinterpret_cast<const char*>(data), size);
  ParamSpace space;
  try {
    space = ParamSpace::parse(
        text, "fuzz.toml", [](const std::string& n) { return base.get(n); }, names, legs);
  } catch (const InputError&) {
    return 0;
  }
  FUZZ_CHECK(space.dimension() > 0, "a loaded space has a free gene");
  FUZZ_CHECK(space.lower().size() == space.dimension() && space.names().size() == space.dimension(),
             "bounds and names match the dimension");
  // Defaults and bounds were validated, so decoding them must succeed.
  try {
    for (const auto& x : {space.default_point(), space.lower(), space.upper()}) {
      const auto values = space.decode(x);
      FUZZ_CHECK(space.encode(values) == x, "encode inverts decode");
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    FUZZ_CHECK(false, "a validated space rejects its own default or bounds");
  }
  (void)space.describe();
  return 0;
}
