#pragma once

#include "rlnav/nn/types.h"

namespace rlnav::nn {

/// Mean squared error over all N = rows*cols elements, L = (1/N) Σ (p − y)².
/// prediction and target are (outputs x batch). If `grad` is not null it is resized to that shape
/// and set to dL/dp = 2 (p − y) / N. Throws std::invalid_argument on a shape mismatch or N = 0.
template <typename T>
T MseLoss(const Eigen::Ref<const Matrix<T>>& prediction, const Eigen::Ref<const Matrix<T>>& target,
          Matrix<T>* grad = nullptr);

/// Binary cross-entropy on logits z with labels y ∈ [0, 1], averaged over all N elements:
/// L = (1/N) Σ [max(z, 0) − z y + log(1 + exp(−|z|))], which equals −y log σ(z) − (1−y) log(1−σ(z))
/// without overflow for any finite z. If `grad` is not null it is set to dL/dz = (σ(z) − y) / N.
/// logits and labels are (outputs x batch). Throws std::invalid_argument on a shape mismatch or N =
/// 0.
template <typename T>
T BceWithLogitsLoss(const Eigen::Ref<const Matrix<T>>& logits,
                    const Eigen::Ref<const Matrix<T>>& labels, Matrix<T>* grad = nullptr);

extern template float MseLoss<float>(const Eigen::Ref<const Matrix<float>>&,
                                     const Eigen::Ref<const Matrix<float>>&, Matrix<float>*);
extern template double MseLoss<double>(const Eigen::Ref<const Matrix<double>>&,
                                       const Eigen::Ref<const Matrix<double>>&, Matrix<double>*);
extern template float BceWithLogitsLoss<float>(const Eigen::Ref<const Matrix<float>>&,
                                               const Eigen::Ref<const Matrix<float>>&,
                                               Matrix<float>*);
extern template double BceWithLogitsLoss<double>(const Eigen::Ref<const Matrix<double>>&,
                                                 const Eigen::Ref<const Matrix<double>>&,
                                                 Matrix<double>*);

}  // namespace rlnav::nn
