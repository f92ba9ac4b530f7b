#include "robots/steve/replay_page.hpp"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/paths.hpp"

namespace gaitlab::steve {
namespace {

constexpr const char* kPageTemplate = "robots/steve/replay_page.html";
constexpr const char* kThreeWhy =
    "three.js r111 (Debian package libjs-three; bash tools/setup.sh installs it)";

std::string read_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in || s.str().empty())
    throw std::runtime_error("replay needs '" + path + "', missing or unreadable: " + what);
  return s.str();
}

// Where the template's "<!-- NAME -->" is.
std::size_t marker(const std::string& page, const std::string& name) {
  const auto at = page.find("<!-- " + name + " -->");
  if (at == std::string::npos)
    throw std::runtime_error(std::string(kPageTemplate) + " has no <!-- " + name + " -->");
  return at;
}

// Library code inlined into a <script> element must not end it early: "</" becomes "<\/" (the
// same in a JavaScript string or regular expression, where it can only occur). "<!--" and
// "<script" would switch the tokenizer into the script's escaped states, where even the
// element's own end tag can be lost; Debian's three.js has neither, so text holding one is
// refused rather than rewritten.
std::string script_safe(std::string text, const std::string& what) {
  std::string lower(text.size(), ' ');
  for (std::size_t i = 0; i < text.size(); ++i)
    lower[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
  if (lower.find("<!--") != std::string::npos || lower.find("<script") != std::string::npos)
    throw std::runtime_error("replay: " + what +
                             " holds '<!--' or '<script' and cannot be inlined in a page");
  for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3)
    text.replace(at, 2, "<\\/");
  return text;
}

// The page's CSP nonce: derived from its data (FNV-1a, 64 bits), so a page is the same bytes for
// the same walks; text injected into the data cannot name it, since it changes with that text.
std::string nonce_of(const std::string& data) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : data) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

ReplayAssets load_replay_assets(const std::string& three_dir) {
  ReplayAssets a;
  a.page = read_text(source_path(kPageTemplate), "the page template (part of gaitlab's sources)");
  a.three_js = read_text(three_dir + "/three.min.js", kThreeWhy);
  a.orbit_controls = read_text(three_dir + "/examples/js/controls/OrbitControls.js", kThreeWhy);
  return a;
}

std::string json_for_script(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (char c : json) {
    if (c == '<')
      out += "\\u003c";
    else if (c == '>')
      out += "\\u003e";
    else if (c == '&')
      out += "\\u0026";
    else
      out += c;
  }
  return out;
}

std::string replay_page(const ReplayAssets& assets, const nlohmann::ordered_json& data) {
  // A file name need not be UTF-8; JSON text must be.
  const std::string json =
      json_for_script(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  const std::string nonce = nonce_of(json);
  // Markers found in the template only, so no label or library text is taken for one.
  std::string page = assets.page;
  for (std::size_t at = 0; (at = page.find("GAITLAB_NONCE", at)) != std::string::npos;)
    page.replace(at, 13, nonce), at += nonce.size();
  const std::size_t three = marker(page, "THREE"), data_at = marker(page, "DATA");
  const std::size_t mark = std::string("<!-- THREE -->").size();
  const std::size_t data_mark = std::string("<!-- DATA -->").size();
  if (data_at < three) throw std::runtime_error(std::string(kPageTemplate) + ": DATA before THREE");
  // three.js and OrbitControls.js are MIT-licensed (Debian libjs-three): the notice goes with
  // every copy, and Debian's minified file carries none.
  const std::string script = "<script nonce=\"" + nonce + "\">\n";
  std::string out = page.substr(0, three);
  out.append(script)
      .append(
          "/*! three.js r111 and OrbitControls.js, MIT License, Copyright (c) 2010-2017 three.js "
          "authors (https://threejs.org/license) */\n")
      .append(script_safe(assets.three_js, "three.min.js"))
      .append("\n</script>\n")
      .append(script)
      .append(script_safe(assets.orbit_controls, "OrbitControls.js"))
      .append("\n</script>")
      .append(page.substr(three + mark, data_at - three - mark))
      .append("<script type=\"application/json\" id=\"")
      .append(kReplayDataId)
      .append("\">")
      .append(json)
      .append("</script>")
      .append(page.substr(data_at + data_mark));
  return out;
}

std::string replay_data_json(const std::string& html) {
  const std::string open = std::string("id=\"") + kReplayDataId + "\">";
  const auto a = html.find(open);
  if (a == std::string::npos) throw InputError("not a gaitlab replay page: no data block");
  const auto b = html.find("</script>", a);
  return html.substr(a + open.size(), b - a - open.size());  // json_for_script's: plain JSON
}

}  // namespace gaitlab::steve
