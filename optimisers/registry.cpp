#include "optimisers/registry.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "optimisers/ga.hpp"
#include "optimisers/moead.hpp"
#include "optimisers/nsga2.hpp"
#include "optimisers/nsga3.hpp"
#include "optimisers/random_search.hpp"
#include "optimisers/smsemoa.hpp"

namespace gaitlab {

namespace {

using Factory = OptimiserEntry::Factory;
using Canonical = OptimiserEntry::Canonical;
using Entry = OptimiserEntry;
constexpr auto single = OptimiserKind::single_objective;
constexpr auto multi = OptimiserKind::multi_objective;

// ---- settings: one table per optimiser, each row a key bound to a field of its Options -------

// One setting of options type O: `set` stores a value text and returns its canonical text, or
// nothing when the text is not of the setting's kind.
template <class O>
struct Field {
  std::string key, help;
  std::function<std::optional<std::string>(O&, const std::string&)> set;
  std::function<std::string(const O&)> get;
};

template <class O>
Field<O> real(const char* key, double O::*member, const char* help) {
  return {key, std::string(help) + " (a number)",
          [member](O& o, const std::string& v) -> std::optional<std::string> {
            double d = 0;
            if (!parse_number(v, d) || !std::isfinite(d)) return std::nullopt;
            o.*member = d;
            return format_double(d);
          },
          [member](const O& o) { return format_double(o.*member); }};
}

template <class O>
Field<O> count(const char* key, std::size_t O::*member, const char* help) {
  return {key, std::string(help) + " (a whole number)",
          [member](O& o, const std::string& v) -> std::optional<std::string> {
            std::size_t n = 0;
            if (!parse_count(v, n)) return std::nullopt;
            o.*member = n;
            return std::to_string(n);
          },
          [member](const O& o) { return std::to_string(o.*member); }};
}

template <class O, class E>
Field<O> choice(const char* key, E O::*member, std::vector<std::pair<std::string, E>> values,
                const char* help) {
  std::string names;
  for (const auto& [n, e] : values) names += (names.empty() ? "" : " | ") + n;
  return {key, std::string(help) + " (" + names + ")",
          [member, values](O& o, const std::string& v) -> std::optional<std::string> {
            for (const auto& [n, e] : values)
              if (n == v) {
                o.*member = e;
                return n;
              }
            return std::nullopt;
          },
          [member, values](const O& o) {
            for (const auto& [n, e] : values)
              if (e == o.*member) return n;
            return std::string("?");
          }};
}

// SBX and polynomial mutation, shared by the evolutionary optimisers.
template <class O>
std::vector<Field<O>> variation_fields() {
  return {real("eta_c", &O::eta_c, "SBX distribution index, >= 0"),
          real("p_c", &O::p_c, "SBX probability per pair, in [0, 1]"),
          real("eta_m", &O::eta_m, "polynomial mutation distribution index, >= 0"),
          real("p_m", &O::p_m, "per-gene mutation probability in [0, 1]; 0 means 1/n")};
}

template <class O>
std::vector<Field<O>> fields();

template <>
std::vector<Field<GaOptions>> fields() {
  using O = GaOptions;
  return {
      count("elites", &O::elites, "members copied unchanged, < population (thesis: 4)"),
      real("mutation_rate", &O::mutation_rate,
           "per-gene probability of a uniform reset in [0, 1]; 0 means 1/n"),
      real("epsilon", &O::epsilon, "margin added when shifting non-positive scores, > 0"),
      choice("crossover", &O::crossover,
             {{"one_child", GaCrossover::one_child}, {"two_children", GaCrossover::two_children}},
             "children per uniform crossover: the thesis's one (its line 495), or also the "
             "complementary one")};
}

template <>
std::vector<Field<Nsga2Options>> fields() {
  return variation_fields<Nsga2Options>();
}

template <>
std::vector<Field<Nsga3Options>> fields() {
  using O = Nsga3Options;
  std::vector<Field<O>> f = {
      count("divisions", &O::divisions,
            "Das-Dennis divisions of the boundary layer; 0: the default directions"),
      count("inner_divisions", &O::inner_divisions, "divisions of the inner layer; 0: none")};
  for (auto& v : variation_fields<O>()) f.push_back(v);
  return f;
}

template <>
std::vector<Field<MoeadOptions>> fields() {
  using O = MoeadOptions;
  std::vector<Field<O>> f = {
      count("neighbours", &O::neighbours, "neighbourhood size T, >= 2"),
      real("delta", &O::delta, "probability of mating within the neighbourhood, in [0, 1]"),
      count("replacements", &O::replacements, "members one child may replace (n_r); 0: no limit"),
      choice("decomposition", &O::decomposition,
             {{"tchebycheff", Decomposition::tchebycheff}, {"pbi", Decomposition::pbi}},
             "scalarising function"),
      real("theta", &O::theta, "PBI penalty, >= 0"),
      choice("variation", &O::variation, {{"sbx", MoeadVariation::sbx}, {"de", MoeadVariation::de}},
             "crossover"),
      real("cr", &O::cr, "DE crossover rate, in [0, 1]"),
      real("f", &O::f, "DE scale factor, > 0")};
  for (auto& v : variation_fields<O>()) f.push_back(v);
  return f;
}

template <>
std::vector<Field<SmsEmoaOptions>> fields() {
  using O = SmsEmoaOptions;
  std::vector<Field<O>> f = {
      count("offspring", &O::offspring, "children per steady-state step, 1..population"),
      count("samples", &O::samples,
            "Monte Carlo samples per contribution estimate at 4 or more objectives, >= 100")};
  for (auto& v : variation_fields<O>()) f.push_back(v);
  return f;
}

// `settings` stored into `o`; InputError for an unknown key or a value not of its kind (the
// ranges are checked by the optimiser's constructor).
template <class O>
void apply(O& o, const std::string& optimiser, const OptimiserSettings& settings) {
  const std::vector<Field<O>> table = fields<O>();
  for (const auto& [key, value] : settings) {
    auto it = std::find_if(table.begin(), table.end(), [&](auto& f) { return f.key == key; });
    if (it == table.end()) {
      std::string valid;
      for (auto& f : table) valid += (valid.empty() ? "" : ", ") + f.key;
      throw InputError(optimiser + " has no setting '" + key + "' (valid: " + valid + ")");
    }
    if (!it->set(o, value))
      throw InputError(optimiser + " setting " + key + "='" + value + "': expected " + it->help);
  }
}

template <class O>
std::vector<OptimiserSetting> describe() {
  const O defaults;
  std::vector<OptimiserSetting> out;
  for (auto& f : fields<O>()) out.push_back({f.key, f.get(defaults), f.help});
  return out;
}

// The canonical text of one setting (InputError as apply's).
template <class O>
std::string canonical(const std::string& optimiser, const std::string& key,
                      const std::string& value) {
  O o;
  apply(o, optimiser, {{key, value}});
  for (auto& f : fields<O>())
    if (f.key == key) return f.get(o);
  return value;
}

std::unique_ptr<Optimiser> make_ga(const OptimiserConfig& c) {
  GaOptions o;
  apply(o, "ga", c.settings);
  if (c.population) o.population = c.population;
  o.objective = c.objective;
  o.target = c.target;
  return std::make_unique<Ga>(o);
}

std::unique_ptr<Optimiser> make_nsga2(const OptimiserConfig& c) {
  Nsga2Options o;
  apply(o, "nsga2", c.settings);
  if (c.population) o.population = c.population;
  o.around_start = c.around_start;
  return std::make_unique<Nsga2>(o);
}

std::unique_ptr<Optimiser> make_nsga3(const OptimiserConfig& c) {
  Nsga3Options o;
  apply(o, "nsga3", c.settings);
  if (c.population) o.population = c.population;
  return std::make_unique<Nsga3>(o);
}

std::unique_ptr<Optimiser> make_moead(const OptimiserConfig& c) {
  MoeadOptions o;
  apply(o, "moead", c.settings);
  if (c.population) o.population = c.population;
  return std::make_unique<Moead>(o);
}

std::unique_ptr<Optimiser> make_smsemoa(const OptimiserConfig& c) {
  SmsEmoaOptions o;
  apply(o, "smsemoa", c.settings);
  if (c.population) o.population = c.population;
  return std::make_unique<SmsEmoa>(o);
}

std::unique_ptr<Optimiser> make_random(const OptimiserConfig& c) {
  if (!c.settings.empty())
    throw InputError("random has no setting '" + c.settings.front().first + "' (it has none)");
  RandomSearchOptions o;
  if (c.population) o.population = c.population;
  o.archive = c.archive;
  return std::make_unique<RandomSearch>(o);
}

Factory make_nlopt(const std::string& algorithm) {
  return [algorithm](const OptimiserConfig& c) -> std::unique_ptr<Optimiser> {
    if (!c.settings.empty())
      throw InputError("nlopt:" + algorithm + " has no setting '" + c.settings.front().first +
                       "' (it has none)");
    NloptOptions o;
    o.algorithm = algorithm;
    o.evaluations_per_generation = c.evaluations_per_generation;
    o.scalarisation = c.scalarisation;
    o.objective = c.objective;
    o.weights = c.weights;
    return std::make_unique<NloptLocal>(o);
  };
}

// The built-in optimisers, then any register_optimiser added (start-up only, see registry.hpp).
std::vector<Entry>& registry() {
  static std::vector<Entry> table = [] {
    std::vector<Entry> t = {
        // clang-format off
        {"ga", single, make_ga, {"population", "objective", "target"}, describe<GaOptions>(), canonical<GaOptions>},
        {"nsga2", multi, make_nsga2, {"population", "around_start"}, describe<Nsga2Options>(), canonical<Nsga2Options>},
        {"nsga3", multi, make_nsga3, {"population"}, describe<Nsga3Options>(), canonical<Nsga3Options>},
        {"moead", multi, make_moead, {"population"}, describe<MoeadOptions>(), canonical<MoeadOptions>},
        {"smsemoa", multi, make_smsemoa, {"population"}, describe<SmsEmoaOptions>(), canonical<SmsEmoaOptions>},
        {"random", multi, make_random, {"population", "archive"}},
        // clang-format on
    };
    for (const std::string& a : NloptLocal::algorithms())
      t.push_back({"nlopt:" + a,
                   single,
                   make_nlopt(a),
                   {"evaluations_per_generation", "objective", "weights"}});
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> optimiser_names() {
  std::vector<std::string> names;
  for (const Entry& e : registry()) names.push_back(e.name);
  return names;
}

namespace {
const Entry& entry(const std::string& name) {
  for (const Entry& e : registry())
    if (e.name == name) return e;
  std::string valid;
  for (const std::string& n : optimiser_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown optimiser '" + name + "'; valid names: " + valid);
}
}  // namespace

std::unique_ptr<Optimiser> make_optimiser(const std::string& name, const OptimiserConfig& config) {
  return entry(name).make(config);
}

std::vector<std::string> optimiser_options(const std::string& name) {
  return entry(name).options;
}

std::vector<OptimiserSetting> optimiser_settings(const std::string& name) {
  return entry(name).settings;
}

OptimiserKind optimiser_kind(const std::string& name) {
  return entry(name).kind;
}

bool optimiser_takes(const std::string& name, const std::string& option) {
  const auto& o = entry(name).options;
  return std::find(o.begin(), o.end(), option) != o.end();
}

namespace {
// One item per registry name, a family (nlopt:LN_BOBYQA, nlopt:LN_COBYLA, ...) as one item:
// "nlopt:LN_BOBYQA|LN_COBYLA" with its members, else "nlopt:*". The registry keeps a family
// together; a family's kind is its first member's.
struct Item {
  std::string text;
  bool single;
};
std::vector<Item> items_of(const std::vector<const Entry*>& entries, bool members) {
  std::vector<Item> items;
  std::string family;
  for (const Entry* e : entries) {
    const auto colon = e->name.find(':');
    const std::string f = colon == std::string::npos ? "" : e->name.substr(0, colon + 1);
    if (!f.empty() && f == family) {
      if (members) items.back().text.append("|").append(e->name, colon + 1);
      continue;
    }
    family = f;
    items.push_back(
        {f.empty() || members ? e->name : f + "*", e->kind == OptimiserKind::single_objective});
  }
  return items;
}
}  // namespace

std::string optimiser_list_text() {
  std::vector<const Entry*> all;
  for (const Entry& e : registry()) all.push_back(&e);
  std::string s;
  for (const Item& i : items_of(all, true))
    s.append(s.empty() ? "" : " | ").append(i.text).append(i.single ? "*" : "");
  return s + " (*: single-objective)";
}

std::string optimisers_taking(const std::string& option) {
  std::vector<const Entry*> taking;
  for (const Entry& e : registry())
    if (std::find(e.options.begin(), e.options.end(), option) != e.options.end())
      taking.push_back(&e);
  const auto items = items_of(taking, false);
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
    s.append(i == 0 ? "" : i + 1 == items.size() ? " and " : ", ").append(items[i].text);
  return s;
}

void register_optimiser(OptimiserEntry e) {
  const bool plain = !e.name.empty() && std::all_of(e.name.begin(), e.name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ':' ||
           c == '.';
  });
  if (!plain)  // it becomes a folder name, a CSV cell and a TOML string
    throw std::invalid_argument("register_optimiser: name '" + e.name +
                                "' is not [A-Za-z0-9_.:-]+");
  if (!e.make) throw std::invalid_argument("register_optimiser: '" + e.name + "' has no factory");
  for (const Entry& have : registry())
    if (have.name == e.name)
      throw std::invalid_argument("register_optimiser: '" + e.name + "' is already registered");
  static const std::vector<std::string> known = {
      "population", "objective",   "target", "archive", "evaluations_per_generation",
      "weights",    "around_start"};
  for (const std::string& o : e.options)
    if (std::find(known.begin(), known.end(), o) == known.end())
      throw std::invalid_argument("register_optimiser: '" + e.name +
                                  "' reads no OptimiserConfig field '" + o + "'");
  registry().push_back(std::move(e));
}

OptimiserSettings canonical_settings(const std::string& name, const std::vector<std::string>& texts,
                                     const std::string& what) {
  const Entry& e = entry(name);
  OptimiserSettings out;
  for (const std::string& text : texts) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(what + ": expected KEY=VALUE, got '" + text + "'");
    const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
    for (const auto& [k, v] : out)
      if (k == key) throw InputError(what + ": setting '" + key + "' given twice");
    if (!e.canonical) throw InputError(what + ": " + name + " has no settings (got '" + key + "')");
    try {
      out.push_back({key, e.canonical(name, key, value)});
    } catch (const InputError& error) {
      throw InputError(what + ": " + error.what());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string settings_text(const OptimiserSettings& settings) {
  std::string s;
  for (const auto& [k, v] : settings) s += (s.empty() ? "" : " ") + k + "=" + v;
  return s;
}

}  // namespace gaitlab
