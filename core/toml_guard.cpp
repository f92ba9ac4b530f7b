#include "core/toml_guard.hpp"

namespace gaitlab {

namespace {
bool ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}
bool non_ascii(char c) {
  return static_cast<unsigned char>(c) >= 0x80;
}
// Ends a bare value token (a number, date, boolean): toml++ scans a value up to one of these,
// testing each character on the way, quotes included (as in `0"` or `0*="`).
bool value_terminator(char c) {
  return ascii_space(c) || c == ',' || c == ']' || c == '}' || c == '#';
}
}  // namespace

std::string toml_unsafe_text(std::string_view text) {
  std::size_t line = 1;
  auto at = [&](const char* what) { return "line " + std::to_string(line) + ": " + what; };
  auto starts = [&](std::size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  std::size_t i = 0;
  const std::size_t n = text.size();
  char prev = '\n';           // the character before text[i], outside strings and comments
  bool expect_value = false;  // after '=' or inside a value's brackets
  bool in_value = false;      // inside a bare value token
  int depth = 0;              // brackets opened in a value
  while (i < n) {
    const char c = text[i];
    if (in_value && value_terminator(c)) in_value = false;
    const bool opens = !in_value && (ascii_space(prev) || prev == '=' || prev == '[' ||
                                     prev == '{' || prev == ',' || prev == '.');
    prev = c;
    if (!in_value && (c == '"' || c == '\'')) {
      // handled below when it opens a string; otherwise a quote starts or continues a token
    } else if (!in_value && expect_value && !value_terminator(c) && c != '=' && c != '[' &&
               c != '{') {
      in_value = true;
    }
    if (!in_value) {
      if (c == '=') expect_value = true;
      if ((c == '[' || c == '{') && expect_value) ++depth;
      if ((c == ']' || c == '}') && depth > 0) --depth;
      if (c == '\n' && depth == 0) expect_value = false;
    }
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {  // comment: anything up to the end of the line
      while (i < n && text[i] != '\n') ++i;
    } else if (opens && (starts(i, "\"\"\"") || starts(i, "'''"))) {  // multi-line string
      const char q = c;
      const std::string_view close = q == '"' ? "\"\"\"" : "'''";
      i += 3;
      while (i < n && !starts(i, close)) {
        if (text[i] == '\n') ++line;
        if (q == '"' && text[i] == '\\') {
          ++i;
          // A line-ending backslash skips whitespace; toml++ tests the first other character.
          std::size_t j = i;
          while (j < n && ascii_space(text[j])) {
            if (text[j] == '\n') ++line;
            ++j;
          }
          if (j < n && non_ascii(text[j]))
            return at("a non-ASCII character after a backslash in a multi-line string");
          if (j == i) ++j;  // an ordinary escape: skip the escaped character
          i = j;
          continue;
        }
        ++i;
      }
      i += 3;
      while (i < n && text[i] == q) ++i;            // up to two quotes may end the content
    } else if (opens && (c == '"' || c == '\'')) {  // single-line string
      ++i;
      while (i < n && text[i] != c && text[i] != '\n')
        i += (c == '"' && text[i] == '\\' && i + 1 < n && text[i + 1] != '\n') ? 2 : 1;
      if (i < n && text[i] == c) ++i;
    } else if (non_ascii(c)) {
      return at("a non-ASCII character outside a string or comment");
    } else {
      ++i;
    }
  }
  return {};
}

}  // namespace gaitlab
