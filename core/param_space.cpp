#include "core/param_space.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/toml_guard.hpp"

namespace gaitlab {

ParamSpace ParamSpace::load(const std::string& path, const Defaults& defaults,
                            const std::vector<std::string>& known_names,
                            const std::vector<std::string>& per_leg_suffixes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("parameter space '" + path + "': cannot read (no such file?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, defaults, known_names, per_leg_suffixes);
}

ParamSpace ParamSpace::parse(const std::string& text, const std::string& path,
                             const Defaults& defaults, const std::vector<std::string>& known_names,
                             const std::vector<std::string>& per_leg_suffixes) {
  if (const auto why = toml_unsafe_text(text); !why.empty())
    throw InputError("parameter space '" + path + "': " + why);
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << "parameter space '" << path << "': " << e.description() << " (line "
      << e.source().begin.line << ")";
    throw InputError(m.str());
  }
  ParamSpace space;
  space.source = path;
  std::vector<std::string> problems;
  if (auto b = t["base"]; b && !b.is_string()) problems.push_back("'base' must be a string");
  space.base = t["base"].value_or(std::string{});
  const std::set<std::string> known(known_names.begin(), known_names.end());
  std::set<std::string> seen;
  auto* params = t["parameter"].as_array();
  if (!params) throw InputError("parameter space '" + path + "': no [[parameter]] entries");
  int index = 0;
  for (auto& node : *params) {
    ++index;
    auto* p = node.as_table();
    const std::string where = "parameter #" + std::to_string(index);
    if (!p) {
      problems.push_back(where + ": not a table");
      continue;
    }
    for (auto& [k, v] : *p) {
      static const std::set<std::string> keys{"name",  "type", "default", "lower",
                                              "upper", "free", "per_leg", "relative"};
      if (!keys.count(std::string(k.str())))
        problems.push_back(where + ": unknown key '" + std::string(k.str()) + "'");
      (void)v;
    }
    if (auto n = (*p)["name"]; n && !n.is_string()) {
      problems.push_back(where + ": 'name' must be a string");
      continue;
    }
    auto name = (*p)["name"].value<std::string>();
    if (!name) {
      problems.push_back(where + ": missing 'name'");
      continue;
    }
    // A value of the wrong TOML type is an error, never its default: `free = 0` read as
    // "free" would turn a fixed parameter into a free one.
    auto text = [&](const char* key, const std::string& fallback) -> std::optional<std::string> {
      auto n = (*p)[key];
      if (!n) return fallback;
      if (n.is_string()) return *n.value<std::string>();
      problems.push_back(*name + ": '" + key + "' must be a string");
      return std::nullopt;
    };
    auto flag = [&](const char* key, bool fallback) -> std::optional<bool> {
      auto n = (*p)[key];
      if (!n) return fallback;
      if (n.is_boolean()) return *n.value<bool>();
      problems.push_back(*name + ": '" + key + "' must be true or false");
      return std::nullopt;
    };
    const auto type_of = text("type", "float");
    const auto free_of = flag("free", true), per_leg_of = flag("per_leg", false),
               relative_of = flag("relative", false);
    if (!type_of || !free_of || !per_leg_of || !relative_of) continue;
    const std::string type = *type_of;
    if (type != "float" && type != "int") {
      problems.push_back(*name + ": type must be 'float' or 'int', got '" + type + "'");
      continue;
    }
    auto num = [&](const char* key) -> std::optional<double> {
      auto n = (*p)[key];
      if (!n) return std::nullopt;
      if (n.is_number()) {
        // An integer past 2^53 has no exact double, and toml++ then gives none (found by
        // space_fuzz: lower = 0x7fffffffffffffff).
        if (auto v = n.value<double>()) return *v;
        problems.push_back(*name + ": '" + key + "' is not representable as a double");
        return std::nullopt;
      }
      problems.push_back(*name + ": '" + key + "' must be a number");
      return std::nullopt;
    };
    const auto lo = num("lower"), hi = num("upper"), def = num("default");
    const bool free = *free_of, per_leg = *per_leg_of, relative = *relative_of;
    if (!lo || !hi) {
      problems.push_back(*name + ": needs 'lower' and 'upper'");
      continue;
    }
    std::vector<std::string> names;
    if (per_leg) {
      const auto dot = name->find('.');
      const std::string head = name->substr(0, dot);
      const std::string tail = dot == std::string::npos ? "" : name->substr(dot);
      for (auto& leg : per_leg_suffixes) names.push_back(head + "." + leg + tail);
    } else {
      names.push_back(*name);
    }
    for (auto& n : names) {
      if (!known.count(n)) {
        problems.push_back(n + ": unknown parameter name");
        continue;
      }
      if (!seen.insert(n).second) {
        problems.push_back(n + ": duplicate parameter");
        continue;
      }
      Gene g;
      g.name = n;
      g.integer = type == "int";
      g.free = free;
      try {
        g.value = def ? *def : defaults(n);
      } catch (const std::exception& e) {
        problems.push_back(n + ": no default (" + e.what() + ")");
        continue;
      }
      g.lower = relative ? g.value + *lo : *lo;
      g.upper = relative ? g.value + *hi : *hi;
      if (!std::isfinite(g.lower) || !std::isfinite(g.upper) || !std::isfinite(g.value))
        problems.push_back(n + ": bounds and default must be finite");
      else if (g.lower > g.upper)
        problems.push_back(n + ": lower " + format_double(g.lower) + " > upper " +
                           format_double(g.upper));
      else if (g.value < g.lower || g.value > g.upper)
        problems.push_back(n + ": default " + format_double(g.value) + " outside [" +
                           format_double(g.lower) + ", " + format_double(g.upper) + "]");
      else if (g.integer && (g.value != std::round(g.value) || g.lower != std::round(g.lower) ||
                             g.upper != std::round(g.upper)))
        problems.push_back(n + ": int parameter needs integer default and bounds");
      space.genes.push_back(g);
    }
  }
  if (!problems.empty()) {
    std::string msg = "parameter space '" + path + "' has " + std::to_string(problems.size()) +
                      " problem" + (problems.size() > 1 ? "s" : "") + ":";
    for (std::size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : " ") + problems[i];
    throw InputError(msg);
  }
  if (space.free_genes().empty())
    throw InputError("parameter space '" + path + "': no free parameters");
  return space;
}

std::vector<const Gene*> ParamSpace::free_genes() const {
  std::vector<const Gene*> out;
  for (auto& g : genes)
    if (g.free) out.push_back(&g);
  return out;
}

Vector ParamSpace::lower() const {
  Vector v;
  for (auto* g : free_genes()) v.push_back(g->lower);
  return v;
}
Vector ParamSpace::upper() const {
  Vector v;
  for (auto* g : free_genes()) v.push_back(g->upper);
  return v;
}
std::vector<bool> ParamSpace::integer() const {
  std::vector<bool> v;
  for (auto* g : free_genes()) v.push_back(g->integer);
  return v;
}
std::vector<std::string> ParamSpace::names() const {
  std::vector<std::string> v;
  for (auto* g : free_genes()) v.push_back(g->name);
  return v;
}
Vector ParamSpace::default_point() const {
  Vector v;
  for (auto* g : free_genes()) v.push_back(g->value);
  return v;
}

std::map<std::string, double> ParamSpace::decode(const Vector& x) const {
  const auto free = free_genes();
  if (x.size() != free.size())
    throw InputError("decision vector has " + std::to_string(x.size()) + " values, space '" +
                     source + "' has " + std::to_string(free.size()) + " free parameters");
  std::map<std::string, double> out;
  for (auto& g : genes) out[g.name] = g.value;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Gene& g = *free[i];
    if (!std::isfinite(x[i]) || x[i] < g.lower || x[i] > g.upper)
      throw InputError(g.name + " = " + format_double(x[i]) + " outside [" +
                       format_double(g.lower) + ", " + format_double(g.upper) + "]");
    out[g.name] = g.integer ? std::round(x[i]) : x[i];
  }
  return out;
}

Vector ParamSpace::encode(const std::map<std::string, double>& values) const {
  Vector x;
  for (auto* g : free_genes()) {
    auto it = values.find(g->name);
    if (it == values.end()) throw InputError("no value for parameter '" + g->name + "'");
    x.push_back(std::clamp(it->second, g->lower, g->upper));
  }
  return x;
}

std::string ParamSpace::describe() const {
  std::ostringstream o;
  // A space shipped with gaitlab is named from the data root (robots/steve/spaces/basic.toml),
  // so a run's stored configuration does not depend on where the tree or the install lies and
  // a run started by build/gaitlab resumes under an installed gaitlab; any other path as given.
  const std::string root = data_root().dir + "/";
  const std::string name = source.rfind(root, 0) == 0 ? source.substr(root.size()) : source;
  o << "source = \"" << name << "\"\nbase = \"" << base << "\"\n";
  for (auto& g : genes)
    o << "# " << g.name << " " << (g.integer ? "int" : "float") << " " << format_double(g.value)
      << " [" << format_double(g.lower) << ", " << format_double(g.upper) << "] "
      << (g.free ? "free" : "fixed") << "\n";
  return o.str();
}

}  // namespace gaitlab
