#include "rlnav/nn/loss.h"

#include <stdexcept>
#include <string>

#include "check.h"

namespace rlnav::nn {
namespace {

template <typename T>
T CheckShapes(const char* what, const Eigen::Ref<const Matrix<T>>& a,
              const Eigen::Ref<const Matrix<T>>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.size() == 0) {
    throw std::invalid_argument(
        std::string(what) + ": shapes " + internal::ShapeString(a.rows(), a.cols()) + " and " +
        internal::ShapeString(b.rows(), b.cols()) + " must match and be non-empty");
  }
  return T(1) / static_cast<T>(a.size());
}

}  // namespace

template <typename T>
T MseLoss(const Eigen::Ref<const Matrix<T>>& prediction, const Eigen::Ref<const Matrix<T>>& target,
          Matrix<T>* grad) {
  const T inv_n = CheckShapes<T>("MseLoss", prediction, target);
  const T loss = (prediction - target).squaredNorm() * inv_n;
  if (grad != nullptr) {
    grad->resize(prediction.rows(), prediction.cols());
    grad->noalias() = (T(2) * inv_n) * (prediction - target);
  }
  return loss;
}

template <typename T>
T BceWithLogitsLoss(const Eigen::Ref<const Matrix<T>>& logits,
                    const Eigen::Ref<const Matrix<T>>& labels, Matrix<T>* grad) {
  const T inv_n = CheckShapes<T>("BceWithLogitsLoss", logits, labels);
  const auto z = logits.array();
  const auto y = labels.array();
  // log(1 + e^{-|z|}) never overflows and keeps precision for large |z| (log1p).
  const T loss = (z.max(T(0)) - z * y + (-z.abs()).exp().log1p()).sum() * inv_n;
  if (grad != nullptr) {
    grad->resize(logits.rows(), logits.cols());
    grad->array() = (z.logistic() - y) * inv_n;
  }
  return loss;
}

template float MseLoss<float>(const Eigen::Ref<const Matrix<float>>&,
                              const Eigen::Ref<const Matrix<float>>&, Matrix<float>*);
template double MseLoss<double>(const Eigen::Ref<const Matrix<double>>&,
                                const Eigen::Ref<const Matrix<double>>&, Matrix<double>*);
template float BceWithLogitsLoss<float>(const Eigen::Ref<const Matrix<float>>&,
                                        const Eigen::Ref<const Matrix<float>>&, Matrix<float>*);
template double BceWithLogitsLoss<double>(const Eigen::Ref<const Matrix<double>>&,
                                          const Eigen::Ref<const Matrix<double>>&, Matrix<double>*);

}  // namespace rlnav::nn
