#include "rlnav/nn/lstm.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "gradient_check.h"

namespace rlnav::nn {
namespace {

double Sigmoid(double v) {
  return 1.0 / (1.0 + std::exp(-v));
}

// Independent scalar-loop LSTM for one sample: returns h_1..h_T, sequence is (T x input).
std::vector<std::vector<double>> ReferenceLstm(const Lstm<double>& lstm,
                                               const Matrix<double>& sequence) {
  const Index n = lstm.hidden();
  const auto& wx = lstm.parameters()[0].value;
  const auto& wh = lstm.parameters()[1].value;
  const auto& b = lstm.parameters()[2].value;
  std::vector<double> h(n, 0.0), c(n, 0.0);
  std::vector<std::vector<double>> out;
  for (Index t = 0; t < sequence.rows(); ++t) {
    std::vector<double> a(4 * n);
    for (Index r = 0; r < 4 * n; ++r) {
      double s = b(r);
      for (Index k = 0; k < sequence.cols(); ++k)
        s += wx(r, k) * sequence(t, k);
      for (Index k = 0; k < n; ++k)
        s += wh(r, k) * h[k];
      a[r] = s;
    }
    for (Index j = 0; j < n; ++j) {
      const double i = Sigmoid(a[j]), f = Sigmoid(a[n + j]), o = Sigmoid(a[2 * n + j]);
      const double g = std::tanh(a[3 * n + j]);
      c[j] = f * c[j] + i * g;
      h[j] = o * std::tanh(c[j]);
    }
    out.push_back(h);
  }
  return out;
}

TEST(LstmTest, ForwardMatchesScalarReference) {
  std::mt19937_64 rng(21);
  Lstm<double> lstm(3, 4, 5, rng, LstmOutput::kSequence);
  FillUniform(lstm.parameters()[2].value, 0.5, rng);
  std::vector<Matrix<double>> samples = {testing::RandomMatrix(5, 3, rng),
                                         testing::RandomMatrix(5, 3, rng)};
  Matrix<double> x(15, 2);
  for (Index b = 0; b < 2; ++b)
    PackSequence(samples[b], b, x);
  Matrix<double> y;
  LayerCache<double> cache;
  lstm.Forward(x, y, cache);
  ASSERT_EQ(y.rows(), 5 * 4);
  for (Index b = 0; b < 2; ++b) {
    const auto ref = ReferenceLstm(lstm, samples[b]);
    for (Index t = 0; t < 5; ++t) {
      for (Index j = 0; j < 4; ++j)
        EXPECT_NEAR(y(t * 4 + j, b), ref[t][j], 1e-14);
    }
  }
  // The last-hidden mode returns the final block of the sequence mode.
  std::mt19937_64 same(21);
  Lstm<double> last(3, 4, 5, same, LstmOutput::kLastHidden);
  last.parameters()[2].value = lstm.parameters()[2].value;
  Matrix<double> h;
  last.Forward(x, h, cache);
  EXPECT_EQ(h, y.bottomRows(4));
}

TEST(LstmTest, BatchColumnsAreIndependent) {
  std::mt19937_64 rng(22);
  const Lstm<float> lstm(3, 8, 10, rng);
  Matrix<float> x = testing::RandomMatrix(30, 6, rng).cast<float>();
  Matrix<float> batch, single;
  LayerCache<float> cache;
  lstm.Forward(x, batch, cache);
  for (Index b = 0; b < 6; ++b) {
    const Matrix<float> column = x.col(b);
    lstm.Forward(column, single, cache);
    EXPECT_TRUE(single.isApprox(batch.col(b), 1e-6f)) << "column " << b;
  }
}

TEST(LstmTest, LastHiddenGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(23);
  Lstm<double> lstm(3, 5, 4, rng, LstmOutput::kLastHidden);
  testing::CheckLayerGradients(lstm, testing::RandomMatrix(12, 3, rng), rng);
}

TEST(LstmTest, SequenceGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(24);
  Lstm<double> lstm(2, 3, 5, rng, LstmOutput::kSequence);
  testing::CheckLayerGradients(lstm, testing::RandomMatrix(10, 2, rng), rng);
}

TEST(LstmTest, SingleStepGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(25);
  Lstm<double> lstm(3, 4, 1, rng);
  testing::CheckLayerGradients(lstm, testing::RandomMatrix(3, 2, rng), rng);
}

TEST(LstmTest, EncoderShapeGradientsMatchFiniteDifferences) {
  // The encoder's LSTM(3 -> 32) over 10 steps; every 7th parameter entry to stay fast.
  std::mt19937_64 rng(26);
  Lstm<double> lstm(3, 32, 10, rng);
  testing::CheckLayerGradients(lstm, testing::RandomMatrix(30, 2, rng), rng, 7);
}

TEST(LstmTest, InitialisationHasUnitForgetBias) {
  std::mt19937_64 rng(27);
  const Lstm<float> lstm(3, 32, 10, rng);
  const auto& bias = lstm.parameters()[2].value;
  EXPECT_TRUE(bias.topRows(32).isZero(0));
  EXPECT_TRUE(bias.middleRows(32, 32).isOnes(0));
  EXPECT_TRUE(bias.bottomRows(64).isZero(0));
  const float limit = 1.0f / std::sqrt(32.0f);
  EXPECT_LE(lstm.parameters()[0].value.cwiseAbs().maxCoeff(), limit);
  EXPECT_LE(lstm.parameters()[1].value.cwiseAbs().maxCoeff(), limit);
  EXPECT_GT(lstm.parameters()[1].value.cwiseAbs().maxCoeff(), 0.99f * limit);
  EXPECT_EQ(lstm.input_size(), 30);
  EXPECT_EQ(lstm.output_size(), 32);
}

TEST(LstmTest, PackSequenceLaysOutStepsRowMajor) {
  Eigen::Matrix<double, 2, 3, Eigen::RowMajor> sequence;
  sequence << 1, 2, 3, 4, 5, 6;
  Matrix<float> batch = Matrix<float>::Zero(6, 2);
  PackSequence(sequence, 1, batch);
  for (Index k = 0; k < 6; ++k) {
    EXPECT_EQ(batch(k, 1), static_cast<float>(k + 1));
    EXPECT_EQ(batch(k, 0), 0.0f);
  }
  try {
    PackSequence(sequence, 2, batch);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("column 2"), std::string::npos) << e.what();
  }
}

TEST(LstmTest, WrongInputRowsIsAnError) {
  std::mt19937_64 rng(28);
  const Lstm<float> lstm(3, 4, 10, rng);
  Matrix<float> y;
  LayerCache<float> cache;
  EXPECT_THROW(lstm.Forward(Matrix<float>::Zero(3, 1), y, cache), std::invalid_argument);
  EXPECT_THROW(Lstm<float>(3, 0, 10, rng), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::nn
