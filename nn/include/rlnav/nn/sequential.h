#pragma once

#include <memory>
#include <random>
#include <span>
#include <utility>
#include <vector>

#include "rlnav/nn/activation.h"
#include "rlnav/nn/layer.h"

namespace rlnav::nn {

/// A chain of layers y = f_n(... f_1(x)). Holds the parameters (the model); the activations of a
/// call live in a separate Workspace (the state), so one network can serve several callers, e.g. an
/// actor acting at batch 1 and training at batch 512 without re-allocating either buffer set.
template <typename T>
class Sequential {
 public:
  /// Buffers for one Forward/Backward pair. Sized on first use; reused without allocation as long
  /// as the batch size stays the same.
  struct Workspace {
    /// activations[0] is the input copy, activations[i+1] the output of layer i.
    std::vector<Matrix<T>> activations;
    /// gradients[i] is dL/d(activations[i]); gradients[0] is the input gradient.
    std::vector<Matrix<T>> gradients;
    /// One cache per layer.
    std::vector<LayerCache<T>> caches;
  };

  /// An empty network (identity); add layers with Add or Emplace.
  Sequential() = default;
  /// Deep copy (parameters and gradients).
  Sequential(const Sequential& other);
  /// Deep copy (parameters and gradients).
  Sequential& operator=(const Sequential& other);
  Sequential(Sequential&&) noexcept = default;
  Sequential& operator=(Sequential&&) noexcept = default;
  ~Sequential() = default;

  /// Appends a layer. Throws std::invalid_argument if its input_size() differs from the current
  /// output_size(). Its parameters are renamed "<index>.<kind>.<name>".
  void Add(std::unique_ptr<Layer<T>> layer);

  /// Constructs a layer of type L in place, appends it and returns it.
  template <typename L, typename... Args>
  L& Emplace(Args&&... args) {
    auto layer = std::make_unique<L>(std::forward<Args>(args)...);
    L& ref = *layer;
    Add(std::move(layer));
    return ref;
  }

  /// Rows of the input (0 if empty).
  Index input_size() const;
  /// Rows of the output (0 if empty).
  Index output_size() const;
  /// Number of layers.
  Index size() const { return static_cast<Index>(layers_.size()); }
  /// Layer i, 0 <= i < size().
  Layer<T>& layer(Index i) { return *layers_[static_cast<std::size_t>(i)]; }
  /// Layer i, 0 <= i < size().
  const Layer<T>& layer(Index i) const { return *layers_[static_cast<std::size_t>(i)]; }

  /// All parameters of all layers, layer by layer, in a fixed order (the serialization order).
  std::span<Parameter<T>* const> parameters() { return params_; }
  /// Read-only view of parameters().
  std::span<const Parameter<T>* const> parameters() const {
    const Parameter<T>* const* data = params_.data();  // qualification conversion
    return {data, params_.size()};
  }
  /// Total number of scalars in all parameters.
  Index parameter_count() const;

  /// Runs the chain on x (input_size() x batch) and returns the output (output_size() x batch),
  /// which lives in `ws` until the next call with it. Throws std::invalid_argument on a wrong row
  /// count or an empty network.
  const Matrix<T>& Forward(const Eigen::Ref<const Matrix<T>>& x, Workspace& ws) const;

  /// Backpropagates dy = dL/dy (output_size() x batch) through the last Forward with `ws`: ADDS
  /// parameter gradients and returns dL/dx (input_size() x batch), valid until the next call.
  /// Throws std::invalid_argument if dy's shape does not match that Forward's output.
  const Matrix<T>& Backward(const Eigen::Ref<const Matrix<T>>& dy, Workspace& ws);

  /// Sets every parameter gradient to 0.
  void ZeroGrad();
  /// Copies all parameter values from `source` (same architecture). Throws std::invalid_argument
  /// naming the first parameter whose name or shape differs.
  void CopyParametersFrom(const Sequential& source);
  /// Polyak averaging: θ ← τ θ_source + (1 − τ) θ for every parameter. Same checks as
  /// CopyParametersFrom; τ must be in [0, 1].
  void SoftUpdateFrom(const Sequential& source, T tau);

 private:
  void RebuildParameterList();

  std::vector<std::unique_ptr<Layer<T>>> layers_;
  std::vector<Parameter<T>*> params_;
};

extern template class Sequential<float>;
extern template class Sequential<double>;

/// Multilayer perceptron: Dense(sizes[i] → sizes[i+1]) for each consecutive pair, with `hidden`
/// after every layer but the last and `output` (kNone for linear) after the last. Hidden Dense
/// layers use He uniform init if `hidden` is ReLU, otherwise Glorot uniform; the last layer
/// uses Glorot uniform. Example: MakeMlp<float>({24, 128, 128, 128, 1}, kRelu, kNone, rng) is
/// the critic. Throws std::invalid_argument if fewer than 2 sizes are given.
template <typename T>
Sequential<T> MakeMlp(std::span<const Index> sizes, Activation hidden, Activation output,
                      std::mt19937_64& rng);

extern template Sequential<float> MakeMlp<float>(std::span<const Index>, Activation, Activation,
                                                 std::mt19937_64&);
extern template Sequential<double> MakeMlp<double>(std::span<const Index>, Activation, Activation,
                                                   std::mt19937_64&);

}  // namespace rlnav::nn
