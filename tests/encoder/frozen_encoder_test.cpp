// The frozen encoder against the training network without its head, the model file round trip,
// shape errors and concurrent use.
#include "rlnav/encoder/frozen_encoder.h"

#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/encoder/collision_dataset.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

CollisionDataset SmallDataset() {
  CollisionDatasetConfig config;
  config.num_samples = 64;
  return GenerateCollisionDataset(config, 21);
}

// An encoder with non-trivial weights: a random init, with larger recurrent weights and biases so
// that the gates are far from their init values.
EncoderClassifier Classifier(const InputNormalization& normalization) {
  std::mt19937_64 rng(17);
  EncoderClassifier c(rng, normalization);
  for (nn::Parameter<float>* p : c.network().parameters())
    p->value *= 1.7f;
  return c;
}

// z of sample `i` from the training network: the output of layer 2 (tanh) in its workspace.
Eigen::VectorXf TrainingZ(const EncoderClassifier& c, const CollisionDataset& data, int i) {
  nn::Matrix<float> x;
  const std::vector<int> index = {i};
  c.PackInputs(data, index, &x);
  nn::Sequential<float>::Workspace ws;
  c.network().Forward(x, ws);
  return ws.activations[3].col(0);
}

TEST(FrozenEncoderTest, MatchesTheTrainingNetworkWithoutItsHead) {
  const CollisionDataset data = SmallDataset();
  for (const float scale : {1.0f, 0.1f}) {
    InputNormalization n;
    n.scale.setConstant(scale);
    n.offset = Eigen::Vector3f(0.0f, 0.0f, 0.5f);
    const EncoderClassifier c = Classifier(n);
    const FrozenEncoder encoder(c);
    EXPECT_EQ(encoder.latent_dim(), 16);
    EXPECT_EQ(encoder.input_rows(), 10);
    Eigen::VectorXd z(16);
    double spread = 0.0;
    for (int i = 0; i < data.size(); ++i) {
      encoder.Encode(data.Sample(i), z);
      const Eigen::VectorXf expected = TrainingZ(c, data, i);
      for (int k = 0; k < 16; ++k) {
        ASSERT_NEAR(z(k), expected(k), 2e-6) << "scale " << scale << " sample " << i << " z" << k;
      }
      spread = std::max(spread, (z - TrainingZ(c, data, 0).cast<double>()).cwiseAbs().maxCoeff());
    }
    // The inputs matter: z differs between samples by far more than the tolerance.
    EXPECT_GT(spread, 0.05);
  }
}

// An independent scalar double-precision reference of the whole encoder.
Eigen::VectorXd ReferenceZ(const EncoderClassifier& c, const EdgeMatrix& edges) {
  const auto lstm = c.network().layer(0).parameters();
  const auto dense = c.network().layer(1).parameters();
  const int h_size = 32;
  std::vector<double> h(h_size, 0.0), cell(h_size, 0.0), a(4 * h_size);
  auto sigmoid = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  for (int t = 0; t < 10; ++t) {
    double x[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = (static_cast<float>(edges(t, k)) - c.normalization().offset(k)) *
             static_cast<double>(c.normalization().scale(k));
    }
    for (int j = 0; j < 4 * h_size; ++j) {
      double s = lstm[2].value(j, 0);
      for (int k = 0; k < 3; ++k)
        s += lstm[0].value(j, k) * x[k];
      for (int k = 0; k < h_size; ++k)
        s += lstm[1].value(j, k) * h[static_cast<std::size_t>(k)];
      a[static_cast<std::size_t>(j)] = s;
    }
    for (int j = 0; j < h_size; ++j) {
      const auto u = static_cast<std::size_t>(j);
      const double i_gate = sigmoid(a[u]);
      const double f_gate = sigmoid(a[u + h_size]);
      const double o_gate = sigmoid(a[u + 2 * h_size]);
      const double g = std::tanh(a[u + 3 * h_size]);
      cell[u] = f_gate * cell[u] + i_gate * g;
      h[u] = o_gate * std::tanh(cell[u]);
    }
  }
  Eigen::VectorXd z(16);
  for (int j = 0; j < 16; ++j) {
    double s = dense[1].value(j, 0);
    for (int k = 0; k < h_size; ++k)
      s += dense[0].value(j, k) * h[static_cast<std::size_t>(k)];
    z(j) = std::tanh(s);
  }
  return z;
}

TEST(FrozenEncoderTest, MatchesAScalarDoubleReference) {
  const CollisionDataset data = SmallDataset();
  InputNormalization n;
  n.scale.setConstant(0.1f);
  const EncoderClassifier c = Classifier(n);
  const FrozenEncoder encoder(c);
  Eigen::VectorXd z(16);
  for (int i = 0; i < data.size(); ++i) {
    const EdgeMatrix edges = data.Sample(i);
    encoder.Encode(edges, z);
    EXPECT_LT((z - ReferenceZ(c, edges)).cwiseAbs().maxCoeff(), 2e-5) << "sample " << i;
  }
}

TEST(FrozenEncoderTest, LoadEncoderGivesTheSameZ) {
  const CollisionDataset data = SmallDataset();
  const EncoderClassifier c = Classifier({});
  const fs::path p = fs::path(::testing::TempDir()) / "rlnav_frozen_encoder_load.rlnn";
  c.Save(p);
  const std::shared_ptr<const ObservationEncoder> loaded = LoadEncoder(p);
  fs::remove(p);
  const FrozenEncoder direct(c);
  Eigen::VectorXd a(16), b(16);
  for (int i = 0; i < data.size(); ++i) {
    direct.Encode(data.Sample(i), a);
    loaded->Encode(data.Sample(i), b);
    ASSERT_TRUE(a == b) << "sample " << i;
  }
}

TEST(FrozenEncoderTest, RejectsWrongShapes) {
  const FrozenEncoder encoder(Classifier({}));
  Eigen::VectorXd z(16);
  EXPECT_THROW(encoder.Encode(EdgeMatrix::Zero(9, 3), z), std::invalid_argument);
  Eigen::VectorXd short_z(15);
  EXPECT_THROW(encoder.Encode(EdgeMatrix::Zero(10, 3), short_z), std::invalid_argument);
}

TEST(FrozenEncoderTest, ConcurrentCallsAgreeWithSerialOnes) {
  const CollisionDataset data = SmallDataset();
  const FrozenEncoder encoder(Classifier({}));
  std::vector<Eigen::VectorXd> serial(static_cast<std::size_t>(data.size()), Eigen::VectorXd(16));
  for (int i = 0; i < data.size(); ++i)
    encoder.Encode(data.Sample(i), serial[static_cast<std::size_t>(i)]);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Eigen::VectorXd z(16);
      for (int round = 0; round < 50; ++round) {
        for (int i = 0; i < data.size(); ++i) {
          encoder.Encode(data.Sample(i), z);
          if (z != serial[static_cast<std::size_t>(i)]) ++mismatches[static_cast<std::size_t>(t)];
        }
      }
    });
  }
  for (std::thread& th : threads)
    th.join();
  for (int m : mismatches)
    EXPECT_EQ(m, 0);
}

}  // namespace
}  // namespace rlnav
