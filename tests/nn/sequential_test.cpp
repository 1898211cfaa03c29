#include "rlnav/nn/sequential.h"

#include <array>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "gradient_check.h"
#include "rlnav/nn/dense.h"
#include "rlnav/nn/loss.h"
#include "rlnav/nn/lstm.h"

namespace rlnav::nn {
namespace {

// LSTM(3 -> hidden) over `steps`, z = tanh(Dense(hidden -> 4)(h_T)), head Dense(4 -> 1): the
// encoder's structure at a smaller size.
template <typename T>
Sequential<T> MakeEncoderLike(Index hidden, Index steps, std::mt19937_64& rng) {
  Sequential<T> net;
  net.template Emplace<Lstm<T>>(3, hidden, steps, rng);
  net.template Emplace<Dense<T>>(hidden, 4, rng);
  net.template Emplace<ActivationLayer<T>>(Activation::kTanh, 4);
  net.template Emplace<Dense<T>>(4, 1, rng);
  return net;
}

TEST(SequentialTest, MlpWithMseGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(31);
  const std::array<Index, 4> sizes = {5, 8, 8, 2};
  Sequential<double> net = MakeMlp<double>(sizes, Activation::kRelu, Activation::kTanh, rng);
  for (Parameter<double>* p : net.parameters()) {
    if (p->name.ends_with("bias")) FillUniform(p->value, 0.1, rng);
  }
  const Matrix<double> target = testing::RandomMatrix(2, 4, rng);
  testing::CheckNetworkGradients(
      net, testing::RandomMatrix(5, 4, rng),
      [&](const Matrix<double>& y, Matrix<double>* dy) { return MseLoss<double>(y, target, dy); });
}

TEST(SequentialTest, LstmDenseWithBceGradientsMatchFiniteDifferences) {
  std::mt19937_64 rng(32);
  Sequential<double> net = MakeEncoderLike<double>(6, 5, rng);
  Matrix<double> labels(1, 3);
  labels << 1, 0, 1;
  testing::CheckNetworkGradients(net, testing::RandomMatrix(15, 3, rng),
                                 [&](const Matrix<double>& y, Matrix<double>* dy) {
                                   return BceWithLogitsLoss<double>(y, labels, dy);
                                 });
}

TEST(SequentialTest, FloatGradientsAgreeWithDouble) {
  // Same seed, same architecture: the float gradients are the double ones up to float rounding.
  // Stated tolerance for float: 1e-4 relative to the largest gradient entry of each tensor.
  std::mt19937_64 rng_f(33), rng_d(33), rng_x(34);
  Sequential<float> net_f = MakeEncoderLike<float>(32, 10, rng_f);
  Sequential<double> net_d = MakeEncoderLike<double>(32, 10, rng_d);
  const Matrix<double> x = testing::RandomMatrix(30, 8, rng_x);
  Matrix<double> labels = (testing::RandomMatrix(1, 8, rng_x).array() > 0).cast<double>();
  typename Sequential<float>::Workspace ws_f;
  typename Sequential<double>::Workspace ws_d;
  Matrix<float> dy_f;
  Matrix<double> dy_d;
  const Matrix<float> labels_f = labels.cast<float>();
  BceWithLogitsLoss<float>(net_f.Forward(x.cast<float>(), ws_f), labels_f, &dy_f);
  BceWithLogitsLoss<double>(net_d.Forward(x, ws_d), labels, &dy_d);
  const Matrix<float>& dx_f = net_f.Backward(dy_f, ws_f);
  const Matrix<double>& dx_d = net_d.Backward(dy_d, ws_d);
  EXPECT_LE((dx_f.cast<double>() - dx_d).cwiseAbs().maxCoeff(), 1e-4 * dx_d.cwiseAbs().maxCoeff());
  for (Index k = 0; k < static_cast<Index>(net_d.parameters().size()); ++k) {
    const Matrix<double>& gd = net_d.parameters()[k]->grad;
    const Matrix<double> gf = net_f.parameters()[k]->grad.cast<double>();
    EXPECT_LE((gf - gd).cwiseAbs().maxCoeff(), 1e-4 * gd.cwiseAbs().maxCoeff())
        << net_d.parameters()[k]->name;
  }
}

TEST(SequentialTest, MakeMlpBuildsTheCriticShape) {
  std::mt19937_64 rng(35);
  const std::array<Index, 5> sizes = {24, 128, 128, 128, 1};
  const Sequential<float> net = MakeMlp<float>(sizes, Activation::kRelu, Activation::kNone, rng);
  EXPECT_EQ(net.size(), 7);  // 4 Dense + 3 ReLU
  EXPECT_EQ(net.input_size(), 24);
  EXPECT_EQ(net.output_size(), 1);
  EXPECT_EQ(net.parameter_count(), 24 * 128 + 128 + 2 * (128 * 128 + 128) + 128 + 1);
  EXPECT_EQ(net.parameters().size(), 8u);
  EXPECT_EQ(net.parameters()[0]->name, "0.dense.weight");
  EXPECT_EQ(net.parameters()[7]->name, "6.dense.bias");
  EXPECT_EQ(net.layer(1).kind(), "relu");
}

TEST(SequentialTest, ShapeErrorsNameTheLayer) {
  std::mt19937_64 rng(36);
  Sequential<float> net;
  net.Emplace<Dense<float>>(4, 3, rng);
  try {
    net.Emplace<Dense<float>>(5, 2, rng);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("layer 1 (dense) takes 5 inputs but the network outputs 3"),
        std::string::npos)
        << e.what();
  }
  typename Sequential<float>::Workspace ws;
  EXPECT_THROW(net.Forward(Matrix<float>::Zero(5, 1), ws), std::invalid_argument);
  net.Forward(Matrix<float>::Zero(4, 2), ws);
  EXPECT_THROW(net.Backward(Matrix<float>::Zero(3, 1), ws), std::invalid_argument);
  Sequential<float> empty;
  EXPECT_THROW(empty.Forward(Matrix<float>::Zero(1, 1), ws), std::invalid_argument);
}

TEST(SequentialTest, WorkspacesAreIndependent) {
  std::mt19937_64 rng(37);
  const std::array<Index, 3> sizes = {3, 6, 2};
  const Sequential<float> net = MakeMlp<float>(sizes, Activation::kRelu, Activation::kNone, rng);
  const Matrix<float> batch = testing::RandomMatrix(3, 5, rng).cast<float>();
  typename Sequential<float>::Workspace train, act;
  const Matrix<float> y_batch = net.Forward(batch, train);
  for (Index b = 0; b < 5; ++b) {
    const Matrix<float>& y1 = net.Forward(batch.col(b), act);
    EXPECT_TRUE(y1.isApprox(y_batch.col(b), 1e-6f));
  }
  EXPECT_EQ(train.activations.back().cols(), 5);  // untouched by the batch-1 calls
}

TEST(SequentialTest, CopyIsDeepAndCopyParametersFromSynchronises) {
  std::mt19937_64 rng(38);
  const std::array<Index, 3> sizes = {3, 4, 1};
  Sequential<double> a = MakeMlp<double>(sizes, Activation::kTanh, Activation::kNone, rng);
  Sequential<double> b = a;
  b.parameters()[0]->value(0, 0) += 1.0;
  EXPECT_NE(a.parameters()[0]->value(0, 0), b.parameters()[0]->value(0, 0));
  EXPECT_EQ(b.parameters()[0]->name, "0.dense.weight");
  b.CopyParametersFrom(a);
  for (std::size_t k = 0; k < a.parameters().size(); ++k) {
    EXPECT_EQ(a.parameters()[k]->value, b.parameters()[k]->value);
  }
  Sequential<double> other =
      MakeMlp<double>(std::array<Index, 3>{3, 5, 1}, Activation::kTanh, Activation::kNone, rng);
  try {
    other.CopyParametersFrom(a);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parameter 0 differs"), std::string::npos) << e.what();
  }
}

TEST(SequentialTest, SoftUpdateFromIsPolyakAveraging) {
  std::mt19937_64 rng(39);
  const std::array<Index, 2> sizes = {2, 2};
  Sequential<double> source = MakeMlp<double>(sizes, Activation::kNone, Activation::kNone, rng);
  Sequential<double> target = source;
  source.parameters()[0]->value << 1, 2, 3, 4;
  target.parameters()[0]->value << 10, 20, 30, 40;
  target.SoftUpdateFrom(source, 0.25);
  Matrix<double> expected(2, 2);
  expected << 0.25 * 1 + 0.75 * 10, 0.25 * 2 + 0.75 * 20, 0.25 * 3 + 0.75 * 30,
      0.25 * 4 + 0.75 * 40;
  EXPECT_TRUE(target.parameters()[0]->value.isApprox(expected, 1e-15));
  EXPECT_THROW(target.SoftUpdateFrom(source, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::nn
