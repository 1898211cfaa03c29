// The encoder network of SPEC §6 with its classifier head, as trained: input normalisation,
// LSTM(3 -> 32) over the 10 edge rows, z = tanh(Dense(32 -> 16)(h_10)), logit = Dense(16 -> 1)(z).
#pragma once

#include <filesystem>
#include <random>
#include <span>

#include <Eigen/Core>

#include "rlnav/encoder/collision_dataset.h"
#include "rlnav/nn/sequential.h"

namespace rlnav {

inline constexpr int kEncoderRows = 10;       ///< edge rows per input (N_max)
inline constexpr int kEncoderFeatures = 3;    ///< [dx, dy, d] per row
inline constexpr int kEncoderHidden = 32;     ///< LSTM hidden units (Table 4.5)
inline constexpr int kEncoderLatentDim = 16;  ///< length of z (Table 4.5)

/// Per-feature affine map applied to every edge row before the LSTM: x' = (x - offset) * scale,
/// for the columns [dx, dy, d]. Part of the model (saved with it), so training and use agree.
struct InputNormalization {
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();  ///< m
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();   ///< 1/m
};

/// The trainable network: normalisation, then a nn::Sequential<float> of four layers
/// [0] Lstm(3, 32, 10 steps, last hidden), [1] Dense(32, 16), [2] tanh, [3] Dense(16, 1) (the
/// head, a logit; sigmoid gives P(collision)).
///
/// Model file (extension .rlnn): the rlnav::nn parameter file format (docs/nn.md, checksummed,
/// written atomically) holding, in order, "input.offset" (3 x 1), "input.scale" (3 x 1) and the
/// network's parameters "0.lstm.w_x" (128 x 3), "0.lstm.w_h" (128 x 32), "0.lstm.bias" (128 x 1),
/// "1.dense.weight" (16 x 32), "1.dense.bias" (16 x 1), "3.dense.weight" (1 x 16),
/// "3.dense.bias" (1 x 1). The head's two records let `rlnav encoder eval` score a shipped model;
/// the frozen encoder (LoadEncoder) reads them but drops them.
class EncoderClassifier {
 public:
  /// Fresh weights from `rng` (nn's initialisation: LSTM U(+-1/sqrt(32)), forget bias 1, Dense
  /// Glorot uniform).
  EncoderClassifier(std::mt19937_64& rng, const InputNormalization& normalization);

  /// Reads a model file. Throws nn::SerializationError naming the file if it is not one, and
  /// std::invalid_argument if a value is not finite or a scale is 0.
  static EncoderClassifier Load(const std::filesystem::path& path);
  /// Writes the model file atomically. Throws nn::SerializationError on I/O failure.
  void Save(const std::filesystem::path& path) const;

  nn::Sequential<float>& network() { return net_; }
  const nn::Sequential<float>& network() const { return net_; }
  const InputNormalization& normalization() const { return normalization_; }

  /// Writes the normalised samples `indices` of `data` into `x` ((10*3) x indices.size(), the Lstm
  /// input layout, column b = sample indices[b]); resizes `x` only if its shape differs. Throws
  /// std::invalid_argument if data.rows != 10.
  void PackInputs(const CollisionDataset& data, std::span<const int> indices,
                  nn::Matrix<float>* x) const;

 private:
  EncoderClassifier(nn::Sequential<float> net, const InputNormalization& normalization);

  nn::Sequential<float> net_;
  InputNormalization normalization_;
};

}  // namespace rlnav
