#include "rlnav/nn/init.h"

#include <random>

#include <gtest/gtest.h>

namespace rlnav::nn {
namespace {

TEST(InitTest, UniformUnitUsesTopBitsOfOneDraw) {
  std::mt19937_64 a(42), b(42);
  const double u = UniformUnit(a);
  EXPECT_EQ(u, static_cast<double>(b() >> 11) / 9007199254740992.0);
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
}

TEST(InitTest, FillUniformCoversRangeWithMeanNearZero) {
  std::mt19937_64 rng(5);
  Matrix<double> m(100, 100);
  FillUniform(m, 0.5, rng);
  EXPECT_LE(m.cwiseAbs().maxCoeff(), 0.5);
  EXPECT_GT(m.maxCoeff(), 0.49);
  EXPECT_LT(m.minCoeff(), -0.49);
  // Mean of 10^4 draws of U(-0.5, 0.5): standard error 0.0029.
  EXPECT_NEAR(m.mean(), 0.0, 0.015);
}

TEST(InitTest, FloatAndDoubleAgreeForTheSameSeed) {
  std::mt19937_64 a(9), b(9);
  Matrix<float> f(7, 5);
  Matrix<double> d(7, 5);
  FillUniform(f, 1.0, a);
  FillUniform(d, 1.0, b);
  EXPECT_EQ(f, d.cast<float>());
}

}  // namespace
}  // namespace rlnav::nn
