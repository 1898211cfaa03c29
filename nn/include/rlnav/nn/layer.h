#pragma once

#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "rlnav/nn/types.h"

namespace rlnav::nn {

/// Per-call state of one layer: whatever Forward caches for Backward, plus scratch buffers.
/// Its contents are layer-defined. Buffers keep their capacity, so repeated calls with the same
/// batch size do not allocate. One cache per concurrent use (e.g. acting at batch 1 and training
/// at batch 512 each keep their own), so a layer's parameters can be shared by several callers.
template <typename T>
struct LayerCache {
  /// Layer-defined buffers; sized by the layer on first use.
  std::vector<Matrix<T>> buffers;
};

/// A differentiable map y = f(x; θ) applied column-wise to a batch.
/// x is (input_size() x batch), y is (output_size() x batch).
template <typename T>
class Layer {
 public:
  virtual ~Layer() = default;

  /// Number of input rows expected by Forward.
  virtual Index input_size() const = 0;
  /// Number of output rows produced by Forward.
  virtual Index output_size() const = 0;
  /// Short lower-case kind used in parameter names and messages: "dense", "relu", "lstm", ...
  virtual std::string_view kind() const = 0;

  /// Computes y (output_size() x batch) from x (input_size() x batch) and fills `cache` with what
  /// Backward needs. `y` is resized; throws std::invalid_argument if x has the wrong row count.
  virtual void Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& cache) const = 0;

  /// Given the x and y of the last Forward with `cache` and dy = dL/dy (output_size() x batch),
  /// ADDS dL/dθ to every parameter's grad and writes dx = dL/dx (input_size() x batch).
  virtual void Backward(const Matrix<T>& x, const Matrix<T>& y, const Matrix<T>& dy, Matrix<T>& dx,
                        LayerCache<T>& cache) = 0;

  /// The layer's trainable tensors (empty for activations), in a fixed order.
  virtual std::span<Parameter<T>> parameters() = 0;
  /// Read-only view of parameters().
  virtual std::span<const Parameter<T>> parameters() const = 0;

  /// Deep copy: same shape and parameter values (gradients copied too).
  virtual std::unique_ptr<Layer<T>> Clone() const = 0;
};

}  // namespace rlnav::nn
