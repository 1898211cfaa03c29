// Proves that FrozenEncoder::Encode at batch 1 never touches the heap (the counter of
// tests/support replaces the process allocator, so this is a binary of its own).
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "rlnav/encoder/frozen_encoder.h"

namespace rlnav {
namespace {

using test::AllocationCount;

TEST(FrozenEncoderAllocTest, CounterSeesEigenAndStandardLibraryAllocations) {
  const long before = AllocationCount();
  {
    std::vector<float> v(100);
    Eigen::MatrixXf m(64, 64);
    m.setZero();
    ASSERT_EQ(v.size() + static_cast<std::size_t>(m.size()), 4196u);
  }
  EXPECT_GE(AllocationCount() - before, 2);
}

TEST(FrozenEncoderAllocTest, EncodeDoesNotAllocate) {
  std::mt19937_64 rng(5);
  InputNormalization n;
  n.scale.setConstant(0.1f);
  const auto encoder = std::make_shared<const FrozenEncoder>(EncoderClassifier(rng, n));
  const ObservationEncoder& interface = *encoder;
  EdgeMatrix edges(10, 3);
  for (int r = 0; r < 10; ++r)
    edges.row(r) << 0.3 * r - 1.0, 0.1 * r, 10.0 - r;
  Eigen::VectorXd z(16);
  Eigen::Matrix<double, 16, 4> columns;  // a Ref into a fixed-size block, as envs may pass
  const long before = AllocationCount();
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    edges(9, 2) = 0.5 + 0.01 * i;
    interface.Encode(edges, z);
    interface.Encode(edges, columns.col(i % 4));
    sum += z(0);
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(z.isApprox(columns.col(3)));
}

}  // namespace
}  // namespace rlnav
