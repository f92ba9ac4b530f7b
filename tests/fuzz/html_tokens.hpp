#pragma once
// A small HTML tokenizer for the replay fuzz target: the tags and comments an HTML5 parser would
// see, following the states that decide where an element ends (data, tag, comment, bogus
// comment, and a <script>'s data with its escaped and double-escaped states; <style>, <title>
// and <textarea> as raw text). Not a full parser: enough to tell whether text put into a page
// created, removed or moved a tag or an attribute.
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

namespace gaitlab::fuzz {

struct HtmlToken {
  std::string kind;                     // "start", "end", "comment"
  std::string name;                     // tag name, lower case
  std::vector<std::string> attributes;  // names, in order
  bool operator==(const HtmlToken&) const = default;
};

namespace detail {
inline bool alpha(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}
inline bool space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\f' || c == '\r';
}
inline bool starts_ci(const std::string& s, std::size_t at, const std::string& word) {
  if (at + word.size() > s.size()) return false;
  for (std::size_t i = 0; i < word.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[at + i])) != word[i]) return false;
  return true;
}
// "</name" or "<name" followed by a delimiter at `at`.
inline bool tag_at(const std::string& s, std::size_t at, const std::string& prefix_and_name) {
  if (!starts_ci(s, at, prefix_and_name)) return false;
  const std::size_t after = at + prefix_and_name.size();
  return after < s.size() && (space(s[after]) || s[after] == '/' || s[after] == '>');
}
}  // namespace detail

// Where the raw-text or script element that starts at `from` ends (the '<' of its end tag), or
// s.size() when it never does.
inline std::size_t raw_text_end(const std::string& s, std::size_t from, const std::string& name) {
  using namespace detail;
  if (name != "script") {
    for (std::size_t i = from; i < s.size(); ++i)
      if (s[i] == '<' && tag_at(s, i, "</" + name)) return i;
    return s.size();
  }
  enum { data, escaped, double_escaped } state = data;
  for (std::size_t i = from; i < s.size(); ++i) {
    if (state == data) {
      if (s.compare(i, 4, "<!--") == 0)
        state = escaped, i += 3;
      else if (s[i] == '<' && tag_at(s, i, "</script"))
        return i;
    } else if (state == escaped) {
      if (s.compare(i, 3, "-->") == 0)
        state = data, i += 2;
      else if (s[i] == '<' && tag_at(s, i, "</script"))
        return i;
      else if (s[i] == '<' && tag_at(s, i, "<script"))
        state = double_escaped, i += 6;
    } else {
      if (s.compare(i, 3, "-->") == 0)
        state = data, i += 2;
      else if (s[i] == '<' && tag_at(s, i, "</script"))
        state = escaped, i += 7;
    }
  }
  return s.size();
}

inline std::vector<HtmlToken> html_tokens(const std::string& s) {
  using namespace detail;
  std::vector<HtmlToken> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] != '<') {
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      const std::size_t end = s.find("-->", i + 4);
      out.push_back({"comment", "", {}});
      i = end == std::string::npos ? s.size() : end + 3;
      continue;
    }
    if (i + 1 < s.size() && (s[i + 1] == '!' || s[i + 1] == '?')) {  // doctype, bogus comment
      const std::size_t end = s.find('>', i);
      out.push_back({"comment", s.compare(i, 9, "<!DOCTYPE") == 0 ? "doctype" : "", {}});
      i = end == std::string::npos ? s.size() : end + 1;
      continue;
    }
    const bool end_tag = i + 1 < s.size() && s[i + 1] == '/';
    std::size_t j = i + (end_tag ? 2 : 1);
    if (j >= s.size() || !alpha(s[j])) {
      ++i;
      continue;
    }
    HtmlToken t{end_tag ? "end" : "start", "", {}};
    while (j < s.size() && !space(s[j]) && s[j] != '/' && s[j] != '>')
      t.name += static_cast<char>(std::tolower(static_cast<unsigned char>(s[j++])));
    // Attributes: NAME, NAME=VALUE, NAME="VALUE", NAME='VALUE'.
    while (j < s.size() && s[j] != '>') {
      if (space(s[j]) || s[j] == '/') {
        ++j;
        continue;
      }
      std::string name;
      while (j < s.size() && !space(s[j]) && s[j] != '/' && s[j] != '>' &&
             (s[j] != '=' || name.empty()))
        name += static_cast<char>(std::tolower(static_cast<unsigned char>(s[j++])));
      while (j < s.size() && space(s[j])) ++j;
      if (j < s.size() && s[j] == '=') {
        ++j;
        while (j < s.size() && space(s[j])) ++j;
        if (j < s.size() && (s[j] == '"' || s[j] == '\'')) {
          const std::size_t close = s.find(s[j], j + 1);
          j = close == std::string::npos ? s.size() : close + 1;
        } else {
          while (j < s.size() && !space(s[j]) && s[j] != '>') ++j;
        }
      }
      t.attributes.push_back(name);
    }
    i = std::min(j + 1, s.size());
    out.push_back(t);
    if (!end_tag &&
        (t.name == "script" || t.name == "style" || t.name == "title" || t.name == "textarea"))
      i = raw_text_end(s, i, t.name);
  }
  return out;
}

}  // namespace gaitlab::fuzz
