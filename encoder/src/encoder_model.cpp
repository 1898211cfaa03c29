#include "rlnav/encoder/encoder_model.h"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rlnav/nn/activation.h"
#include "rlnav/nn/dense.h"
#include "rlnav/nn/lstm.h"
#include "rlnav/nn/serialization.h"

namespace rlnav {
namespace {

nn::Sequential<float> MakeNetwork(std::mt19937_64& rng) {
  nn::Sequential<float> net;
  net.Emplace<nn::Lstm<float>>(kEncoderFeatures, kEncoderHidden, kEncoderRows, rng);
  net.Emplace<nn::Dense<float>>(kEncoderHidden, kEncoderLatentDim, rng);
  net.Emplace<nn::ActivationLayer<float>>(nn::Activation::kTanh, kEncoderLatentDim);
  net.Emplace<nn::Dense<float>>(kEncoderLatentDim, 1, rng);
  return net;
}

// The two normalisation records that precede the network's parameters in a model file.
struct NormalizationRecords {
  nn::Parameter<float> offset{"input.offset", nn::Matrix<float>::Zero(kEncoderFeatures, 1),
                              nn::Matrix<float>::Zero(kEncoderFeatures, 1)};
  nn::Parameter<float> scale{"input.scale", nn::Matrix<float>::Zero(kEncoderFeatures, 1),
                             nn::Matrix<float>::Zero(kEncoderFeatures, 1)};
};

void CheckNormalization(const InputNormalization& n, const std::string& where) {
  if (!n.offset.allFinite() || !n.scale.allFinite() || (n.scale.array() == 0.0f).any()) {
    std::string message = where;
    message += ": input normalisation must be finite with non-zero scales";
    throw std::invalid_argument(message);
  }
}

}  // namespace

EncoderClassifier::EncoderClassifier(std::mt19937_64& rng, const InputNormalization& normalization)
    : EncoderClassifier(MakeNetwork(rng), normalization) {}

EncoderClassifier::EncoderClassifier(nn::Sequential<float> net,
                                     const InputNormalization& normalization)
    : net_(std::move(net)), normalization_(normalization) {
  CheckNormalization(normalization_, "EncoderClassifier");
}

void EncoderClassifier::Save(const std::filesystem::path& path) const {
  NormalizationRecords records;
  records.offset.value = normalization_.offset;
  records.scale.value = normalization_.scale;
  std::vector<const nn::Parameter<float>*> params = {&records.offset, &records.scale};
  for (const nn::Parameter<float>* p : net_.parameters())
    params.push_back(p);
  nn::SaveParameters<float>(params, path);
}

EncoderClassifier EncoderClassifier::Load(const std::filesystem::path& path) {
  std::mt19937_64 rng(0);  // the shapes only: every value is overwritten
  nn::Sequential<float> net = MakeNetwork(rng);
  NormalizationRecords records;
  std::vector<nn::Parameter<float>*> params = {&records.offset, &records.scale};
  for (nn::Parameter<float>* p : net.parameters())
    params.push_back(p);
  nn::LoadParameters<float>(params, path);
  for (const nn::Parameter<float>* p : params) {
    if (!p->value.allFinite()) {
      std::string message = path.string();
      message += ": parameter '";
      message += p->name;
      message += "' holds a non-finite value";
      throw std::invalid_argument(message);
    }
  }
  InputNormalization normalization;
  normalization.offset = records.offset.value;
  normalization.scale = records.scale.value;
  CheckNormalization(normalization, path.string());
  return EncoderClassifier(std::move(net), normalization);
}

void EncoderClassifier::PackInputs(const CollisionDataset& data, std::span<const int> indices,
                                   nn::Matrix<float>* x) const {
  if (data.rows != kEncoderRows || data.inputs.cols() != kEncoderRows * kEncoderFeatures) {
    throw std::invalid_argument("EncoderClassifier::PackInputs: the dataset has " +
                                std::to_string(data.rows) + " edge rows per sample, expected " +
                                std::to_string(kEncoderRows));
  }
  const auto batch = static_cast<Eigen::Index>(indices.size());
  if (x->rows() != kEncoderRows * kEncoderFeatures || x->cols() != batch) {
    x->resize(kEncoderRows * kEncoderFeatures, batch);
  }
  for (Eigen::Index b = 0; b < batch; ++b) {
    const auto row = data.inputs.row(indices[static_cast<std::size_t>(b)]);
    for (int t = 0; t < kEncoderRows; ++t) {
      for (int k = 0; k < kEncoderFeatures; ++k) {
        // The same float arithmetic as FrozenEncoder::Encode, so both see identical inputs.
        (*x)(t * kEncoderFeatures + k, b) =
            (static_cast<float>(row(t * kEncoderFeatures + k)) - normalization_.offset(k)) *
            normalization_.scale(k);
      }
    }
  }
}

}  // namespace rlnav
