#include "rlnav/nn/sequential.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "check.h"
#include "rlnav/nn/dense.h"
#include "rlnav/nn/parameters.h"

namespace rlnav::nn {

template <typename T>
Sequential<T>::Sequential(const Sequential& other) {
  layers_.reserve(other.layers_.size());
  for (const auto& layer : other.layers_)
    layers_.push_back(layer->Clone());
  RebuildParameterList();
}

template <typename T>
Sequential<T>& Sequential<T>::operator=(const Sequential& other) {
  if (this != &other) {
    Sequential copy(other);
    *this = std::move(copy);
  }
  return *this;
}

template <typename T>
void Sequential<T>::Add(std::unique_ptr<Layer<T>> layer) {
  if (!layer) throw std::invalid_argument("Sequential::Add: null layer");
  if (!layers_.empty() && layer->input_size() != output_size()) {
    throw std::invalid_argument("Sequential::Add: layer " + std::to_string(layers_.size()) + " (" +
                                std::string(layer->kind()) + ") takes " +
                                std::to_string(layer->input_size()) +
                                " inputs but the network outputs " + std::to_string(output_size()));
  }
  const std::string prefix =
      std::to_string(layers_.size()) + "." + std::string(layer->kind()) + ".";
  for (Parameter<T>& p : layer->parameters())
    p.name = prefix + p.name;
  layers_.push_back(std::move(layer));
  RebuildParameterList();
}

template <typename T>
void Sequential<T>::RebuildParameterList() {
  params_.clear();
  for (const auto& layer : layers_) {
    for (Parameter<T>& p : layer->parameters())
      params_.push_back(&p);
  }
}

template <typename T>
Index Sequential<T>::input_size() const {
  return layers_.empty() ? 0 : layers_.front()->input_size();
}

template <typename T>
Index Sequential<T>::output_size() const {
  return layers_.empty() ? 0 : layers_.back()->output_size();
}

template <typename T>
Index Sequential<T>::parameter_count() const {
  return ParameterCount<T>(parameters());
}

template <typename T>
const Matrix<T>& Sequential<T>::Forward(const Eigen::Ref<const Matrix<T>>& x, Workspace& ws) const {
  if (layers_.empty()) throw std::invalid_argument("Sequential::Forward: the network is empty");
  if (x.rows() != input_size()) {
    internal::ThrowRows("Sequential::Forward input", input_size(), x.rows());
  }
  const std::size_t n = layers_.size();
  ws.activations.resize(n + 1);
  ws.gradients.resize(n + 1);
  ws.caches.resize(n);
  ws.activations[0] = x;  // kept for the first layer's Backward
  for (std::size_t i = 0; i < n; ++i) {
    layers_[i]->Forward(ws.activations[i], ws.activations[i + 1], ws.caches[i]);
  }
  return ws.activations[n];
}

template <typename T>
const Matrix<T>& Sequential<T>::Backward(const Eigen::Ref<const Matrix<T>>& dy, Workspace& ws) {
  const std::size_t n = layers_.size();
  if (n == 0 || ws.activations.size() != n + 1) {
    throw std::invalid_argument("Sequential::Backward: no Forward was run with this workspace");
  }
  const Matrix<T>& y = ws.activations[n];
  if (dy.rows() != y.rows() || dy.cols() != y.cols()) {
    throw std::invalid_argument(
        "Sequential::Backward: dy is " + internal::ShapeString(dy.rows(), dy.cols()) +
        ", expected the output shape " + internal::ShapeString(y.rows(), y.cols()));
  }
  ws.gradients[n] = dy;
  for (std::size_t i = n; i-- > 0;) {
    layers_[i]->Backward(ws.activations[i], ws.activations[i + 1], ws.gradients[i + 1],
                         ws.gradients[i], ws.caches[i]);
  }
  return ws.gradients[0];
}

template <typename T>
void Sequential<T>::ZeroGrad() {
  nn::ZeroGrad<T>(parameters());
}

template <typename T>
void Sequential<T>::CopyParametersFrom(const Sequential& source) {
  CopyParameters<T>(source.parameters(), parameters());
}

template <typename T>
void Sequential<T>::SoftUpdateFrom(const Sequential& source, T tau) {
  SoftUpdate<T>(source.parameters(), parameters(), tau);
}

template class Sequential<float>;
template class Sequential<double>;

template <typename T>
Sequential<T> MakeMlp(std::span<const Index> sizes, Activation hidden, Activation output,
                      std::mt19937_64& rng) {
  if (sizes.size() < 2) {
    throw std::invalid_argument("MakeMlp: need at least 2 sizes (input and output), got " +
                                std::to_string(sizes.size()));
  }
  Sequential<T> net;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) {
    const bool last = i + 2 == sizes.size();
    const Activation act = last ? output : hidden;
    const DenseInit init =
        !last && hidden == Activation::kRelu ? DenseInit::kHeUniform : DenseInit::kGlorotUniform;
    net.template Emplace<Dense<T>>(sizes[i], sizes[i + 1], rng, init);
    if (act != Activation::kNone) net.template Emplace<ActivationLayer<T>>(act, sizes[i + 1]);
  }
  return net;
}

template Sequential<float> MakeMlp<float>(std::span<const Index>, Activation, Activation,
                                          std::mt19937_64&);
template Sequential<double> MakeMlp<double>(std::span<const Index>, Activation, Activation,
                                            std::mt19937_64&);

}  // namespace rlnav::nn
