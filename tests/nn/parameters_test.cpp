#include "rlnav/nn/parameters.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace rlnav::nn {
namespace {

struct TwoParams {
  explicit TwoParams(const char* second_name = "b")
      : b{second_name, Matrix<double>::Zero(1, 1), Matrix<double>(1, 1)} {}
  Parameter<double> a{"a", Matrix<double>::Zero(2, 1), Matrix<double>(2, 1)};
  Parameter<double> b;
  std::vector<Parameter<double>*> list{&a, &b};
  std::span<const Parameter<double>* const> view() const {
    const Parameter<double>* const* data = list.data();
    return {data, list.size()};
  }
};

TEST(ParametersTest, GlobalNormClippingMatchesHandValues) {
  TwoParams p;
  p.a.grad << 3.0, 4.0;
  p.b.grad << 12.0;  // global norm sqrt(9 + 16 + 144) = 13
  EXPECT_DOUBLE_EQ(GlobalGradNorm<double>(p.view()), 13.0);
  EXPECT_DOUBLE_EQ(ClipGradNorm<double>(p.list, 6.5), 13.0);
  EXPECT_DOUBLE_EQ(p.a.grad(0), 1.5);
  EXPECT_DOUBLE_EQ(p.a.grad(1), 2.0);
  EXPECT_DOUBLE_EQ(p.b.grad(0), 6.0);
  EXPECT_DOUBLE_EQ(GlobalGradNorm<double>(p.view()), 6.5);
  // Below the threshold nothing changes.
  EXPECT_DOUBLE_EQ(ClipGradNorm<double>(p.list, 10.0), 6.5);
  EXPECT_DOUBLE_EQ(p.b.grad(0), 6.0);
  EXPECT_THROW(ClipGradNorm<double>(p.list, 0.0), std::invalid_argument);
}

TEST(ParametersTest, ClippingAFloatNetworkAtTheSpecThreshold) {
  Parameter<float> w{"w", Matrix<float>::Zero(2, 2), Matrix<float>(2, 2)};
  w.grad << 6.0f, 0.0f, 0.0f, 8.0f;  // norm 10, threshold 5 (spec §7)
  std::vector<Parameter<float>*> list = {&w};
  EXPECT_DOUBLE_EQ(ClipGradNorm<float>(list, 5.0), 10.0);
  EXPECT_FLOAT_EQ(w.grad(0, 0), 3.0f);
  EXPECT_FLOAT_EQ(w.grad(1, 1), 4.0f);
}

TEST(ParametersTest, ZeroGradAndCount) {
  TwoParams p;
  p.a.grad.setOnes();
  p.b.grad.setOnes();
  ZeroGrad<double>(p.list);
  EXPECT_TRUE(p.a.grad.isZero(0));
  EXPECT_TRUE(p.b.grad.isZero(0));
  EXPECT_EQ(ParameterCount<double>(p.view()), 3);
}

TEST(ParametersTest, CopyAndSoftUpdate) {
  TwoParams src, dst;
  src.a.value << 1.0, 2.0;
  src.b.value << -4.0;
  dst.a.value << 3.0, 6.0;
  dst.b.value << 4.0;
  SoftUpdate<double>(src.view(), dst.list, 0.5);
  EXPECT_DOUBLE_EQ(dst.a.value(0), 2.0);
  EXPECT_DOUBLE_EQ(dst.a.value(1), 4.0);
  EXPECT_DOUBLE_EQ(dst.b.value(0), 0.0);
  SoftUpdate<double>(src.view(), dst.list, 0.0);
  EXPECT_DOUBLE_EQ(dst.a.value(1), 4.0);
  CopyParameters<double>(src.view(), dst.list);
  EXPECT_EQ(dst.a.value, src.a.value);
  EXPECT_EQ(dst.b.value, src.b.value);
}

TEST(ParametersTest, LayoutMismatchIsAnErrorThatLeavesTheTargetUnchanged) {
  TwoParams src, dst("c");
  dst.a.value << 7.0, 8.0;
  try {
    CopyParameters<double>(src.view(), dst.list);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 1 differs: source 'b' (1 x 1), target 'c'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_DOUBLE_EQ(dst.a.value(0), 7.0);
  std::vector<Parameter<double>*> one = {&dst.a};
  EXPECT_THROW(SoftUpdate<double>(src.view(), one, 0.5), std::invalid_argument);
  EXPECT_THROW(SoftUpdate<double>(src.view(), src.list, -0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::nn
