#include "rlnav/nn/optimizer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rlnav::nn {

template <typename T>
Adam<T>::Adam(std::span<Parameter<T>* const> params, AdamConfig config)
    : config_(config), params_(params.begin(), params.end()) {
  set_learning_rate(config.learning_rate);
  if (!(config.beta1 >= 0.0 && config.beta1 < 1.0)) {
    throw std::invalid_argument("AdamConfig.beta1 must be in [0, 1), got " +
                                std::to_string(config.beta1));
  }
  if (!(config.beta2 >= 0.0 && config.beta2 < 1.0)) {
    throw std::invalid_argument("AdamConfig.beta2 must be in [0, 1), got " +
                                std::to_string(config.beta2));
  }
  if (!(config.epsilon > 0.0)) {
    throw std::invalid_argument("AdamConfig.epsilon must be > 0, got " +
                                std::to_string(config.epsilon));
  }
  m_.reserve(params_.size());
  v_.reserve(params_.size());
  for (const Parameter<T>* p : params_) {
    m_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
    v_.push_back(Matrix<T>::Zero(p->value.rows(), p->value.cols()));
  }
}

template <typename T>
void Adam<T>::set_learning_rate(double learning_rate) {
  if (!(learning_rate > 0.0)) {
    throw std::invalid_argument("AdamConfig.learning_rate must be > 0, got " +
                                std::to_string(learning_rate));
  }
  config_.learning_rate = learning_rate;
}

template <typename T>
void Adam<T>::RestoreState(std::int64_t step, std::span<const Matrix<T>> first,
                           std::span<const Matrix<T>> second) {
  if (step < 0) {
    throw std::invalid_argument("Adam::RestoreState: step must be >= 0, got " +
                                std::to_string(step));
  }
  for (const auto* list : {&first, &second}) {
    if (list->size() != params_.size()) {
      throw std::invalid_argument("Adam::RestoreState: expected " + std::to_string(params_.size()) +
                                  " moment matrices, got " + std::to_string(list->size()));
    }
    for (std::size_t n = 0; n < params_.size(); ++n) {
      const Matrix<T>& moment = (*list)[n];
      if (moment.rows() != params_[n]->value.rows() || moment.cols() != params_[n]->value.cols()) {
        std::string message = "Adam::RestoreState: moment of '";
        message += params_[n]->name;
        message += "' is " + std::to_string(moment.rows()) + "x" + std::to_string(moment.cols());
        message += ", parameter is " + std::to_string(params_[n]->value.rows()) + "x" +
                   std::to_string(params_[n]->value.cols());
        throw std::invalid_argument(message);
      }
    }
  }
  step_ = step;
  for (std::size_t n = 0; n < params_.size(); ++n) {
    m_[n] = first[n];
    v_[n] = second[n];
  }
}

template <typename T>
void Adam<T>::Step() {
  ++step_;
  const double k = static_cast<double>(step_);
  // Bias corrections in double: 1 - β^k loses precision in float for β2 = 0.999.
  const T b1 = static_cast<T>(config_.beta1);
  const T b2 = static_cast<T>(config_.beta2);
  const T correction1 = static_cast<T>(1.0 / (1.0 - std::pow(config_.beta1, k)));
  const T correction2 = static_cast<T>(1.0 / (1.0 - std::pow(config_.beta2, k)));
  const T lr = static_cast<T>(config_.learning_rate);
  const T eps = static_cast<T>(config_.epsilon);
  for (std::size_t n = 0; n < params_.size(); ++n) {
    auto g = params_[n]->grad.array();
    auto m = m_[n].array();
    auto v = v_[n].array();
    m = b1 * m + (T(1) - b1) * g;
    v = b2 * v + (T(1) - b2) * g.square();
    params_[n]->value.array() -= lr * (m * correction1) / ((v * correction2).sqrt() + eps);
  }
}

template class Adam<float>;
template class Adam<double>;

}  // namespace rlnav::nn
