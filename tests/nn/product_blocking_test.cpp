// Matrix products are blocked for fixed cache sizes, not the CPU's (issue 27, goal 2).
#include "rlnav/nn/product_blocking.h"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Core>

namespace rlnav::nn {
namespace {

TEST(ProductBlocking, IsFixedBeforeMain) {
  EXPECT_EQ(Eigen::l1CacheSize(), kProductBlockingL1);
  EXPECT_EQ(Eigen::l2CacheSize(), kProductBlockingL2);
  EXPECT_EQ(Eigen::l3CacheSize(), kProductBlockingL3);
}

// Why: the same product rounds differently when Eigen blocks it for another CPU's caches (k = 384
// is one block at the fixed 48 KiB L1 and blocks of 200 at a 32 KiB one), and FixProductBlocking
// gives back the result of the fixed sizes bit for bit.
TEST(ProductBlocking, AProductRoundsByTheCacheSizesItIsBlockedFor) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
  Eigen::MatrixXf a(256, 384);
  Eigen::MatrixXf b(384, 64);
  for (Eigen::Index i = 0; i < a.size(); ++i)
    a.data()[i] = uniform(rng);
  for (Eigen::Index i = 0; i < b.size(); ++i)
    b.data()[i] = uniform(rng);

  const Eigen::MatrixXf fixed = a * b;
  Eigen::setCpuCacheSizes(32 * 1024, 1024 * 1024, 32 * 1024 * 1024);  // a common Intel L1
  const Eigen::MatrixXf other = a * b;
  FixProductBlocking();
  const Eigen::MatrixXf again = a * b;

  EXPECT_GT((fixed.array() != other.array()).count(), fixed.size() / 2);
  EXPECT_TRUE((fixed.array() == again.array()).all());
  EXPECT_EQ(Eigen::l1CacheSize(), kProductBlockingL1);
}

}  // namespace
}  // namespace rlnav::nn
