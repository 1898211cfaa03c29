#include "rlnav/encoder/frozen_encoder.h"

#include <stdexcept>
#include <string>

namespace rlnav {
namespace {

[[noreturn]] void ThrowShape(Eigen::Index rows, Eigen::Index cols, Eigen::Index z_size) {
  std::string message = "FrozenEncoder::Encode: expected edges (10 x 3) and z of size 16, got (";
  message += std::to_string(rows);
  message += " x ";
  message += std::to_string(cols);
  message += ") and ";
  message += std::to_string(z_size);
  throw std::invalid_argument(message);
}

}  // namespace

FrozenEncoder::FrozenEncoder(const EncoderClassifier& classifier)
    : normalization_(classifier.normalization()) {
  const nn::Sequential<float>& net = classifier.network();
  const auto lstm = net.layer(0).parameters();   // w_x, w_h, bias
  const auto dense = net.layer(1).parameters();  // weight, bias
  w_x_ = lstm[0].value;
  w_h_ = lstm[1].value;
  bias_ = lstm[2].value;
  w_z_ = dense[0].value;
  b_z_ = dense[1].value;
}

void FrozenEncoder::Encode(const EdgeMatrix& edges, Eigen::Ref<Eigen::VectorXd> z) const {
  if (edges.rows() != kEncoderRows || z.size() != kEncoderLatentDim) {
    ThrowShape(edges.rows(), edges.cols(), z.size());
  }
  constexpr int kH = kEncoderHidden;
  // Column t is edge row t normalised, in the arithmetic of EncoderClassifier::PackInputs.
  Eigen::Matrix<float, kEncoderFeatures, kEncoderRows> xs;
  for (int t = 0; t < kEncoderRows; ++t) {
    for (int k = 0; k < kEncoderFeatures; ++k) {
      xs(k, t) =
          (static_cast<float>(edges(t, k)) - normalization_.offset(k)) * normalization_.scale(k);
    }
  }
  // The input contribution of all steps at once; only W_h h_{t-1} is per step.
  Eigen::Matrix<float, 4 * kH, kEncoderRows> pre;
  pre.noalias() = w_x_ * xs;
  pre.colwise() += bias_;
  Eigen::Matrix<float, kH, 1> h = Eigen::Matrix<float, kH, 1>::Zero();
  Eigen::Matrix<float, kH, 1> c = Eigen::Matrix<float, kH, 1>::Zero();
  GateVector a;
  for (int t = 0; t < kEncoderRows; ++t) {
    a = pre.col(t);
    if (t > 0) a.noalias() += w_h_ * h;
    // Gates [i; f; o; g] as in nn::Lstm: three sigmoids, then tanh.
    a.head<3 * kH>() = a.head<3 * kH>().array().logistic();
    a.tail<kH>() = a.tail<kH>().array().tanh();
    c = a.segment<kH>(kH).cwiseProduct(c) + a.head<kH>().cwiseProduct(a.tail<kH>());
    h = a.segment<kH>(2 * kH).cwiseProduct(c.array().tanh().matrix());
  }
  LatentVector latent;
  latent.noalias() = w_z_ * h;
  latent = (latent + b_z_).array().tanh();
  z = latent.cast<double>();
}

std::shared_ptr<const FrozenEncoder> LoadEncoder(const std::filesystem::path& path) {
  return std::make_shared<const FrozenEncoder>(EncoderClassifier::Load(path));
}

}  // namespace rlnav
