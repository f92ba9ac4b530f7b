#include "python/py_problem.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/names.hpp"

namespace py = pybind11;

namespace gaitlab::python {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// obj.<key>, called when it is a method; None when absent.
py::object attribute(const py::object& obj, const char* key) {
  if (!py::hasattr(obj, key)) return py::none();
  py::object v = obj.attr(key);
  if (PyCallable_Check(v.ptr())) v = v();
  return v;
}

std::string type_name(const py::object& obj) {
  return py::str(py::type::of(obj).attr("__name__"));
}

Vector vector_of(const py::object& v, const std::string& what) {
  Array a;
  try {
    a = Array::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1) throw InputError(what + " must be a 1-D sequence of numbers");
  return Vector(a.data(), a.data() + a.shape(0));
}

Sense sense_of(const std::string& s, const std::string& what) {
  if (s == "min" || s == "minimise" || s == "minimize") return Sense::minimise;
  if (s == "max" || s == "maximise" || s == "maximize") return Sense::maximise;
  throw InputError(what + ": sense '" + s + "' is not min or max");
}

std::string list(const Vector& v) {
  std::string out;
  for (double x : v) {
    if (!out.empty()) out += ',';
    out += format_double(x);
  }
  return out;
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// `v` as an (n, m) matrix (an (n,) vector when m == 1); `what` names it in errors.
Array matrix_of(const py::object& v, std::size_t n, std::size_t m, const std::string& what) {
  Array a;
  try {
    a = Array::ensure(v);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw InputError(what + " is not an array of numbers");
  const bool ok = (a.ndim() == 2 && static_cast<std::size_t>(a.shape(0)) == n &&
                   static_cast<std::size_t>(a.shape(1)) == m) ||
                  (a.ndim() == 1 && m == 1 && static_cast<std::size_t>(a.shape(0)) == n);
  if (!ok)
    throw InputError(what + " has shape " + shape_text(a) + "; expected (" + std::to_string(n) +
                     ", " + std::to_string(m) + ") for a batch of " + std::to_string(n));
  return a;
}

}  // namespace

PyProblem::PyProblem(py::object object) : object_(std::move(object)) {
  const std::string cls = type_name(object_);
  class_ = cls;
  py::object v = attribute(object_, "name");
  name_ = v.is_none() ? cls : py::str(v).cast<std::string>();
  const std::string what = "problem '" + name_ + "'";
  if (name_.empty()) throw InputError("problem of class " + cls + ": name is empty");
  check_name(name_, "problem name");
  for (const char* key : {"lower", "upper", "objectives"})
    if (attribute(object_, key).is_none())
      throw InputError(what + " has no '" + key + "' (needs lower, upper, objectives, evaluate)");
  lower_ = vector_of(attribute(object_, "lower"), what + ": lower");
  upper_ = vector_of(attribute(object_, "upper"), what + ": upper");
  if (lower_.empty()) throw InputError(what + ": lower is empty (no decision variables)");
  if (upper_.size() != lower_.size())
    throw InputError(what + ": lower has " + std::to_string(lower_.size()) + " values, upper " +
                     std::to_string(upper_.size()));
  for (std::size_t i = 0; i < lower_.size(); ++i)
    if (!std::isfinite(lower_[i]) || !std::isfinite(upper_[i]) || lower_[i] > upper_[i])
      throw InputError(what + ": bounds of variable " + std::to_string(i) + " are [" +
                       format_double(lower_[i]) + ", " + format_double(upper_[i]) +
                       "]; they must be finite with lower <= upper");

  for (py::handle o : attribute(object_, "objectives")) {
    ObjectiveInfo info{"", Sense::minimise, "-"};
    if (py::isinstance<py::str>(o)) {
      // "f1", "f1:min", "speed:max"
      const std::string s = o.cast<std::string>();
      const auto colon = s.find(':');
      info.name = s.substr(0, colon);
      if (colon != std::string::npos) info.sense = sense_of(s.substr(colon + 1), what);
    } else {
      // (name, sense) or (name, sense, unit)
      const auto t = py::reinterpret_borrow<py::sequence>(o);
      if (t.size() < 2 || t.size() > 3)
        throw InputError(what + ": an objective is a name or (name, sense[, unit])");
      info.name = t[0].cast<std::string>();
      info.sense = sense_of(t[1].cast<std::string>(), what);
      if (t.size() == 3) info.unit = t[2].cast<std::string>();
    }
    if (info.name.empty()) throw InputError(what + ": an objective has an empty name");
    objectives_.push_back(info);
  }
  if (objectives_.empty()) throw InputError(what + ": objectives is empty");
  {
    std::vector<std::string> names;
    for (const auto& o : objectives_) {
      names.push_back(o.name);
      check_unit(o.unit, what + ": objective " + o.name);
    }
    check_objective_names(names, what + ": objective");
  }

  v = attribute(object_, "integer");
  if (v.is_none()) {
    integer_.assign(lower_.size(), false);
  } else {
    integer_ = v.cast<std::vector<bool>>();
    if (integer_.size() != lower_.size())
      throw InputError(what + ": integer has " + std::to_string(integer_.size()) + " flags for " +
                       std::to_string(lower_.size()) + " variables");
  }
  v = attribute(object_, "variable_names");
  variables_ = v.is_none() ? Problem::variable_names() : v.cast<std::vector<std::string>>();
  if (variables_.size() != lower_.size())
    throw InputError(what + ": variable_names has " + std::to_string(variables_.size()) +
                     " names for " + std::to_string(lower_.size()) + " variables");
  check_names(variables_, what + ": variable");
  v = attribute(object_, "metrics");
  if (!v.is_none()) metrics_ = v.cast<std::vector<std::string>>();
  check_names(metrics_, what + ": metric");
  v = attribute(object_, "constraints");
  if (!v.is_none()) constraints_ = v.cast<std::vector<std::string>>();
  v = attribute(object_, "reference_point");
  if (!v.is_none()) {
    reference_ = vector_of(v, what + ": reference_point");
    if (reference_.size() != objectives_.size())
      throw InputError(what + ": reference_point has " + std::to_string(reference_.size()) +
                       " values for " + std::to_string(objectives_.size()) + " objectives");
  }
  v = attribute(object_, "deterministic");
  if (!v.is_none()) deterministic_ = v.cast<bool>();
  if (!py::hasattr(object_, "evaluate") || !PyCallable_Check(object_.attr("evaluate").ptr()))
    throw InputError(what + " has no evaluate(X) method");
  evaluate_ = object_.attr("evaluate");
}

PyProblem::~PyProblem() {
  py::gil_scoped_acquire gil;  // the last reference may go from a thread without it
  evaluate_ = py::object();
  object_ = py::object();
}

std::vector<std::pair<std::string, std::string>> PyProblem::settings() const {
  std::string objectives, integer, metrics;
  for (const auto& o : objectives_)
    objectives += (objectives.empty() ? "" : ",") + o.name + ":" +
                  (o.sense == Sense::maximise ? "max" : "min") + ":" + o.unit;
  for (bool b : integer_) integer += b ? '1' : '0';
  for (const auto& m : metrics_) metrics += (metrics.empty() ? "" : ",") + m;
  return {{"python_class", class_}, {"lower", list(lower_)},          {"upper", list(upper_)},
          {"integer", integer},     {"objective_senses", objectives}, {"metrics", metrics}};
}

Evaluation PyProblem::evaluate(const Vector& x) const {
  return evaluate_batch({x}).front();
}

std::vector<Evaluation> PyProblem::evaluate_batch(const std::vector<Vector>& batch) const {
  const std::size_t n = batch.size(), d = lower_.size(), m = objectives_.size(),
                    k = metrics_.size();
  const std::string what = "problem '" + name_ + "': evaluate";
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C between batches
  py::array_t<double> X({n, d});
  double* p = X.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    if (batch[i].size() != d)
      throw InputError(what + ": a point has " + std::to_string(batch[i].size()) +
                       " variables, not " + std::to_string(d));
    std::memcpy(p + i * d, batch[i].data(), d * sizeof(double));
  }
  X.attr("setflags")(py::arg("write") = false);  // the optimiser's points, not the problem's
  py::object answer = evaluate_(X);
  py::object f = answer, mm = py::none();
  if (k > 0) {
    if (!py::isinstance<py::tuple>(answer) || py::len(answer) != 2)
      throw InputError(what + " must return (F, M): the problem declares metrics");
    f = answer[py::int_(0)];
    mm = answer[py::int_(1)];
  }
  const Array F = matrix_of(f, n, m, what + "'s F");
  Array M;
  if (k > 0) M = matrix_of(mm, n, k, what + "'s M");
  std::vector<Evaluation> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    Evaluation& e = out[i];
    e.objectives.assign(F.data() + i * m, F.data() + (i + 1) * m);
    if (k > 0) e.metrics.assign(M.data() + i * k, M.data() + (i + 1) * k);
    for (std::size_t j = 0; j < m; ++j)
      if (!std::isfinite(e.objectives[j])) {
        // As the Evaluator marks a point whose evaluation failed.
        e.feasible = false;
        e.reason = "objective " + objectives_[j].name + " is not finite";
        e.violation = 1.0;
        e.objectives.assign(m, 0.0);
        break;
      }
  }
  return out;
}

}  // namespace gaitlab::python
