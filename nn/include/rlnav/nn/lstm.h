#pragma once

#include <array>
#include <random>

#include "rlnav/nn/layer.h"

namespace rlnav::nn {

/// What an Lstm layer outputs.
enum class LstmOutput {
  /// h_T only: output (hidden x batch).
  kLastHidden,
  /// h_1..h_T stacked: output (steps*hidden x batch), rows [t*hidden, (t+1)*hidden) hold h_{t+1}.
  kSequence,
};

/// Single-layer LSTM run over a fixed number of steps, h_0 = c_0 = 0, with full backpropagation
/// through time.
///
/// Input layout: a batch of sequences, each a (steps x input) matrix whose row t is x_{t+1},
/// flattened row-major into one column: x is (steps*input x batch) and rows
/// [t*input, (t+1)*input) of column b are sample b's step t+1. PackSequence builds it.
///
/// Gates are stacked in the order [i; f; o; g] (the three sigmoids first, so they are one block):
///   a_t = W_x x_t + W_h h_{t-1} + b,     i, f, o = σ(a_i), σ(a_f), σ(a_o),  g = tanh(a_g),
///   c_t = f ⊙ c_{t-1} + i ⊙ g,           h_t = o ⊙ tanh(c_t).
/// Parameters, in order: "w_x" W_x (4*hidden x input), "w_h" W_h (4*hidden x hidden),
/// "bias" b (4*hidden x 1).
template <typename T>
class Lstm final : public Layer<T> {
 public:
  /// Weights U(-1/sqrt(hidden), 1/sqrt(hidden)) from `rng`; biases 0 except the forget gate's,
  /// which are 1 so that memory is kept early in training (Jozefowicz et al. 2015).
  /// Throws std::invalid_argument if a size is < 1.
  Lstm(Index input, Index hidden, Index steps, std::mt19937_64& rng,
       LstmOutput output = LstmOutput::kLastHidden);

  Index input_size() const override { return steps_ * input_; }
  Index output_size() const override {
    return output_ == LstmOutput::kLastHidden ? hidden_ : steps_ * hidden_;
  }
  std::string_view kind() const override { return "lstm"; }

  void Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& cache) const override;
  void Backward(const Matrix<T>& x, const Matrix<T>& y, const Matrix<T>& dy, Matrix<T>& dx,
                LayerCache<T>& cache) override;

  std::span<Parameter<T>> parameters() override { return params_; }
  std::span<const Parameter<T>> parameters() const override { return params_; }
  std::unique_ptr<Layer<T>> Clone() const override;

  /// Features per step.
  Index input() const { return input_; }
  /// Hidden (and cell) state size.
  Index hidden() const { return hidden_; }
  /// Sequence length T.
  Index steps() const { return steps_; }
  /// Output mode.
  LstmOutput output() const { return output_; }

 private:
  Index input_;
  Index hidden_;
  Index steps_;
  LstmOutput output_;
  std::array<Parameter<T>, 3> params_;
};

extern template class Lstm<float>;
extern template class Lstm<double>;

namespace internal {
/// Throws the std::invalid_argument for PackSequence (kept out of line).
[[noreturn]] void ThrowPackMismatch(Index steps, Index features, Index column, Index rows,
                                    Index cols);
}  // namespace internal

/// Writes one (steps x features) sequence, row t = step t+1, into column `column` of `batch`
/// (steps*features x batch size), the Lstm input layout. Throws std::invalid_argument on a shape
/// mismatch. Does not allocate.
template <typename T, typename Derived>
void PackSequence(const Eigen::MatrixBase<Derived>& sequence, Index column, Matrix<T>& batch) {
  const Index steps = sequence.rows();
  const Index features = sequence.cols();
  if (batch.rows() != steps * features || column < 0 || column >= batch.cols()) {
    internal::ThrowPackMismatch(steps, features, column, batch.rows(), batch.cols());
  }
  for (Index t = 0; t < steps; ++t) {
    for (Index k = 0; k < features; ++k) {
      batch(t * features + k, column) = static_cast<T>(sequence(t, k));
    }
  }
}

}  // namespace rlnav::nn
