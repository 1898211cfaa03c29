#include "convert.h"

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace rlnav::python {

PyObject* FreshArrayOfType(int type, py::ssize_t rows, py::ssize_t cols) {
  const auto& api = py::detail::npy_api::get();
  Py_intptr_t shape[2] = {rows, cols};
  PyObject* descr = api.PyArray_DescrFromType_(type);
  if (descr == nullptr) throw py::error_already_set();
  // NewFromDescr takes the reference to descr, also when it fails.
  PyObject* a = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, cols < 0 ? 1 : 2, shape,
                                          nullptr, nullptr, 0, nullptr);
  if (a == nullptr) throw py::error_already_set();
  return a;
}

py::array_t<double> CopyVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  auto out = FreshArray<double>(static_cast<py::ssize_t>(v.size()));
  std::memcpy(out.mutable_data(), v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
  return out;
}

py::array_t<double> CopyColumnsAsRows(const Eigen::MatrixXd& m) {
  auto out = FreshArray<double>(m.cols(), m.rows());
  std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

py::array_t<bool> CopyFlags(const Eigen::Array<bool, Eigen::Dynamic, 1>& flags) {
  static_assert(sizeof(bool) == 1);
  auto out = FreshArray<bool>(static_cast<py::ssize_t>(flags.size()));
  std::memcpy(out.mutable_data(), flags.data(), static_cast<std::size_t>(flags.size()));
  return out;
}

std::string ShapeString(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  s += ")";
  return s;
}

Eigen::Map<const Eigen::VectorXd> ActionView(const DoubleArray& action, int expected) {
  if (action.ndim() != 1) {
    throw std::invalid_argument("action: expected a 1-d array of " + std::to_string(expected) +
                                " values, got shape " + ShapeString(action));
  }
  return {action.data(), static_cast<Eigen::Index>(action.shape(0))};
}

py::str ReasonString(TerminationReason reason) {
  static const auto* strings = [] {
    auto* s = new std::array<py::str, 7>;  // leaked on purpose: outlives the interpreter's exit
    for (int r = 0; r < 7; ++r)
      (*s)[r] = py::str(std::string(ToString(TerminationReason(r))));
    return s;
  }();
  return (*strings)[static_cast<std::size_t>(reason)];
}

InfoKeys::InfoKeys(std::span<const std::string> term_names)
    : names_(term_names.begin(), term_names.end()),
      d_min_("d_min"),
      d_goal_("d_goal"),
      reason_("reason"),
      time_("time"),
      step_("step"),
      d_min_mask_("_d_min"),
      d_goal_mask_("_d_goal"),
      reason_mask_("_reason"),
      time_mask_("_time"),
      step_mask_("_step") {
  for (const std::string& name : names_) {
    terms_.emplace_back(name);
    term_masks_.emplace_back("_" + name);
  }
}

bool InfoKeys::Matches(std::span<const std::string> term_names) const {
  if (term_names.size() != names_.size()) return false;
  for (std::size_t j = 0; j < names_.size(); ++j)
    if (term_names[j] != names_[j]) return false;
  return true;
}

py::dict InfoKeys::Dict(const Info& info) const {
  py::dict d;
  for (std::size_t j = 0; j < terms_.size(); ++j)
    d[terms_[j]] = py::float_(info.terms[static_cast<Eigen::Index>(j)]);
  d[d_min_] = py::float_(info.d_min);
  d[d_goal_] = py::float_(info.d_goal);
  d[reason_] = ReasonString(info.reason);
  d[time_] = py::float_(info.time);
  d[step_] = py::int_(info.step);
  return d;
}

py::dict InfoKeys::VectorDict(std::span<const Info> infos) const {
  const VectorInfo v = MakeVector(static_cast<py::ssize_t>(infos.size()));
  FillVector(v, infos);
  return v.dict;
}

InfoKeys::VectorInfo InfoKeys::MakeVector(py::ssize_t n) const {
  if (mask_.size() != n) {
    // Every env reports every key at every step: one all-True mask, read-only, serves every key
    // of every step.
    mask_ = py::array_t<bool>(n);
    std::memset(mask_.mutable_data(), 1, static_cast<std::size_t>(n));
    mask_.attr("flags").attr("writeable") = false;
  }
  VectorInfo v;
  v.columns.reserve(terms_.size() + 3);
  // Keys and masks set with PyDict_SetItem (no error but memory: then it throws).
  auto set = [&](const py::str& key, const py::str& mask_key, const py::handle& a) {
    if (PyDict_SetItem(v.dict.ptr(), key.ptr(), a.ptr()) != 0 ||
        PyDict_SetItem(v.dict.ptr(), mask_key.ptr(), mask_.ptr()) != 0) {
      throw py::error_already_set();
    }
  };
  auto column = [&](const py::str& key, const py::str& mask_key) {
    auto a = FreshArray<double>(n);
    v.columns.push_back(a.mutable_data());
    set(key, mask_key, a);
  };
  for (std::size_t j = 0; j < terms_.size(); ++j)
    column(terms_[j], term_masks_[j]);
  column(d_min_, d_min_mask_);
  column(d_goal_, d_goal_mask_);
  auto reasons =
      py::reinterpret_steal<py::array>(FreshArrayOfType(py::detail::npy_api::NPY_OBJECT_, n));
  v.reasons = static_cast<PyObject**>(reasons.mutable_data());
  set(reason_, reason_mask_, reasons);
  column(time_, time_mask_);
  auto steps = FreshArray<std::int64_t>(n);
  v.steps = steps.mutable_data();
  set(step_, step_mask_, steps);
  return v;
}

void InfoKeys::FillVector(const VectorInfo& v, std::span<const Info> infos) const {
  const std::size_t n = infos.size();
  const std::size_t terms = terms_.size();
  for (std::size_t j = 0; j < terms; ++j) {
    double* p = v.columns[j];
    const auto k = static_cast<Eigen::Index>(j);
    for (std::size_t i = 0; i < n; ++i)
      p[i] = infos[i].terms[k];
  }
  double* d_min = v.columns[terms];
  double* d_goal = v.columns[terms + 1];
  double* time = v.columns[terms + 2];
  for (std::size_t i = 0; i < n; ++i) {
    d_min[i] = infos[i].d_min;
    d_goal[i] = infos[i].d_goal;
    time[i] = infos[i].time;
    v.steps[i] = infos[i].step;
  }
  for (std::size_t i = 0; i < n; ++i) {
    py::str s = ReasonString(infos[i].reason);
    Py_XDECREF(v.reasons[i]);
    v.reasons[i] = s.release().ptr();
  }
}

py::object AsInteger(const py::handle& v) {
  if (PyBool_Check(v.ptr()) || !PyIndex_Check(v.ptr())) return py::object();
  PyObject* index = PyNumber_Index(v.ptr());
  if (index == nullptr) {
    PyErr_Clear();
    return py::object();
  }
  return py::reinterpret_steal<py::object>(index);
}

std::optional<std::uint64_t> SeedArg(const py::handle& seed_arg, const char* what) {
  if (seed_arg.is_none()) return std::nullopt;
  const py::object seed = AsInteger(seed_arg);
  if (!seed) {
    throw py::type_error(std::string(what) + ": expected an int or None, got " +
                         std::string(py::repr(seed_arg)));
  }
  int overflow = 0;
  const long long small = PyLong_AsLongLongAndOverflow(seed.ptr(), &overflow);
  if (overflow == 0) {
    if (small < 0) {
      throw std::invalid_argument(std::string(what) + ": expected an int in [0, 2^64), got " +
                                  std::to_string(small));
    }
    return static_cast<std::uint64_t>(small);
  }
  const unsigned long long big = PyLong_AsUnsignedLongLong(seed.ptr());
  if (big == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    throw std::invalid_argument(std::string(what) + ": expected an int in [0, 2^64), got " +
                                std::string(py::repr(seed)));
  }
  return static_cast<std::uint64_t>(big);
}

void RequireFinite(const DoubleArray& a, const char* what) {
  const double* p = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(p[i])) {
      throw std::invalid_argument(std::string(what) + ": expected finite values, got " +
                                  std::string(py::repr(py::float_(p[i]))) + " at flat index " +
                                  std::to_string(i));
    }
  }
}

}  // namespace rlnav::python
