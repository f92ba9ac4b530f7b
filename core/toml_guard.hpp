#pragma once
// A check run on TOML text before toml++ parses it. toml++ 3.3.0 (Debian 12's) has undefined
// behaviour on some non-ASCII input: its Unicode whitespace test reaches __builtin_unreachable
// for code points such as U+00A7 or U+00E9 (upstream issues #190 and #295, fixed after 3.3). It
// runs that test on characters outside strings and comments, and on the first character after a
// backslash in a multi-line basic string. TOML allows non-ASCII characters only inside strings
// and comments, so rejecting them elsewhere changes no valid file's meaning; the second case is
// valid TOML but so rare that it is rejected too. Found by tests/fuzz/params_fuzz.
#include <string>
#include <string_view>

namespace gaitlab {

// Empty when `text` is safe to parse, else why not, naming the line ("line 3: ...").
std::string toml_unsafe_text(std::string_view text);

}  // namespace gaitlab
