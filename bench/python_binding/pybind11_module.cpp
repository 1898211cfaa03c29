// The binding-overhead benchmark bound with pybind11 (see step_shape.h and run.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <vector>

#include "step_shape.h"

namespace py = pybind11;
using rlnav::bench::StepShape;

namespace {

using Action = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> CopyObservation(const StepShape& env) {
  py::array_t<double> out(rlnav::bench::kObservationSize);
  std::copy(env.observation.begin(), env.observation.end(), out.mutable_data());
  return out;
}

py::dict Info(const StepShape& env) {
  py::dict info;
  for (int j = 0; j < rlnav::bench::kNumTerms; ++j)
    info[rlnav::bench::kTermNames[j].c_str()] = env.terms[j];
  info["d_min"] = env.d_min;
  info["reason"] = env.terminated ? "success" : "none";
  return info;
}

// The same dict with its keys made once (interned Python strings), as a real binding would.
py::dict CachedInfo(const StepShape& env) {
  static const auto* keys = [] {
    auto* k = new std::vector<py::object>;
    for (const std::string& name : rlnav::bench::kTermNames)
      k->push_back(py::str(name.c_str()));
    k->push_back(py::str("d_min"));
    k->push_back(py::str("reason"));
    k->push_back(py::str("success"));
    k->push_back(py::str("none"));
    return k;
  }();
  py::dict info;
  for (int j = 0; j < rlnav::bench::kNumTerms; ++j)
    info[(*keys)[j]] = env.terms[j];
  info[(*keys)[6]] = env.d_min;
  info[(*keys)[7]] = env.terminated ? (*keys)[8] : (*keys)[9];
  return info;
}

}  // namespace

PYBIND11_MODULE(pybind11_step, m) {
  py::class_<StepShape>(m, "StepShape")
      .def(py::init<>())
      .def("noop", [](StepShape&) {})
      .def("observation", [](StepShape& env) { return CopyObservation(env); })
      .def("info", [](StepShape& env) { return Info(env); })
      .def("release", [](StepShape&) { py::gil_scoped_release release; })
      .def("action",
           [](StepShape& env, const Action& action) {
             env.Step(action.data(), static_cast<long>(action.shape(0)));
           })
      .def("cached_info", [](StepShape& env) { return CachedInfo(env); })
      .def("step", [](StepShape& env, const Action& action) {
        if (action.ndim() != 1) throw std::invalid_argument("action: expected a 1-d array");
        {
          py::gil_scoped_release release;
          env.Step(action.data(), static_cast<long>(action.shape(0)));
        }
        return py::make_tuple(CopyObservation(env), env.reward, env.terminated, env.truncated,
                              CachedInfo(env));
      });
}
