#pragma once

#include <random>

#include "rlnav/nn/types.h"

namespace rlnav::nn {

/// Weight initialisation schemes for Dense layers (biases start at 0).
enum class DenseInit {
  /// U(-a, a), a = sqrt(6 / fan_in): He/Kaiming uniform, for layers followed by ReLU.
  kHeUniform,
  /// U(-a, a), a = sqrt(6 / (fan_in + fan_out)): Glorot/Xavier uniform, for tanh/sigmoid/linear.
  kGlorotUniform,
};

/// Uniform draw in [0, 1) from the top 53 bits of one mt19937_64 output. Used instead of
/// std::uniform_real_distribution, whose output differs between standard libraries, so that a
/// seed gives the same weights everywhere.
double UniformUnit(std::mt19937_64& rng);

/// Fills `m` column-major with U(-limit, limit), drawn in double and rounded to T, so float and
/// double networks built from the same seed hold the same values up to rounding.
template <typename T>
void FillUniform(Matrix<T>& m, double limit, std::mt19937_64& rng);

extern template void FillUniform<float>(Matrix<float>&, double, std::mt19937_64&);
extern template void FillUniform<double>(Matrix<double>&, double, std::mt19937_64&);

}  // namespace rlnav::nn
