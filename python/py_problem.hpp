#pragma once
// A problem written in Python, seen by gaitlab as a Problem (docs/python.md):
// an object with `lower`, `upper`, `objectives` and `evaluate(X) -> F` on a whole batch, and
// optionally `name`, `integer`, `variable_names`, `metrics` (then evaluate returns (F, M)),
// `constraints` ("NAME<=V" on an objective or metric), `reference_point`, `deterministic`.
// Its description is read once, at construction (GIL held), so the const accessors never touch
// Python. It is batched(): the Evaluator hands it each batch whole, on one thread, and
// evaluate_batch takes the GIL for the one call to `evaluate`.
#include <pybind11/pybind11.h>

#include <string>
#include <utility>
#include <vector>

#include "core/problem.hpp"

namespace gaitlab::python {

class PyProblem final : public Problem {
 public:
  // InputError naming the attribute when the description is missing or inconsistent.
  explicit PyProblem(pybind11::object object);
  ~PyProblem() override;
  PyProblem(const PyProblem&) = delete;
  PyProblem& operator=(const PyProblem&) = delete;

  std::string name() const override { return name_; }
  std::size_t dimension() const override { return lower_.size(); }
  Vector lower() const override { return lower_; }
  Vector upper() const override { return upper_; }
  std::vector<bool> integer() const override { return integer_; }
  std::vector<std::string> variable_names() const override { return variables_; }
  std::vector<ObjectiveInfo> objectives() const override { return objectives_; }
  std::vector<std::string> metric_names() const override { return metrics_; }
  Vector reference_point() const override { return reference_; }
  // The description, so a resume with a changed problem is refused.
  std::vector<std::pair<std::string, std::string>> settings() const override;
  bool deterministic() const override { return deterministic_; }
  bool batched() const override { return true; }
  Evaluation evaluate(const Vector& x) const override;
  // One call to the object's evaluate with an (n, dimension) float64 array. A row with a
  // non-finite objective is infeasible (its reason names the objective). What the object raises
  // propagates; an answer of the wrong shape is an InputError.
  std::vector<Evaluation> evaluate_batch(const std::vector<Vector>& batch) const override;

  // The object's `constraints`, as `gaitlab optimise --constraint` texts.
  const std::vector<std::string>& constraint_texts() const { return constraints_; }
  // The Python object itself.
  const pybind11::object& object() const { return object_; }

 private:
  pybind11::object object_;
  pybind11::object evaluate_;
  std::string name_, class_;
  Vector lower_, upper_, reference_;
  std::vector<bool> integer_;
  std::vector<std::string> variables_, metrics_, constraints_;
  std::vector<ObjectiveInfo> objectives_;
  bool deterministic_ = true;
};

}  // namespace gaitlab::python
