#include "rlnav/nn/lstm.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "check.h"
#include "rlnav/nn/init.h"

namespace rlnav::nn {
namespace {

// Cache buffer slots. All per-step buffers are step-major: step t occupies columns [t*B, (t+1)*B).
enum Slot : std::size_t {
  kXs,      // (input x T*B) inputs regrouped by step
  kGates,   // (4H x T*B) activated gates [i; f; o; g]
  kCell,    // (H x (T+1)*B) c_0 .. c_T
  kHidden,  // (H x (T+1)*B) h_0 .. h_T
  kTanhC,   // (H x T*B) tanh(c_1) .. tanh(c_T)
  kDGates,  // (4H x T*B) dL/d(pre-activations)
  kDh,      // (H x B) dL/dh_t flowing backwards
  kDc,      // (H x B) dL/dc_t flowing backwards
  kDXs,     // (input x T*B) dL/dx regrouped by step
  kSlotCount
};

}  // namespace

template <typename T>
Lstm<T>::Lstm(Index input, Index hidden, Index steps, std::mt19937_64& rng, LstmOutput output)
    : input_(input), hidden_(hidden), steps_(steps), output_(output) {
  if (input < 1 || hidden < 1 || steps < 1) {
    throw std::invalid_argument("Lstm: sizes must be >= 1, got input=" + std::to_string(input) +
                                " hidden=" + std::to_string(hidden) +
                                " steps=" + std::to_string(steps));
  }
  const double limit = 1.0 / std::sqrt(static_cast<double>(hidden));
  params_[0].name = "w_x";
  params_[0].value.resize(4 * hidden, input);
  FillUniform(params_[0].value, limit, rng);
  params_[1].name = "w_h";
  params_[1].value.resize(4 * hidden, hidden);
  FillUniform(params_[1].value, limit, rng);
  params_[2].name = "bias";
  params_[2].value = Matrix<T>::Zero(4 * hidden, 1);
  params_[2].value.middleRows(hidden, hidden).setOnes();  // forget gate
  for (Parameter<T>& p : params_)
    p.grad = Matrix<T>::Zero(p.value.rows(), p.value.cols());
}

template <typename T>
void Lstm<T>::Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& cache) const {
  if (x.rows() != input_size()) internal::ThrowRows("Lstm::Forward input", input_size(), x.rows());
  const Index b = x.cols();
  const Index h = hidden_;
  const Index n = steps_;
  cache.buffers.resize(kSlotCount);
  Matrix<T>& xs = cache.buffers[kXs];
  Matrix<T>& gates = cache.buffers[kGates];
  Matrix<T>& cell = cache.buffers[kCell];
  Matrix<T>& hid = cache.buffers[kHidden];
  Matrix<T>& tanh_c = cache.buffers[kTanhC];
  xs.resize(input_, n * b);
  gates.resize(4 * h, n * b);
  cell.resize(h, (n + 1) * b);
  hid.resize(h, (n + 1) * b);
  tanh_c.resize(h, n * b);

  for (Index t = 0; t < n; ++t)
    xs.middleCols(t * b, b) = x.middleRows(t * input_, input_);
  // The input contribution of every step in one product.
  gates.noalias() = params_[0].value * xs;
  gates.colwise() += params_[2].value.col(0);
  cell.leftCols(b).setZero();
  hid.leftCols(b).setZero();

  const Matrix<T>& w_h = params_[1].value;
  for (Index t = 0; t < n; ++t) {
    auto a = gates.middleCols(t * b, b);
    if (t > 0) a.noalias() += w_h * hid.middleCols(t * b, b);
    a.topRows(3 * h).array() = a.topRows(3 * h).array().logistic();
    a.bottomRows(h).array() = a.bottomRows(h).array().tanh();
    const auto i = a.topRows(h).array();
    const auto f = a.middleRows(h, h).array();
    const auto o = a.middleRows(2 * h, h).array();
    const auto g = a.bottomRows(h).array();
    auto c_next = cell.middleCols((t + 1) * b, b).array();
    c_next = f * cell.middleCols(t * b, b).array() + i * g;
    auto tc = tanh_c.middleCols(t * b, b).array();
    tc = c_next.tanh();
    hid.middleCols((t + 1) * b, b).array() = o * tc;
  }

  if (output_ == LstmOutput::kLastHidden) {
    y.resize(h, b);
    y = hid.middleCols(n * b, b);
  } else {
    y.resize(n * h, b);
    for (Index t = 0; t < n; ++t)
      y.middleRows(t * h, h) = hid.middleCols((t + 1) * b, b);
  }
}

template <typename T>
void Lstm<T>::Backward(const Matrix<T>& x, const Matrix<T>& /*y*/, const Matrix<T>& dy,
                       Matrix<T>& dx, LayerCache<T>& cache) {
  const Index b = x.cols();
  const Index h = hidden_;
  const Index n = steps_;
  if (dy.rows() != output_size() || dy.cols() != b) {
    throw std::invalid_argument("Lstm::Backward: dy is " +
                                internal::ShapeString(dy.rows(), dy.cols()) + ", expected " +
                                internal::ShapeString(output_size(), b));
  }
  RLNAV_NN_ASSERT(cache.buffers.size() == kSlotCount && cache.buffers[kGates].cols() == n * b);
  const Matrix<T>& xs = cache.buffers[kXs];
  const Matrix<T>& gates = cache.buffers[kGates];
  const Matrix<T>& cell = cache.buffers[kCell];
  const Matrix<T>& hid = cache.buffers[kHidden];
  const Matrix<T>& tanh_c = cache.buffers[kTanhC];
  Matrix<T>& dgates = cache.buffers[kDGates];
  Matrix<T>& dh = cache.buffers[kDh];
  Matrix<T>& dc = cache.buffers[kDc];
  Matrix<T>& dxs = cache.buffers[kDXs];
  dgates.resize(4 * h, n * b);
  dh.resize(h, b);
  dc.resize(h, b);
  dxs.resize(input_, n * b);

  if (output_ == LstmOutput::kLastHidden) {
    dh = dy;
  } else {
    dh = dy.middleRows((n - 1) * h, h);
  }
  dc.setZero();
  const Matrix<T>& w_h = params_[1].value;
  for (Index t = n - 1; t >= 0; --t) {
    if (output_ == LstmOutput::kSequence && t < n - 1) dh += dy.middleRows(t * h, h);
    const auto a = gates.middleCols(t * b, b);
    const auto i = a.topRows(h).array();
    const auto f = a.middleRows(h, h).array();
    const auto o = a.middleRows(2 * h, h).array();
    const auto g = a.bottomRows(h).array();
    const auto tc = tanh_c.middleCols(t * b, b).array();
    auto da = dgates.middleCols(t * b, b);
    // h_t = o ⊙ tanh(c_t): split dL/dh_t into the output gate and the cell.
    da.middleRows(2 * h, h).array() = dh.array() * tc * o * (T(1) - o);
    dc.array() += dh.array() * o * (T(1) - tc.square());
    // c_t = f ⊙ c_{t-1} + i ⊙ g.
    da.topRows(h).array() = dc.array() * g * i * (T(1) - i);
    da.middleRows(h, h).array() = dc.array() * cell.middleCols(t * b, b).array() * f * (T(1) - f);
    da.bottomRows(h).array() = dc.array() * i * (T(1) - g.square());
    dc.array() *= f;
    if (t > 0) dh.noalias() = w_h.transpose() * da;
  }

  params_[0].grad.noalias() += dgates * xs.transpose();
  if (n > 1) {
    // Step 0 sees h_0 = 0 and contributes nothing to dW_h.
    params_[1].grad.noalias() +=
        dgates.rightCols((n - 1) * b) * hid.middleCols(b, (n - 1) * b).transpose();
  }
  params_[2].grad.col(0).noalias() += dgates.rowwise().sum();
  dxs.noalias() = params_[0].value.transpose() * dgates;
  dx.resize(x.rows(), b);
  for (Index t = 0; t < n; ++t)
    dx.middleRows(t * input_, input_) = dxs.middleCols(t * b, b);
}

template <typename T>
std::unique_ptr<Layer<T>> Lstm<T>::Clone() const {
  return std::make_unique<Lstm<T>>(*this);
}

template class Lstm<float>;
template class Lstm<double>;

namespace internal {
void ThrowPackMismatch(Index steps, Index features, Index column, Index rows, Index cols) {
  throw std::invalid_argument("PackSequence: a (" + std::to_string(steps) + " x " +
                              std::to_string(features) + ") sequence needs a batch with " +
                              std::to_string(steps * features) + " rows and column " +
                              std::to_string(column) + " < cols, got " + ShapeString(rows, cols));
}
}  // namespace internal

}  // namespace rlnav::nn
