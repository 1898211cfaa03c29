#pragma once

#include <array>
#include <random>

#include "rlnav/nn/init.h"
#include "rlnav/nn/layer.h"

namespace rlnav::nn {

/// Fully connected layer y = W x + b with W (out x in), b (out x 1), x (in x batch).
/// Parameters, in order: "weight" W, "bias" b.
template <typename T>
class Dense final : public Layer<T> {
 public:
  /// Weights from `init` drawn from `rng`, bias 0. Throws std::invalid_argument if a size is < 1.
  Dense(Index in, Index out, std::mt19937_64& rng, DenseInit init = DenseInit::kGlorotUniform);

  Index input_size() const override { return params_[0].value.cols(); }
  Index output_size() const override { return params_[0].value.rows(); }
  std::string_view kind() const override { return "dense"; }

  void Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& cache) const override;
  void Backward(const Matrix<T>& x, const Matrix<T>& y, const Matrix<T>& dy, Matrix<T>& dx,
                LayerCache<T>& cache) override;

  std::span<Parameter<T>> parameters() override { return params_; }
  std::span<const Parameter<T>> parameters() const override { return params_; }
  std::unique_ptr<Layer<T>> Clone() const override;

  /// W, (out x in).
  Matrix<T>& weight() { return params_[0].value; }
  /// W, (out x in).
  const Matrix<T>& weight() const { return params_[0].value; }
  /// b, (out x 1).
  Matrix<T>& bias() { return params_[1].value; }
  /// b, (out x 1).
  const Matrix<T>& bias() const { return params_[1].value; }

 private:
  std::array<Parameter<T>, 2> params_;
};

extern template class Dense<float>;
extern template class Dense<double>;

}  // namespace rlnav::nn
