#pragma once

#include "rlnav/nn/layer.h"

namespace rlnav::nn {

/// Element-wise nonlinearities. kNone is the identity (used by MakeMlp for a linear output).
enum class Activation { kNone, kRelu, kTanh, kSigmoid };

/// Parameterless element-wise layer y = f(x), x and y (size x batch). Backward uses y only:
/// ReLU f' = [y > 0] (0 at x = 0), tanh f' = 1 - y², sigmoid f' = y (1 - y).
template <typename T>
class ActivationLayer final : public Layer<T> {
 public:
  /// `size` rows in and out; `function` must not be kNone. Throws std::invalid_argument otherwise.
  ActivationLayer(Activation function, Index size);

  Index input_size() const override { return size_; }
  Index output_size() const override { return size_; }
  std::string_view kind() const override;

  void Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& cache) const override;
  void Backward(const Matrix<T>& x, const Matrix<T>& y, const Matrix<T>& dy, Matrix<T>& dx,
                LayerCache<T>& cache) override;

  std::span<Parameter<T>> parameters() override { return {}; }
  std::span<const Parameter<T>> parameters() const override { return {}; }
  std::unique_ptr<Layer<T>> Clone() const override;

  /// The nonlinearity applied.
  Activation function() const { return function_; }

 private:
  Activation function_;
  Index size_;
};

extern template class ActivationLayer<float>;
extern template class ActivationLayer<double>;

}  // namespace rlnav::nn
