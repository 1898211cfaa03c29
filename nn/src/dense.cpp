#include "rlnav/nn/dense.h"

#include <cmath>
#include <stdexcept>

#include "check.h"

namespace rlnav::nn {

template <typename T>
Dense<T>::Dense(Index in, Index out, std::mt19937_64& rng, DenseInit init) {
  if (in < 1 || out < 1) {
    throw std::invalid_argument("Dense: sizes must be >= 1, got in=" + std::to_string(in) +
                                " out=" + std::to_string(out));
  }
  const double fan_in = static_cast<double>(in);
  const double fan_out = static_cast<double>(out);
  const double limit =
      init == DenseInit::kHeUniform ? std::sqrt(6.0 / fan_in) : std::sqrt(6.0 / (fan_in + fan_out));
  params_[0].name = "weight";
  params_[0].value.resize(out, in);
  FillUniform(params_[0].value, limit, rng);
  params_[0].grad = Matrix<T>::Zero(out, in);
  params_[1].name = "bias";
  params_[1].value = Matrix<T>::Zero(out, 1);
  params_[1].grad = Matrix<T>::Zero(out, 1);
}

template <typename T>
void Dense<T>::Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& /*cache*/) const {
  if (x.rows() != input_size()) internal::ThrowRows("Dense::Forward input", input_size(), x.rows());
  const Matrix<T>& w = params_[0].value;
  y.resize(w.rows(), x.cols());
  y.noalias() = w * x;
  y.colwise() += params_[1].value.col(0);
}

template <typename T>
void Dense<T>::Backward(const Matrix<T>& x, const Matrix<T>& /*y*/, const Matrix<T>& dy,
                        Matrix<T>& dx, LayerCache<T>& /*cache*/) {
  if (dy.rows() != output_size() || dy.cols() != x.cols()) {
    throw std::invalid_argument("Dense::Backward: dy is " +
                                internal::ShapeString(dy.rows(), dy.cols()) + ", expected " +
                                internal::ShapeString(output_size(), x.cols()));
  }
  params_[0].grad.noalias() += dy * x.transpose();
  params_[1].grad.col(0).noalias() += dy.rowwise().sum();
  dx.resize(x.rows(), x.cols());
  dx.noalias() = params_[0].value.transpose() * dy;
}

template <typename T>
std::unique_ptr<Layer<T>> Dense<T>::Clone() const {
  return std::make_unique<Dense<T>>(*this);
}

template class Dense<float>;
template class Dense<double>;

}  // namespace rlnav::nn
