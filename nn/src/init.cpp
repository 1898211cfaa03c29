#include "rlnav/nn/init.h"

namespace rlnav::nn {

double UniformUnit(std::mt19937_64& rng) {
  // 53 random mantissa bits scaled by 2^-53: exactly representable, in [0, 1).
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

template <typename T>
void FillUniform(Matrix<T>& m, double limit, std::mt19937_64& rng) {
  for (Index j = 0; j < m.cols(); ++j) {
    for (Index i = 0; i < m.rows(); ++i) {
      m(i, j) = static_cast<T>((2.0 * UniformUnit(rng) - 1.0) * limit);
    }
  }
}

template void FillUniform<float>(Matrix<float>&, double, std::mt19937_64&);
template void FillUniform<double>(Matrix<double>&, double, std::mt19937_64&);

}  // namespace rlnav::nn
