#pragma once

#include <span>

#include "rlnav/nn/types.h"

namespace rlnav::nn {

/// Sets every gradient in `params` to 0.
template <typename T>
void ZeroGrad(std::span<Parameter<T>* const> params);

/// Total number of scalars in `params`.
template <typename T>
Index ParameterCount(std::span<const Parameter<T>* const> params);

/// Copies values from `source` into `target` parameter by parameter. Throws std::invalid_argument
/// naming the first pair whose count, name or shape differs (target is unchanged then).
template <typename T>
void CopyParameters(std::span<const Parameter<T>* const> source,
                    std::span<Parameter<T>* const> target);

/// Polyak soft update target ← τ source + (1 − τ) target. Same checks as CopyParameters; throws
/// std::invalid_argument if τ is not in [0, 1].
template <typename T>
void SoftUpdate(std::span<const Parameter<T>* const> source, std::span<Parameter<T>* const> target,
                T tau);

/// Global L2 norm of all gradients, sqrt(Σ_p Σ_ij grad_ij²), accumulated in double.
template <typename T>
double GlobalGradNorm(std::span<const Parameter<T>* const> params);

/// Global-norm gradient clipping: if n = GlobalGradNorm(params) > max_norm, scales every gradient
/// by max_norm / n, so the new global norm is max_norm; otherwise leaves them unchanged.
/// Returns n (before clipping). Throws std::invalid_argument if max_norm is not positive.
template <typename T>
double ClipGradNorm(std::span<Parameter<T>* const> params, double max_norm);

#define RLNAV_NN_DECLARE_PARAMETER_FUNCTIONS(T)                                   \
  extern template void ZeroGrad<T>(std::span<Parameter<T>* const>);               \
  extern template Index ParameterCount<T>(std::span<const Parameter<T>* const>);  \
  extern template void CopyParameters<T>(std::span<const Parameter<T>* const>,    \
                                         std::span<Parameter<T>* const>);         \
  extern template void SoftUpdate<T>(std::span<const Parameter<T>* const>,        \
                                     std::span<Parameter<T>* const>, T);          \
  extern template double GlobalGradNorm<T>(std::span<const Parameter<T>* const>); \
  extern template double ClipGradNorm<T>(std::span<Parameter<T>* const>, double);
RLNAV_NN_DECLARE_PARAMETER_FUNCTIONS(float)
RLNAV_NN_DECLARE_PARAMETER_FUNCTIONS(double)
#undef RLNAV_NN_DECLARE_PARAMETER_FUNCTIONS

}  // namespace rlnav::nn
