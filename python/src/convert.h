// Conversions between rlnav's C++ results and Python objects, shared by the bindings: fresh numpy
// arrays copied from C++ buffers (a buffer the C++ side reuses is never handed out), info dicts
// with keys made once, and the action arrays the envs take.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include "rlnav/env/gym.h"
#include "rlnav/run/concurrency.h"

namespace rlnav::python {

namespace py = pybind11;

/// A float64 numpy array accepted from Python: converted (copied) only if it is not already a
/// C-contiguous float64 array.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// FreshArray of NumPy type number `type` (e.g. NPY_OBJECT, whose elements start as NULL).
PyObject* FreshArrayOfType(int type, py::ssize_t rows, py::ssize_t cols = -1);
/// A fresh, uninitialised, C-contiguous array of shape (rows) or (rows, cols), made with NumPy's
/// C API directly: py::array_t's constructor also builds its shape and strides as heap vectors,
/// which on a vector env's step (a dozen arrays) was half the cost of making the outputs.
template <typename T>
py::array_t<T> FreshArray(py::ssize_t rows, py::ssize_t cols = -1) {
  return py::reinterpret_steal<py::array_t<T>>(
      FreshArrayOfType(py::detail::npy_format_descriptor<T>::value, rows, cols));
}

/// A fresh 1-d float64 array holding a copy of `v`.
py::array_t<double> CopyVector(const Eigen::Ref<const Eigen::VectorXd>& v);
/// A fresh (n x size) float64 array holding a copy of the column-major (size x n) `m`: column i
/// becomes row i (the memory layout is the same, so this is one memcpy).
py::array_t<double> CopyColumnsAsRows(const Eigen::MatrixXd& m);
/// A fresh 1-d bool array holding a copy of `flags` (byte-sized bools).
py::array_t<bool> CopyFlags(const Eigen::Array<bool, Eigen::Dynamic, 1>& flags);

/// `action` as a 1-d view on its data; throws std::invalid_argument "action: expected a 1-d
/// array of N values, got shape (...)" if it is not 1-d (the env checks the size and values).
Eigen::Map<const Eigen::VectorXd> ActionView(const DoubleArray& action, int expected);

/// An integer from Python as a Python int: an int or anything with __index__ (numpy's integers),
/// not a bool or a float. Null (no exception set) if `v` is none of those.
py::object AsInteger(const py::handle& v);

/// A seed from Python: None is nullopt; an int in [0, 2^64) its value. Throws py::type_error for
/// anything else ("seed: expected an int or None, got 1.5") and std::invalid_argument for an int
/// out of range ("seed: expected an int in [0, 2^64), got 2**70's value"), naming `what`.
std::optional<std::uint64_t> SeedArg(const py::handle& seed, const char* what = "seed");

/// Throws std::invalid_argument "`what`: expected finite values, got nan at index 3" if `a` holds
/// a NaN or an infinity (a policy, the encoder and the shield would turn it into NaN or [0, 0]).
void RequireFinite(const DoubleArray& a, const char* what);

/// "(2, 3)": a numpy shape as Python prints it.
std::string ShapeString(const py::array& a);

/// The keys of an env's info dict, made once per env: every reward term by name, then "d_min",
/// "d_goal", "reason", "time", "step".
class InfoKeys {
 public:
  explicit InfoKeys(std::span<const std::string> term_names);
  /// The info dict of one env: {term: float, ..., "d_min": float, "d_goal": float,
  /// "reason": str, "time": float, "step": int}.
  py::dict Dict(const Info& info) const;
  /// Gymnasium's vector-info form of `infos` (one per env): every key maps to an (N) array
  /// (float64, int64 for "step", object for "reason") and "_<key>" to an (N) bool mask, all True
  /// (every env reports every key at every step). The masks are one read-only array, the same
  /// object at every step.
  py::dict VectorDict(std::span<const Info> infos) const;

  /// VectorDict in two parts, so that a vector env can make the dict and its arrays while its
  /// envs step (VectorEnv::Step's `alongside`) and fill them after: MakeVector makes the dict of
  /// `n` envs with uninitialised arrays, FillVector writes `infos` (n of them) into it.
  struct VectorInfo {
    py::dict dict;
    std::vector<double*> columns;  // the float64 arrays' data: terms, d_min, d_goal, time
    std::int64_t* steps = nullptr;
    PyObject** reasons = nullptr;  // the object array's data ("reason")
  };
  VectorInfo MakeVector(py::ssize_t n) const;
  void FillVector(const VectorInfo& v, std::span<const Info> infos) const;
  /// True if `term_names` are the names these keys were made for.
  bool Matches(std::span<const std::string> term_names) const;

 private:
  std::vector<std::string> names_;
  std::vector<py::str> terms_;
  std::vector<py::str> term_masks_;
  py::str d_min_, d_goal_, reason_, time_, step_;
  py::str d_min_mask_, d_goal_mask_, reason_mask_, time_mask_, step_mask_;
  mutable py::array_t<bool> mask_{py::array_t<bool>(0)};  // made at the first VectorDict
};

/// The Python string of a termination reason ("success", "time_limit", ...), made once.
py::str ReasonString(TerminationReason reason);

}  // namespace rlnav::python
