#include "rlnav/nn/activation.h"

#include <stdexcept>
#include <string>

#include "check.h"

namespace rlnav::nn {

template <typename T>
ActivationLayer<T>::ActivationLayer(Activation function, Index size)
    : function_(function), size_(size) {
  if (function == Activation::kNone) {
    throw std::invalid_argument("ActivationLayer: function must not be kNone");
  }
  if (size < 1) {
    throw std::invalid_argument("ActivationLayer: size must be >= 1, got " + std::to_string(size));
  }
}

template <typename T>
std::string_view ActivationLayer<T>::kind() const {
  switch (function_) {
    case Activation::kRelu:
      return "relu";
    case Activation::kTanh:
      return "tanh";
    case Activation::kSigmoid:
      return "sigmoid";
    case Activation::kNone:
      break;
  }
  return "none";
}

template <typename T>
void ActivationLayer<T>::Forward(const Matrix<T>& x, Matrix<T>& y, LayerCache<T>& /*cache*/) const {
  if (x.rows() != size_) internal::ThrowRows("ActivationLayer::Forward input", size_, x.rows());
  y.resize(x.rows(), x.cols());
  switch (function_) {
    case Activation::kRelu:
      y.array() = x.array().max(T(0));
      break;
    case Activation::kTanh:
      y.array() = x.array().tanh();
      break;
    case Activation::kSigmoid:
      y.array() = x.array().logistic();
      break;
    case Activation::kNone:
      y = x;
      break;
  }
}

template <typename T>
void ActivationLayer<T>::Backward(const Matrix<T>& x, const Matrix<T>& y, const Matrix<T>& dy,
                                  Matrix<T>& dx, LayerCache<T>& /*cache*/) {
  if (dy.rows() != y.rows() || dy.cols() != y.cols()) {
    throw std::invalid_argument("ActivationLayer::Backward: dy is " +
                                internal::ShapeString(dy.rows(), dy.cols()) + ", expected " +
                                internal::ShapeString(y.rows(), y.cols()));
  }
  dx.resize(x.rows(), x.cols());
  switch (function_) {
    case Activation::kRelu:
      dx.array() = (y.array() > T(0)).select(dy.array(), T(0));
      break;
    case Activation::kTanh:
      dx.array() = dy.array() * (T(1) - y.array().square());
      break;
    case Activation::kSigmoid:
      dx.array() = dy.array() * y.array() * (T(1) - y.array());
      break;
    case Activation::kNone:
      dx = dy;
      break;
  }
}

template <typename T>
std::unique_ptr<Layer<T>> ActivationLayer<T>::Clone() const {
  return std::make_unique<ActivationLayer<T>>(*this);
}

template class ActivationLayer<float>;
template class ActivationLayer<double>;

}  // namespace rlnav::nn
