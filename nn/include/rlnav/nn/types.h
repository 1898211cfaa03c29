#pragma once

#include <string>

#include <Eigen/Core>

namespace rlnav::nn {

/// Index type for sizes and shapes (Eigen's signed index).
using Index = Eigen::Index;

/// Dynamic column-major matrix. Batches are (features x batch): column b is sample b.
template <typename T>
using Matrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;

/// Dynamic column vector, (n x 1).
template <typename T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// One trainable tensor and its gradient, both of the same (rows x cols) shape.
/// `grad` is accumulated by Backward and cleared by ZeroGrad; optimisers read it and update
/// `value`.
template <typename T>
struct Parameter {
  /// Name unique within its network, e.g. "2.dense.weight" (layer index, layer kind, tensor).
  std::string name;
  /// Current value, (rows x cols).
  Matrix<T> value;
  /// Gradient of the loss w.r.t. `value`, same shape as `value`.
  Matrix<T> grad;
};

}  // namespace rlnav::nn
