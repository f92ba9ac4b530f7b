#pragma once
// One constraint model for every optimiser: a Problem wrapper that evaluates the inner problem and
// judges each evaluation by a list of constraints on its objectives or metrics.
//
// For constraint c with bound b_c, let g_c be how far the value is on the wrong side (value - b_c
// for value <= b_c, b_c - value for value >= b_c; g_c <= 0 means met) and s_c = |b_c|, or 1 when
// b_c = 0 (the value's own unit). Then
//   violation = sum over broken constraints of g_c / (g_c + s_c)        (each term in (0, 1))
// and the evaluation is feasible exactly when the inner problem says so and no constraint is
// broken. An evaluation the inner problem rejects (the robot fell, invalid parameters) or whose
// constrained value is not finite gets violation C + its own violation (C = the number of
// constraints), so it ranks behind every evaluation that only breaks constraints. Optimisers then
// rank by Deb's constraint-domination (feasible first, infeasible by violation).
#include <memory>
#include <string>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab {

// Parses "NAME<=VALUE" or "NAME>=VALUE"; NAME is one of the problem's objectives, else one of its
// metric_names(). InputError naming `flag`, the text and the valid names otherwise.
Constraint parse_constraint(const Problem& problem, const std::string& text,
                            const std::string& flag = "--constraint");
// "rotation<=4.8228": round-trips through parse_constraint (shortest exact double).
std::string constraint_text(const Constraint& c);
// g_c above; NaN when the value is missing or not finite.
double constraint_gap(const Constraint& c, const Evaluation& e);
// True when `e` has no usable values to judge (the inner problem rejected it): with the wrapper's
// violation scale, !feasible and violation >= C.
bool evaluation_failed(const Problem& problem, const Evaluation& e);

class ConstrainedProblem : public Problem {
 public:
  // InputError when a constraint's index does not fit `inner` or its bound is not finite.
  ConstrainedProblem(std::shared_ptr<const Problem> inner, std::vector<Constraint> constraints);

  std::string name() const override { return inner_->name(); }
  std::size_t dimension() const override { return inner_->dimension(); }
  Vector lower() const override { return inner_->lower(); }
  Vector upper() const override { return inner_->upper(); }
  std::vector<bool> integer() const override { return inner_->integer(); }
  std::vector<std::string> variable_names() const override { return inner_->variable_names(); }
  std::vector<ObjectiveInfo> objectives() const override { return inner_->objectives(); }
  std::vector<std::string> metric_names() const override { return inner_->metric_names(); }
  Vector default_point() const override { return inner_->default_point(); }
  Vector reference_point() const override { return inner_->reference_point(); }
  std::vector<Constraint> constraints() const override { return constraints_; }
  std::vector<std::pair<std::string, std::string>> settings() const override {
    return inner_->settings();
  }
  std::string point_file(const Vector& x, const std::string& comment) const override {
    return inner_->point_file(x, comment);
  }
  Vector read_point_file(const std::string& path) const override {
    return inner_->read_point_file(path);
  }
  bool deterministic() const override { return inner_->deterministic(); }
  Evaluation evaluate(const Vector& x) const override;
  bool batched() const override { return inner_->batched(); }
  std::vector<Evaluation> evaluate_batch(const std::vector<Vector>& batch) const override;

  const Problem& inner() const { return *inner_; }

 private:
  // The inner problem's evaluation judged by the constraints.
  Evaluation judge(Evaluation e) const;
  std::shared_ptr<const Problem> inner_;
  std::vector<Constraint> constraints_;
};

}  // namespace gaitlab
