#include "rlnav/env/nearest_rows_encoder.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rlnav {

NearestRowsEncoder::NearestRowsEncoder(int input_rows, int rows, double scale)
    : input_rows_(input_rows), rows_(rows), scale_(scale) {
  if (input_rows < 1 || rows < 1 || rows > input_rows) {
    throw std::invalid_argument("NearestRowsEncoder: rows: expected 1 <= rows <= input_rows (" +
                                std::to_string(input_rows) + "), got " + std::to_string(rows));
  }
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("NearestRowsEncoder: scale: expected a finite value > 0, got " +
                                std::to_string(scale));
  }
}

void NearestRowsEncoder::Encode(const EdgeMatrix& edges, Eigen::Ref<Eigen::VectorXd> z) const {
  if (edges.rows() != input_rows_ || z.size() != latent_dim()) {
    throw std::invalid_argument("NearestRowsEncoder::Encode: expected a (" +
                                std::to_string(input_rows_) + " x 3) matrix and " +
                                std::to_string(latent_dim()) + " outputs");
  }
  for (int j = 0; j < rows_; ++j) {
    for (int c = 0; c < 3; ++c)
      z[3 * j + c] = edges(input_rows_ - 1 - j, c) / scale_;
  }
}

}  // namespace rlnav
