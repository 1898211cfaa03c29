// The binding-overhead benchmark bound with nanobind (see step_shape.h and run.py).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <algorithm>
#include <vector>

#include "step_shape.h"

namespace nb = nanobind;
using rlnav::bench::StepShape;

namespace {

using Action = nb::ndarray<const double, nb::numpy, nb::ndim<1>, nb::c_contig>;
using Observation = nb::ndarray<nb::numpy, double, nb::shape<-1>>;

// A fresh numpy array holding a copy of the observation (what the real binding hands out).
Observation CopyObservation(const StepShape& env) {
  auto* data = new double[rlnav::bench::kObservationSize];
  std::copy(env.observation.begin(), env.observation.end(), data);
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Observation(data, {static_cast<size_t>(rlnav::bench::kObservationSize)}, owner);
}

nb::dict Info(const StepShape& env) {
  nb::dict info;
  for (int j = 0; j < rlnav::bench::kNumTerms; ++j)
    info[rlnav::bench::kTermNames[j].c_str()] = env.terms[j];
  info["d_min"] = env.d_min;
  info["reason"] = env.terminated ? "success" : "none";
  return info;
}

// The same dict with its keys made once (interned Python strings), as a real binding would.
nb::dict CachedInfo(const StepShape& env) {
  static const auto* keys = [] {
    auto* k = new std::vector<nb::object>;
    for (const std::string& name : rlnav::bench::kTermNames)
      k->push_back(nb::str(name.c_str()));
    k->push_back(nb::str("d_min"));
    k->push_back(nb::str("reason"));
    k->push_back(nb::str("success"));
    k->push_back(nb::str("none"));
    return k;
  }();
  nb::dict info;
  for (int j = 0; j < rlnav::bench::kNumTerms; ++j)
    info[(*keys)[j]] = env.terms[j];
  info[(*keys)[6]] = env.d_min;
  info[(*keys)[7]] = env.terminated ? (*keys)[8] : (*keys)[9];
  return info;
}

}  // namespace

NB_MODULE(nanobind_step, m) {
  nb::class_<StepShape>(m, "StepShape")
      .def(nb::init<>())
      .def("noop", [](StepShape&) {})
      .def("observation", [](StepShape& env) { return CopyObservation(env); })
      .def("info", [](StepShape& env) { return Info(env); })
      .def("release", [](StepShape&) { nb::gil_scoped_release release; })
      .def("action",
           [](StepShape& env, Action action) {
             env.Step(action.data(), static_cast<long>(action.shape(0)));
           })
      .def("cached_info", [](StepShape& env) { return CachedInfo(env); })
      .def("step", [](StepShape& env, Action action) {
        {
          nb::gil_scoped_release release;
          env.Step(action.data(), static_cast<long>(action.shape(0)));
        }
        return nb::make_tuple(CopyObservation(env), env.reward, env.terminated, env.truncated,
                              CachedInfo(env));
      });
}
