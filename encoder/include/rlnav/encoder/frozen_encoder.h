// The frozen obstacle encoder: the trained network without its classifier head, as the envs use
// it (rlnav::ObservationEncoder, SPEC §6: z ∈ R^16 from the (10 x 3) edge matrix).
#pragma once

#include <filesystem>
#include <memory>

#include <Eigen/Core>

#include "rlnav/encoder/encoder_model.h"
#include "rlnav/env/gym.h"

namespace rlnav {

/// z = tanh(W_d h_10 + b_d), h_10 the last LSTM hidden state over the normalised edge rows in
/// order (nearest last). Parameters are copied into fixed-size float matrices, so Encode works on
/// the stack only: it does not allocate, and concurrent calls on one object are safe.
class FrozenEncoder final : public ObservationEncoder {
 public:
  /// Copies the encoder part (normalisation, LSTM, Dense) of `classifier`; the head is dropped.
  explicit FrozenEncoder(const EncoderClassifier& classifier);

  /// kEncoderLatentDim (16).
  int latent_dim() const override { return kEncoderLatentDim; }
  /// kEncoderRows (10).
  int input_rows() const override { return kEncoderRows; }
  /// Writes z (16 values in (-1, 1)) for `edges` ((10 x 3) rows [dx, dy, d] in metres, nearest
  /// last). Throws std::invalid_argument if edges is not (10 x 3) or z does not have 16 elements.
  void Encode(const EdgeMatrix& edges, Eigen::Ref<Eigen::VectorXd> z) const override;

  const InputNormalization& normalization() const { return normalization_; }

 private:
  using GateWeightsX = Eigen::Matrix<float, 4 * kEncoderHidden, kEncoderFeatures>;
  using GateWeightsH = Eigen::Matrix<float, 4 * kEncoderHidden, kEncoderHidden>;
  using GateVector = Eigen::Matrix<float, 4 * kEncoderHidden, 1>;
  using LatentWeights = Eigen::Matrix<float, kEncoderLatentDim, kEncoderHidden>;
  using LatentVector = Eigen::Matrix<float, kEncoderLatentDim, 1>;

  InputNormalization normalization_;
  GateWeightsX w_x_;
  GateWeightsH w_h_;
  GateVector bias_;
  LatentWeights w_z_;
  LatentVector b_z_;
};

/// Loads a model file (EncoderClassifier::Load) as a frozen encoder for the envs. Throws as
/// EncoderClassifier::Load.
std::shared_ptr<const FrozenEncoder> LoadEncoder(const std::filesystem::path& path);

}  // namespace rlnav
