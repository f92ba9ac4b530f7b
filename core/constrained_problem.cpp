#include "core/constrained_problem.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <utility>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace gaitlab {

Constraint parse_constraint(const Problem& problem, const std::string& text,
                            const std::string& flag) {
  const std::string where = flag + " '" + text + "': ";
  std::size_t at = text.find("<=");
  bool upper = true;
  if (at == std::string::npos) {
    at = text.find(">=");
    upper = false;
  }
  if (at == std::string::npos || at == 0)
    throw InputError(where + "expected NAME<=VALUE or NAME>=VALUE");
  Constraint c;
  c.name = text.substr(0, at);
  c.upper = upper;
  const std::string value = text.substr(at + 2);
  char* end = nullptr;
  errno = 0;
  c.bound = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE ||
      !std::isfinite(c.bound))
    throw InputError(where + "'" + value + "' is not a finite number");
  const auto objectives = problem.objectives();
  for (std::size_t i = 0; i < objectives.size(); ++i)
    if (objectives[i].name == c.name) {
      c.index = i;
      return c;
    }
  const auto metrics = problem.metric_names();
  for (std::size_t i = 0; i < metrics.size(); ++i)
    if (metrics[i] == c.name) {
      c.index = i;
      c.on_metric = true;
      return c;
    }
  // Each name once: the gait problem's fitness is both an objective and a metric.
  std::vector<std::string> names;
  for (const auto& o : objectives) names.push_back(o.name);
  for (const auto& m : metrics)
    if (std::find(names.begin(), names.end(), m) == names.end()) names.push_back(m);
  std::string valid;
  for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError(where + "'" + c.name + "' is neither an objective nor a metric of '" +
                   problem.name() + "' (valid: " + valid + ")");
}

std::string constraint_text(const Constraint& c) {
  return c.name + (c.upper ? "<=" : ">=") + format_double(c.bound);
}

double constraint_gap(const Constraint& c, const Evaluation& e) {
  const Vector& values = c.on_metric ? e.metrics : e.objectives;
  if (c.index >= values.size() || !std::isfinite(values[c.index])) return std::nan("");
  return c.upper ? values[c.index] - c.bound : c.bound - values[c.index];
}

bool evaluation_failed(const Problem& problem, const Evaluation& e) {
  return !e.feasible && e.violation >= static_cast<double>(problem.constraints().size());
}

ConstrainedProblem::ConstrainedProblem(std::shared_ptr<const Problem> inner,
                                       std::vector<Constraint> constraints)
    : inner_(std::move(inner)), constraints_(std::move(constraints)) {
  const std::size_t m = inner_->objectives().size(), k = inner_->metric_names().size();
  for (const Constraint& c : constraints_) {
    if (c.index >= (c.on_metric ? k : m))
      throw InputError("constraint '" + constraint_text(c) + "': index " + std::to_string(c.index) +
                       " does not fit '" + inner_->name() + "'");
    if (!std::isfinite(c.bound))
      throw InputError("constraint '" + constraint_text(c) + "': the bound must be finite");
  }
}

Evaluation ConstrainedProblem::evaluate(const Vector& x) const {
  const double failed = static_cast<double>(constraints_.size());
  Evaluation e;
  try {
    e = inner_->evaluate(x);
  } catch (const std::exception& err) {  // as core/evaluator.cpp does, on this scale
    e = Evaluation{};
    e.objectives.assign(inner_->objectives().size(), 0.0);
    e.metrics.assign(inner_->metric_names().size(), 0.0);
    e.feasible = false;
    e.reason = err.what();
    e.violation = failed + 1.0;
    return e;
  }
  return judge(std::move(e));
}

std::vector<Evaluation> ConstrainedProblem::evaluate_batch(const std::vector<Vector>& batch) const {
  std::vector<Evaluation> out = inner_->evaluate_batch(batch);
  for (Evaluation& e : out) e = judge(std::move(e));
  return out;
}

Evaluation ConstrainedProblem::judge(Evaluation e) const {
  const double failed = static_cast<double>(constraints_.size());
  if (!e.feasible) {
    e.violation = failed + (std::isfinite(e.violation) && e.violation > 0 ? e.violation : 0.0);
    return e;
  }
  double violation = 0.0;
  std::string broken;
  for (const Constraint& c : constraints_) {
    const double g = constraint_gap(c, e);
    if (std::isnan(g)) {
      e.feasible = false;
      e.reason = constraint_text(c) + ": the value is not finite";
      e.violation = failed + 1.0;
      return e;
    }
    if (g <= 0.0) continue;
    const double scale = c.bound != 0.0 ? std::abs(c.bound) : 1.0;
    violation += g / (g + scale);
    const Vector& values = c.on_metric ? e.metrics : e.objectives;
    if (!broken.empty()) broken += "; ";
    broken += "breaks " + constraint_text(c) + " (" + format_double(values[c.index]) + ")";
  }
  if (!broken.empty()) {
    e.feasible = false;
    e.reason = broken;
    e.violation = std::max(violation, std::numeric_limits<double>::min());  // > 0 when broken
  }
  return e;
}

}  // namespace gaitlab
