// Proves that batch-1 inference does not touch the heap once a workspace is warm (the counter of
// tests/support replaces the process allocator, so this is a binary of its own).

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "rlnav/nn/dense.h"
#include "rlnav/nn/lstm.h"
#include "rlnav/nn/sequential.h"

namespace rlnav::nn {
namespace {

using rlnav::test::AllocationCount;

TEST(SequentialAllocTest, CounterSeesEigenAndStandardLibraryAllocations) {
  const long before = AllocationCount();
  {
    std::vector<float> v(100);
    Matrix<float> m(64, 64);
    m.setZero();
    EXPECT_EQ(v.size() + static_cast<std::size_t>(m.size()), 100u + 4096u);
  }
  EXPECT_GE(AllocationCount() - before, 2);
}

TEST(SequentialAllocTest, CriticMlpBatchOneForwardDoesNotAllocate) {
  std::mt19937_64 rng(51);
  const std::array<Index, 5> sizes = {24, 128, 128, 128, 1};
  const Sequential<float> net = MakeMlp<float>(sizes, Activation::kRelu, Activation::kNone, rng);
  typename Sequential<float>::Workspace ws;
  Matrix<float> x = Matrix<float>::Constant(24, 1, 0.1f);
  const Vector<float> v = Vector<float>::Constant(24, -0.2f);
  const Matrix<float> batch = Matrix<float>::Constant(24, 4, 0.3f);
  net.Forward(x, ws);  // warm-up sizes the workspace

  const long before = AllocationCount();
  float sum = 0.0f;
  for (int k = 0; k < 100; ++k) {
    x(0, 0) = 0.01f * static_cast<float>(k);
    sum += net.Forward(x, ws)(0, 0);
    sum += net.Forward(v, ws)(0, 0);
    sum += net.Forward(batch.col(k % 4), ws)(0, 0);
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SequentialAllocTest, EncoderBatchOneForwardDoesNotAllocate) {
  std::mt19937_64 rng(52);
  Sequential<float> encoder;
  encoder.Emplace<Lstm<float>>(3, 32, 10, rng);
  encoder.Emplace<Dense<float>>(32, 16, rng);
  encoder.Emplace<ActivationLayer<float>>(Activation::kTanh, 16);
  typename Sequential<float>::Workspace ws;
  Eigen::Matrix<double, 10, 3, Eigen::RowMajor> obstacles;
  for (Index t = 0; t < 10; ++t)
    obstacles.row(t) << 0.1 * t, -0.2 * t, 10.0 - t;
  Matrix<float> x(30, 1);
  PackSequence(obstacles, 0, x);
  encoder.Forward(x, ws);

  const long before = AllocationCount();
  float sum = 0.0f;
  for (int k = 0; k < 100; ++k) {
    obstacles(9, 2) = 0.5 + 0.01 * k;
    PackSequence(obstacles, 0, x);
    sum += encoder.Forward(x, ws).sum();
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SequentialAllocTest, ChangingTheBatchSizeDoesAllocate) {
  // The counter is not blind to workspace growth: a larger batch re-sizes the buffers.
  std::mt19937_64 rng(53);
  const std::array<Index, 3> sizes = {4, 16, 1};
  const Sequential<float> net = MakeMlp<float>(sizes, Activation::kRelu, Activation::kNone, rng);
  typename Sequential<float>::Workspace ws;
  net.Forward(Matrix<float>::Zero(4, 1), ws);
  const Matrix<float> big = Matrix<float>::Zero(4, 64);
  const long before = AllocationCount();
  net.Forward(big, ws);
  EXPECT_GT(AllocationCount() - before, 0);
}

}  // namespace
}  // namespace rlnav::nn
