#include "core/toml_guard.hpp"

namespace gaitlab {

namespace {
bool ascii_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}
bool non_ascii(char c) {
  return static_cast<unsigned char>(c) >= 0x80;
}
// A quote opens a string only where a key or value begins. Inside a bare token (as in `0"`)
// toml++ reads on through it as part of the token, testing each character for whitespace.
bool token_start(char prev) {
  return ascii_space(prev) || prev == '=' || prev == '[' || prev == '{' || prev == ',';
}
}  // namespace

std::string toml_unsafe_text(std::string_view text) {
  std::size_t line = 1;
  auto at = [&](const char* what) { return "line " + std::to_string(line) + ": " + what; };
  auto starts = [&](std::size_t i, std::string_view s) { return text.substr(i, s.size()) == s; };
  std::size_t i = 0;
  const std::size_t n = text.size();
  char prev = '\n';  // the character before text[i], outside strings and comments
  while (i < n) {
    const char c = text[i];
    const bool opens = token_start(prev);
    prev = c;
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
