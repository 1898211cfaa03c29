// A learning-free ObservationEncoder: z is the nearest rows of the edge matrix, flattened.
#pragma once

#include "rlnav/env/gym.h"

namespace rlnav {

/// z = [dx, dy, d] of the `rows` nearest obstacles, nearest first, each divided by `scale`
/// (latent_dim = 3 * rows). A baseline to the LSTM encoder, and what tests use where the encoder
/// itself is not under test. Stateless, so const-thread-safe.
class NearestRowsEncoder final : public ObservationEncoder {
 public:
  /// `input_rows`: N_max of the sensor; `rows` <= input_rows; `scale` > 0 (m).
  NearestRowsEncoder(int input_rows = 10, int rows = 5, double scale = 10.0);
  int latent_dim() const override { return 3 * rows_; }
  int input_rows() const override { return input_rows_; }
  void Encode(const EdgeMatrix& edges, Eigen::Ref<Eigen::VectorXd> z) const override;

 private:
  int input_rows_;
  int rows_;
  double scale_;
};

}  // namespace rlnav
