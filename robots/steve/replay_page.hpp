#pragma once
// The replay page's assembly: the template (robots/steve/replay_page.html), Debian's three.js
// and the walks' data JSON into one HTML file. Everything from a file or a name reaches the page
// here and only here, as the data block's JSON (json_for_script: no '<', '>' or '&' outside a
// JSON escape, so no HTML tokenizer state can be left from inside it); the page's own script
// shows that text with textContent only. A Content-Security-Policy with a per-page nonce allows
// the page's own scripts and nothing inline besides. tests/fuzz/replay_fuzz.cpp checks the
// assembled page with an HTML tokenizer for anything injected.
#include <nlohmann/json.hpp>
#include <string>

namespace gaitlab::steve {

struct ReplayAssets {
  std::string page;            // robots/steve/replay_page.html: the page, with its markers
  std::string three_js;        // three.min.js
  std::string orbit_controls;  // examples/js/controls/OrbitControls.js
};
// The page template from the sources and Debian's libjs-three from `three_dir` (its
// /usr/share/javascript/three layout). A missing or unreadable file is a std::runtime_error
// naming it (and, for three.js, the package): an installation fault, not the user's input.
ReplayAssets load_replay_assets(const std::string& three_dir = "/usr/share/javascript/three");

// The id of the page's data element.
inline constexpr const char* kReplayDataId = "gaitlab-replay-data";

// JSON text for a <script type="application/json"> element that no HTML parser state can leave:
// '<', '>' and '&' become \u003c, \u003e and \u0026 (the same to JSON.parse; they only occur
// inside strings), so no "</script", "<!--" or "]]>" is left for the tokenizer to find.
std::string json_for_script(const std::string& json);

// The page: the template with three.js inlined at its "<!-- THREE -->" line and `data` at its
// "<!-- DATA -->" line, the CSP nonce derived from the data. Text that is not valid UTF-8 is
// shown with U+FFFD in its place. Same inputs, same bytes. std::runtime_error for a template
// without its markers or library text that could leave its <script> element.
std::string replay_page(const ReplayAssets& assets, const nlohmann::ordered_json& data);

// For readers of a page (tests): the data block's JSON text.
std::string replay_data_json(const std::string& html);

}  // namespace gaitlab::steve
