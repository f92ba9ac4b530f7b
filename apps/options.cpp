#include "apps/options.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/physics.hpp"
#include "optimisers/registry.hpp"

namespace gaitlab::cli {
namespace {

std::string range_text(std::uint64_t lo, std::uint64_t hi) {
  return std::to_string(lo) + ".." + std::to_string(hi);
}

// Six significant digits: the bounds as a reader wants them (5/720 s shows as 0.00694444).
std::string range_text(double lo, double hi, const std::string& unit) {
  std::ostringstream s;
  s << lo << ".." << hi << (unit.empty() ? "" : " ") << unit;
  return s.str();
}

// A plain decimal number: what from_chars reads in full (no hex, leading '+' or spaces).
bool parse_real(const std::string& s, double& v) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

std::string excerpt(const std::string& text, std::size_t limit) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (out.size() >= limit) return out + "...";
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

CLI::Validator count_in(std::uint64_t lo, std::uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const std::string want =
            "must be a whole number in " + range_text(lo, hi) + ", got '" + excerpt(s, 40) + "'";
        if (s.empty() || s.size() > 19 || s.find_first_not_of("0123456789") != std::string::npos)
          return want;
        std::uint64_t v = 0;
        std::from_chars(s.data(), s.data() + s.size(), v);
        return v < lo || v > hi ? want : std::string();
      },
      "in " + range_text(lo, hi));
}

CLI::Validator real_in(double lo, double hi, const std::string& unit) {
  return CLI::Validator(
      [lo, hi, unit](std::string& s) -> std::string {
        double v = 0;
        if (!parse_real(s, v) || !std::isfinite(v) || v < lo || v > hi)
          return "must be a number in " + range_text(lo, hi, unit) + ", got '" + excerpt(s, 40) +
                 "'";
        return {};
      },
      "in " + range_text(lo, hi, unit));
}

CLI::Validator regular_file() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        namespace fs = std::filesystem;
        std::error_code ec;
        const auto st = fs::status(path, ec);
        if (!fs::exists(st)) return "no file '" + excerpt(path) + "'";
        if (!fs::is_regular_file(st))
          return "'" + excerpt(path) + "' is " +
                 (fs::is_directory(st) ? "a folder" : "a device, pipe or socket") +
                 ", not a regular file";
        return {};
      },
      "FILE");
}

CLI::Option* add_count(CLI::App& app, const std::string& flag, std::size_t& value,
                       const std::string& help, std::uint64_t lo, std::uint64_t hi) {
  return app.add_option(flag, value, help)->check(count_in(lo, hi));
}

void add_wfg_parameters(CLI::App& app, std::size_t& position, std::size_t& distance) {
  add_count(app, "--position", position,
            "WFG position parameter k, a multiple of M - 1 (default 2(M - 1)); WFG only", 1,
            kMaxWfgParameter);
  add_count(app, "--distance", distance,
            "WFG distance parameter l (default 20; WFG2, WFG3: even); WFG only", 1,
            kMaxWfgParameter);
}

CLI::Option* add_benchmark_problem(CLI::App& app, std::string& problem, std::size_t& position,
                                   std::size_t& distance, const std::string& purpose) {
  CLI::Option* option = app.add_option(
      "--problem", problem,
      purpose +
          ": zdt1-4, zdt6, dtlz1-7, wfg1-9, c1-dtlz1, c2-dtlz2, bnh, osy; NAME:M for a DTLZ, WFG "
          "or C-DTLZ problem with M objectives (default 3), e.g. dtlz2:5");
  add_wfg_parameters(app, position, distance);
  return option;
}

void check_wfg_parameters(const std::string& problem, std::size_t position, std::size_t distance) {
  std::string key = problem;
  for (char& ch : key) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (key.rfind("wfg", 0) == 0) return;
  const char* flag = position != 0 ? "--position" : distance != 0 ? "--distance" : nullptr;
  if (flag)
    throw InputError(std::string(flag) + " applies only to the WFG problems (wfg1..wfg9), not '" +
                     problem + "'");
}

CLI::Option* add_seed(CLI::App& app, std::uint64_t& seed, const std::string& help) {
  return app.add_option("--seed", seed, help)->check(count_in(0, kMaxSeed))->capture_default_str();
}

CLI::Option* add_threads(CLI::App& app, unsigned& threads, const std::string& help) {
  return app.add_option("--threads", threads, help)->check(count_in(0, kMaxThreads));
}

CLI::Option* add_json(CLI::App& app, bool& json, const std::string& help) {
  return app.add_flag("--json", json, help);
}

CLI::Option* add_quiet(CLI::App& app, bool& quiet) {
  return app.add_flag("--quiet", quiet,
                      "No progress on stderr (default: one updating line on a terminal, a line "
                      "per step otherwise; a run's generations at most one a second)");
}

CLI::Option* add_sim_seconds(CLI::App& app, double& seconds) {
  return app.add_option("--seconds", seconds, "Simulated time, s")
      ->check(real_in(PhysicsOptions{}.control_period, kMaxSimSeconds, "s"))
      ->capture_default_str();
}

CLI::Option* add_urdf(CLI::App& app, std::string& urdf) {
  return add_input_file(app, "--urdf", urdf, "Robot description (URDF)")->capture_default_str();
}

void parse_shard(const std::string& text, std::size_t& index, std::size_t& count) {
  const auto slash = text.find('/');
  const auto whole = [](const std::string& s, std::size_t& v) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos)
      return false;
    v = std::stoul(s);
    return true;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), index) ||
      !whole(text.substr(slash + 1), count) || index < 1 || index > count)
    throw InputError("--shard: expected K/N with 1 <= K <= N (e.g. 2/8), got '" + text + "'");
}

CLI::Option* add_out(CLI::App& app, std::string& out, const std::string& help, bool required) {
  auto* o = app.add_option("--out", out, help)
                ->check(CLI::Validator(
                    [](std::string& s) {
                      return s.empty() ? std::string("must not be empty") : std::string();
                    },
                    "PATH"));
  return required ? o->required() : o->capture_default_str();
}

CLI::Option* add_input_file(CLI::App& app, const std::string& flag, std::string& path,
                            const std::string& help) {
  return app.add_option(flag, path, help)->check(regular_file());
}

std::vector<double> parse_list(const std::string& text, const std::string& what,
                               std::size_t expected, double lo, double hi) {
  std::vector<double> values;
  std::size_t begin = 0;
  while (true) {
    const auto comma = text.find(',', begin);
    const std::string item =
        text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    double v = 0;
    if (!parse_real(item, v))
      throw InputError(what + ": '" + excerpt(item, 40) + "' is not a number (in '" +
                       excerpt(text) + "')");
    if (!std::isfinite(v)) throw InputError(what + ": '" + excerpt(item, 40) + "' is not finite");
    if (v < lo || v > hi)
      throw InputError(what + ": " + item + " is outside " + range_text(lo, hi, ""));
    values.push_back(v);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (expected && values.size() != expected)
    throw InputError(what + ": expected " + std::to_string(expected) +
                     " comma-separated values, got " + std::to_string(values.size()));
  return values;
}

std::string settings_help() {
  std::string help;
  for (const std::string& name : optimiser_names()) {
    const auto settings = optimiser_settings(name);
    if (settings.empty()) continue;
    help += (help.empty() ? "" : "; ") + name + ":";
    for (std::size_t i = 0; i < settings.size(); ++i)
      help += (i ? ", " : " ") + settings[i].key + " [" + settings[i].default_value + "]";
  }
  return help + ". `gaitlab info --settings` describes each";
}

std::vector<std::string> parse_names(const std::string& text, const std::string& what) {
  std::vector<std::string> names;
  std::set<std::string> seen;
  std::size_t begin = 0;
  while (true) {
    const auto comma = text.find(',', begin);
    const std::string item =
        text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (item.empty()) throw InputError(what + ": empty name in '" + excerpt(text) + "'");
    if (!seen.insert(item).second)
      throw InputError(what + ": '" + excerpt(item, 40) + "' is named twice");
    names.push_back(item);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return names;
}

}  // namespace gaitlab::cli
