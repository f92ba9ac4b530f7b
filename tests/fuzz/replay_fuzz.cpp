// libFuzzer target for the replay page's text inputs (robots/steve/replay_page.hpp): a walk's
// label, gait name, stop reason, and a field's name and unit, from a parameter file or a file
// name, any bytes. The page built from them must hold exactly the tags, attributes and comments
// of the page built from plain names (an HTML tokenizer's view, tests/fuzz/html_tokens.hpp), and
// its data block must give the texts back (invalid UTF-8 as U+FFFD).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "html_tokens.hpp"
#include "robots/steve/replay_page.hpp"

namespace {

using gaitlab::steve::ReplayAssets;

// The page's own template with stand-in libraries: the libraries are not input, and a small
// page keeps the fuzzer fast (the real three.js is checked in tests/tools/test_replay_browser.py).
const ReplayAssets& assets() {
  static const ReplayAssets a = [] {
    ReplayAssets r = gaitlab::steve::load_replay_assets();
    r.three_js = "var THREE = {}; /* if (a</b) */";
    r.orbit_controls = "THREE.OrbitControls = function () {};";
    return r;
  }();
  return a;
}

nlohmann::ordered_json data_of(const std::vector<std::string>& texts) {
  nlohmann::ordered_json fields = nlohmann::ordered_json::array();
  fields.push_back({{"name", texts[3]}, {"value", 1.5}, {"unit", texts[4]}});
  nlohmann::ordered_json walk{{"label", texts[0]},
                              {"gait", texts[1]},
                              {"reason", texts[2]},
                              {"fields", fields},
                              {"steps", 0}};
  nlohmann::ordered_json data;
  data["format"] = "gaitlab-replay 1";
  data["walks"] = nlohmann::ordered_json::array({walk});
  return data;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  using namespace gaitlab;
  // Five texts, separated by NUL bytes (missing ones empty).
  std::vector<std::string> texts(5);
  std::size_t k = 0;
  for (std::size_t i = 0; i < size; ++i) {
    if (bytes[i] == 0) {
      if (++k == texts.size()) break;
      continue;
    }
    texts[k] += static_cast<char>(bytes[i]);
  }
  static const std::vector<fuzz::HtmlToken> plain = [] {
    return fuzz::html_tokens(steve::replay_page(assets(), data_of({"a", "b", "c", "d", "e"})));
  }();
  const auto data = data_of(texts);
  const std::string page = steve::replay_page(assets(), data);
  FUZZ_CHECK(fuzz::html_tokens(page) == plain, "text from a name changed the page's tags");
  const auto back = nlohmann::ordered_json::parse(steve::replay_data_json(page));
  const auto expected = nlohmann::ordered_json::parse(
      data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  FUZZ_CHECK(back == expected, "the data block does not give the texts back");
  return 0;
}
