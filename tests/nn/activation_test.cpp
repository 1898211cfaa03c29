#include "rlnav/nn/activation.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "gradient_check.h"

namespace rlnav::nn {
namespace {

Matrix<double> Apply(Activation f, const Matrix<double>& x) {
  ActivationLayer<double> layer(f, x.rows());
  Matrix<double> y;
  LayerCache<double> cache;
  layer.Forward(x, y, cache);
  return y;
}

TEST(ActivationTest, ForwardMatchesClosedForms) {
  Matrix<double> x(4, 1);
  x << -2.0, -0.0, 0.5, 3.0;
  const Matrix<double> relu = Apply(Activation::kRelu, x);
  EXPECT_EQ(relu(0), 0.0);
  EXPECT_EQ(relu(1), 0.0);
  EXPECT_EQ(relu(2), 0.5);
  EXPECT_EQ(relu(3), 3.0);
  const Matrix<double> th = Apply(Activation::kTanh, x);
  const Matrix<double> sg = Apply(Activation::kSigmoid, x);
  for (Index i = 0; i < 4; ++i) {
    EXPECT_NEAR(th(i), std::tanh(x(i)), 1e-15);
    EXPECT_NEAR(sg(i), 1.0 / (1.0 + std::exp(-x(i))), 1e-15);
  }
}

TEST(ActivationTest, SigmoidSaturatesWithoutNaN) {
  Matrix<float> x(2, 1);
  x << -200.0f, 200.0f;
  ActivationLayer<float> layer(Activation::kSigmoid, 2);
  Matrix<float> y;
  LayerCache<float> cache;
  layer.Forward(x, y, cache);
  EXPECT_EQ(y(0), 0.0f);
  EXPECT_EQ(y(1), 1.0f);
}

class ActivationGradientTest : public ::testing::TestWithParam<Activation> {};

TEST_P(ActivationGradientTest, MatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  Matrix<double> x = testing::RandomMatrix(6, 3, rng);
  // Keep ReLU inputs away from its kink so that the central difference is well defined.
  x = x.unaryExpr([](double v) { return v < 0 ? v - 0.1 : v + 0.1; });
  ActivationLayer<double> layer(GetParam(), 6);
  testing::CheckLayerGradients(layer, x, rng);
}

INSTANTIATE_TEST_SUITE_P(All, ActivationGradientTest,
                         ::testing::Values(Activation::kRelu, Activation::kTanh,
                                           Activation::kSigmoid));

TEST(ActivationTest, ReluGradientIsMaskedByOutput) {
  ActivationLayer<double> layer(Activation::kRelu, 3);
  Matrix<double> x(3, 1), y, dx;
  x << -1.0, 0.0, 2.0;
  LayerCache<double> cache;
  layer.Forward(x, y, cache);
  layer.Backward(x, y, Matrix<double>::Constant(3, 1, 5.0), dx, cache);
  EXPECT_EQ(dx(0), 0.0);
  EXPECT_EQ(dx(1), 0.0);
  EXPECT_EQ(dx(2), 5.0);
}

TEST(ActivationTest, InvalidConstructionIsAnError) {
  EXPECT_THROW(ActivationLayer<float>(Activation::kNone, 3), std::invalid_argument);
  EXPECT_THROW(ActivationLayer<float>(Activation::kTanh, 0), std::invalid_argument);
  EXPECT_EQ(ActivationLayer<float>(Activation::kTanh, 1).kind(), "tanh");
}

}  // namespace
}  // namespace rlnav::nn
