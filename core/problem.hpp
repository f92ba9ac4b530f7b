#pragma once
// The problem interface every optimiser searches: a box-bounded decision vector (with integer
// flags) mapped to objective values. Problems evaluate one vector at a time and must be safe to
// call from several threads at once (const, no shared mutable state); core/evaluator.hpp is the
// only place that runs them in parallel. A batched() problem (a Python one) is the exception:
// it gets whole batches, on one thread.
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace gaitlab {

enum class Sense { minimise, maximise };

struct ObjectiveInfo {
  std::string name;  // e.g. "speed"
  Sense sense;       // what "better" means
  std::string unit;  // SI unit, e.g. "m/s"
};

using Vector = std::vector<double>;

// A bound on one objective or metric of an evaluation, in that value's own unit:
// value <= bound (upper) or value >= bound. core/constrained_problem.hpp turns a list of them
// into Evaluation::feasible / violation.
struct Constraint {
  std::string name;        // the objective's or metric's name, e.g. "rotation", "slip_ratio"
  bool on_metric = false;  // false: Evaluation::objectives[index]; true: Evaluation::metrics[index]
  std::size_t index = 0;
  bool upper = true;   // true: value <= bound; false: value >= bound
  double bound = 0.0;  // in the value's unit
};

struct Evaluation {
  Vector objectives;       // raw values, in the problem's declared senses and units
  bool feasible = true;    // false: the decision vector failed (e.g. robot fell, NaN)
  std::string reason;      // why infeasible; empty when feasible
  double violation = 0.0;  // >= 0, amount of constraint violation (Deb 2002 constraint-domination)
  Vector metrics;          // extra named figures recorded alongside (Problem::metric_names)
};

// One axis of the space in which fronts are compared (indicators, the experiment, the table): an
// objective or a metric of an Evaluation, made a minimised figure.
struct IndicatorAxis {
  std::string name;          // the column's name: neg_<figure> for a negated one
  bool from_metric = false;  // true: Evaluation::metrics[index]; false: objectives[index]
  std::size_t index = 0;
  bool negate = false;    // a maximised figure
  bool absolute = false;  // |x| before negating (a signed drift)

  double value(const Evaluation& e) const {
    double x = from_metric ? e.metrics.at(index) : e.objectives.at(index);
    if (absolute) x = std::fabs(x);
    return negate ? -x : x;
  }
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::string name() const = 0;
  virtual std::size_t dimension() const = 0;
  virtual Vector lower() const = 0;
  virtual Vector upper() const = 0;
  // true where the gene is an integer; optimisers must keep those genes integral.
  virtual std::vector<bool> integer() const { return std::vector<bool>(dimension(), false); }
  // Gene names for output files; default x0, x1, ...
  virtual std::vector<std::string> variable_names() const {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < dimension(); ++i) {
      std::string n = "x";  // built in two steps: GCC 12 warns (-Wrestrict) on "x" + to_string
      n += std::to_string(i);
      names.push_back(n);
    }
    return names;
  }
  virtual std::vector<ObjectiveInfo> objectives() const = 0;
  // Names (with units, e.g. "slip_ratio", "forward_m") of Evaluation::metrics; optimisers ignore
  // them, output files record them. A metric named "fitness" is the thesis's scalar fitness.
  virtual std::vector<std::string> metric_names() const { return {}; }
  // The space runs on this problem are compared in, whatever objectives a run optimised. Default:
  // every objective, maximised ones negated. A problem whose variants optimise different
  // objectives (a gait's scalar fitness or its four figures) names fixed axes, so every run on it
  // is measured alike.
  virtual std::vector<IndicatorAxis> indicator_space() const;  // core/problem.cpp
  // The conventional hypervolume reference point in the minimised space (see minimised()), for
  // problems that have one (ZDT/DTLZ: 1.1 per objective); empty when there is none.
  virtual Vector reference_point() const { return {}; }
  // A point optimisers may start from (the default walk, say); empty when there is none.
  virtual Vector default_point() const { return {}; }
  // The constraints its evaluations are judged by (feasible only when all hold); none by default.
  virtual std::vector<Constraint> constraints() const { return {}; }
  // Settings beyond name() and objectives() that shape the evaluations (parameter space,
  // rollout length, ...) as (key, value) text pairs; a run's stored configuration includes them.
  virtual std::vector<std::pair<std::string, std::string>> settings() const { return {}; }
  // The text of a file that describes point x for users (a gait's walk-parameters TOML, loadable
  // by `gaitlab walk --params`), `comment` as its leading comment lines; empty when the problem
  // has no point files.
  virtual std::string point_file(const Vector& /*x*/, const std::string& /*comment*/) const {
    return {};
  }
  // The point a file written by point_file (or edited by hand) gives; empty when the problem has
  // no point files. InputError naming the file when it is not one of this problem's.
  virtual Vector read_point_file(const std::string& /*path*/) const { return {}; }
  // True when evaluate(x) always returns the same Evaluation for bitwise the same x (every
  // built-in problem: seeded rollouts, closed-form benchmarks). The Evaluator's per-run cache
  // answers repeated points only for such problems; a noisy problem returns false.
  virtual bool deterministic() const { return true; }
  // Thread-safe single evaluation.
  virtual Evaluation evaluate(const Vector& x) const = 0;
  // True for a problem that evaluates a whole batch in one call and must not be called from
  // several threads (a Python problem: one call per batch, holding the GIL). The Evaluator then
  // calls evaluate_batch once per batch, on its caller's thread, and never evaluate().
  virtual bool batched() const { return false; }
  // One Evaluation per point of `batch`, in order. A batched problem that throws fails the
  // whole batch: the exception reaches the Evaluator's caller. Default: evaluate() per point.
  virtual std::vector<Evaluation> evaluate_batch(const std::vector<Vector>& batch) const {
    std::vector<Evaluation> out;
    out.reserve(batch.size());
    for (const Vector& x : batch) out.push_back(evaluate(x));
    return out;
  }
};

// Objective vector turned into "smaller is better" in every component (maximised ones negated).
inline Vector minimised(const Evaluation& e, const std::vector<ObjectiveInfo>& info) {
  Vector out(e.objectives.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = info[i].sense == Sense::maximise ? -e.objectives[i] : e.objectives[i];
  return out;
}

struct Individual {
  Vector x;
  Evaluation eval;
};
using Population = std::vector<Individual>;

}  // namespace gaitlab
