#include "convert.h"

#include <array>
#include <cstring>
#include <stdexcept>

namespace rlnav::python {

py::array_t<double> CopyVector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::memcpy(out.mutable_data(), v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
  return out;
}

py::array_t<double> CopyColumnsAsRows(const Eigen::MatrixXd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.cols()), static_cast<py::ssize_t>(m.rows())});
  std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

py::array_t<bool> CopyFlags(const Eigen::Array<bool, Eigen::Dynamic, 1>& flags) {
  static_assert(sizeof(bool) == 1);
  py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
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
  const auto n = static_cast<py::ssize_t>(infos.size());
  if (mask_.size() != n) {
    // Every env reports every key at every step: one all-True mask, read-only, serves every key
    // of every step.
    mask_ = py::array_t<bool>(n);
    std::memset(mask_.mutable_data(), 1, static_cast<std::size_t>(n));
    mask_.attr("flags").attr("writeable") = false;
  }
  const py::array_t<bool>& mask = mask_;
  py::dict d;
  auto column = [&](const py::str& key, const py::str& mask_key, auto value) {
    py::array_t<double> a(n);
    double* p = a.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i)
      p[i] = value(infos[static_cast<std::size_t>(i)]);
    d[key] = a;
    d[mask_key] = mask;
  };
  for (std::size_t j = 0; j < terms_.size(); ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    column(terms_[j], term_masks_[j], [k](const Info& info) { return info.terms[k]; });
  }
  column(d_min_, d_min_mask_, [](const Info& info) { return info.d_min; });
  column(d_goal_, d_goal_mask_, [](const Info& info) { return info.d_goal; });
  static const auto* object_dtype = new py::dtype("O");  // leaked: outlives the interpreter
  py::array reasons(*object_dtype, std::vector<py::ssize_t>{n});
  auto** objects = static_cast<PyObject**>(reasons.mutable_data());
  for (py::ssize_t i = 0; i < n; ++i) {
    py::str s = ReasonString(infos[static_cast<std::size_t>(i)].reason);
    Py_XDECREF(objects[i]);
    objects[i] = s.release().ptr();
  }
  d[reason_] = reasons;
  d[reason_mask_] = mask;
  column(time_, time_mask_, [](const Info& info) { return info.time; });
  py::array_t<std::int64_t> steps(n);
  for (py::ssize_t i = 0; i < n; ++i)
    steps.mutable_data()[i] = infos[static_cast<std::size_t>(i)].step;
  d[step_] = steps;
  d[step_mask_] = mask;
  return d;
}

}  // namespace rlnav::python
