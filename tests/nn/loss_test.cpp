#include "rlnav/nn/loss.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "gradient_check.h"

namespace rlnav::nn {
namespace {

TEST(LossTest, MseMatchesHandValues) {
  Matrix<double> p(1, 3), y(1, 3), grad;
  p << 1.0, 2.0, 4.0;
  y << 0.0, 2.0, 1.0;
  EXPECT_DOUBLE_EQ(MseLoss<double>(p, y, &grad), (1.0 + 0.0 + 9.0) / 3.0);
  EXPECT_DOUBLE_EQ(grad(0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(grad(1), 0.0);
  EXPECT_DOUBLE_EQ(grad(2), 2.0);
  EXPECT_DOUBLE_EQ(MseLoss<double>(p, y), 10.0 / 3.0);
}

TEST(LossTest, BceWithLogitsMatchesTheNaiveFormulaWhereItIsSafe) {
  Matrix<double> z(2, 2), y(2, 2), grad;
  z << -1.5, 0.0, 0.7, 3.0;
  y << 0.0, 1.0, 1.0, 0.25;
  double expected = 0.0;
  for (Index k = 0; k < 4; ++k) {
    const double s = 1.0 / (1.0 + std::exp(-z(k)));
    expected += -(y(k) * std::log(s) + (1.0 - y(k)) * std::log(1.0 - s));
  }
  EXPECT_NEAR(BceWithLogitsLoss<double>(z, y, &grad), expected / 4.0, 1e-15);
  for (Index k = 0; k < 4; ++k) {
    EXPECT_NEAR(grad(k), (1.0 / (1.0 + std::exp(-z(k))) - y(k)) / 4.0, 1e-16);
  }
}

TEST(LossTest, BceWithLogitsIsStableForLargeLogits) {
  Matrix<float> z(1, 4), y(1, 4), grad;
  z << 100.0f, -100.0f, 100.0f, -100.0f;
  y << 1.0f, 0.0f, 0.0f, 1.0f;
  // Confident and right: ≈ e^{-100}; confident and wrong: ≈ 100 each.
  const float loss = BceWithLogitsLoss<float>(z, y, &grad);
  EXPECT_TRUE(std::isfinite(loss));
  EXPECT_NEAR(loss, 200.0f / 4.0f, 1e-4f);
  EXPECT_NEAR(grad(0), 0.0f, 1e-30f);
  EXPECT_NEAR(grad(2), 0.25f, 1e-7f);
  EXPECT_NEAR(grad(3), -0.25f, 1e-7f);
}

TEST(LossTest, GradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(41);
  Matrix<double> z = 3.0 * testing::RandomMatrix(2, 5, rng);
  const Matrix<double> target = testing::RandomMatrix(2, 5, rng);
  const Matrix<double> labels = (target.array() > 0).cast<double>();
  Matrix<double> g_mse, g_bce;
  MseLoss<double>(z, target, &g_mse);
  BceWithLogitsLoss<double>(z, labels, &g_bce);
  for (Index k = 0; k < z.size(); ++k) {
    EXPECT_TRUE(testing::Close(
        g_mse(k),
        testing::NumericDerivative([&] { return MseLoss<double>(z, target); }, z.data() + k),
        testing::kTolerance, "mse"));
    EXPECT_TRUE(
        testing::Close(g_bce(k),
                       testing::NumericDerivative(
                           [&] { return BceWithLogitsLoss<double>(z, labels); }, z.data() + k),
                       testing::kTolerance, "bce"));
  }
}

TEST(LossTest, ShapeMismatchIsAnError) {
  try {
    MseLoss<float>(Matrix<float>::Zero(1, 3), Matrix<float>::Zero(1, 2));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(1 x 3) and (1 x 2)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BceWithLogitsLoss<float>(Matrix<float>(0, 0), Matrix<float>(0, 0)),
               std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::nn
