#pragma once
// One description of the hyperparameters every optimiser searches, read from a TOML file
// (robots/steve/spaces/*.toml). Each parameter has a name, a type (float or int), a default,
// bounds and free/fixed; per-leg parameters expand to named genes ("swing_start.L1", ...).
// Optimisers see only the free genes as a box-bounded vector with integer flags.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

struct Gene {
  std::string name;
  bool integer = false;
  double value = 0;  // default
  double lower = 0;
  double upper = 0;
  bool free = true;
};

struct ParamSpace {
  std::string source;  // file it came from
  std::string base;    // what the defaults come from (e.g. gait preset "basic")
  std::vector<Gene> genes;

  // Default value of a gene name, for entries that leave `default` out; throws when unknown.
  using Defaults = std::function<double(const std::string& name)>;
  // Reads and validates a space. Every problem (lower > upper, a default outside its range, a
  // duplicate or unknown name, a bad type, a key of the wrong TOML type) is collected into one
  // one-line InputError naming the file, each problem after a "; ".
  static ParamSpace load(const std::string& path, const Defaults& defaults,
                         const std::vector<std::string>& known_names,
                         const std::vector<std::string>& per_leg_suffixes);
  // The same rules on TOML text already in memory; `what` names it in errors and in `source`.
  static ParamSpace parse(const std::string& text, const std::string& what,
                          const Defaults& defaults, const std::vector<std::string>& known_names,
                          const std::vector<std::string>& per_leg_suffixes);

  std::vector<const Gene*> free_genes() const;
  std::size_t dimension() const { return free_genes().size(); }
  Vector lower() const;
  Vector upper() const;
  std::vector<bool> integer() const;
  std::vector<std::string> names() const;  // free genes
  Vector default_point() const;
  // Full name -> value map for a decision vector (fixed genes at their defaults). InputError
  // when x has the wrong size or a value is NaN or outside its bounds.
  std::map<std::string, double> decode(const Vector& x) const;
  // The decision vector of a full assignment (e.g. a params file); fixed genes are ignored.
  Vector encode(const std::map<std::string, double>& values) const;
  // Canonical text of the space, for the run's configuration in checkpoints: every gene with
  // its value, bounds and free/fixed, and the file it came from (relative to the data root for
  // the spaces gaitlab ships).
  std::string describe() const;
};

}  // namespace gaitlab
