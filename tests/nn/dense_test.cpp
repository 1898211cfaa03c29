#include "rlnav/nn/dense.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "gradient_check.h"

namespace rlnav::nn {
namespace {

TEST(DenseTest, ForwardMatchesHandComputedAffineMap) {
  std::mt19937_64 rng(1);
  Dense<double> layer(3, 2, rng);
  layer.weight() << 1, 2, 3, -1, 0.5, 0;
  layer.bias() << 0.25, -2;
  Matrix<double> x(3, 2);
  x << 1, 0, 2, 1, -1, 4;  // columns (1, 2, -1) and (0, 1, 4)
  Matrix<double> y;
  LayerCache<double> cache;
  layer.Forward(x, y, cache);
  ASSERT_EQ(y.rows(), 2);
  ASSERT_EQ(y.cols(), 2);
  EXPECT_DOUBLE_EQ(y(0, 0), 1 + 4 - 3 + 0.25);
  EXPECT_DOUBLE_EQ(y(1, 0), -1 + 1 + 0 - 2);
  EXPECT_DOUBLE_EQ(y(0, 1), 0 + 2 + 12 + 0.25);
  EXPECT_DOUBLE_EQ(y(1, 1), 0 + 0.5 + 0 - 2);
}

TEST(DenseTest, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(2);
  Dense<double> layer(5, 4, rng);
  FillUniform(layer.bias(), 0.5, rng);
  testing::CheckLayerGradients(layer, testing::RandomMatrix(5, 3, rng), rng);
}

TEST(DenseTest, BackwardAccumulatesParameterGradients) {
  std::mt19937_64 rng(3);
  Dense<double> layer(4, 3, rng);
  const Matrix<double> x = testing::RandomMatrix(4, 2, rng);
  const Matrix<double> dy = testing::RandomMatrix(3, 2, rng);
  Matrix<double> y, dx;
  LayerCache<double> cache;
  layer.Forward(x, y, cache);
  layer.Backward(x, y, dy, dx, cache);
  const Matrix<double> once = layer.parameters()[0].grad;
  layer.Backward(x, y, dy, dx, cache);
  EXPECT_TRUE(layer.parameters()[0].grad.isApprox(2.0 * once));
  EXPECT_TRUE(once.isApprox(dy * x.transpose()));
}

TEST(DenseTest, InitialisationIsSeededAndBounded) {
  std::mt19937_64 a(7), b(7), c(8);
  const Dense<float> he_a(64, 32, a, DenseInit::kHeUniform);
  const Dense<float> he_b(64, 32, b, DenseInit::kHeUniform);
  const Dense<float> he_c(64, 32, c, DenseInit::kHeUniform);
  EXPECT_EQ(he_a.weight(), he_b.weight());
  EXPECT_NE(he_a.weight(), he_c.weight());
  const float he_limit = std::sqrt(6.0f / 64.0f);
  EXPECT_LE(he_a.weight().cwiseAbs().maxCoeff(), he_limit);
  // 2048 uniform draws fill the range: the largest is close to the limit.
  EXPECT_GT(he_a.weight().cwiseAbs().maxCoeff(), 0.99f * he_limit);
  EXPECT_TRUE(he_a.bias().isZero(0));

  std::mt19937_64 d(7);
  const Dense<float> glorot(64, 32, d, DenseInit::kGlorotUniform);
  const float glorot_limit = std::sqrt(6.0f / 96.0f);
  EXPECT_LE(glorot.weight().cwiseAbs().maxCoeff(), glorot_limit);
  EXPECT_GT(glorot.weight().cwiseAbs().maxCoeff(), 0.99f * glorot_limit);
}

TEST(DenseTest, WrongInputRowsIsAnError) {
  std::mt19937_64 rng(4);
  const Dense<float> layer(3, 2, rng);
  Matrix<float> y;
  LayerCache<float> cache;
  try {
    layer.Forward(Matrix<float>::Zero(4, 1), y, cache);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 3 rows, got 4"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Dense<float>(0, 2, rng), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::nn
