#include "rlnav/agents/noise.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace rlnav::agents {
namespace {

TEST(NoiseTest, GaussianHasTheConfiguredStandardDeviation) {
  std::mt19937_64 rng(1);
  GaussianNoise noise{0.1};
  Eigen::VectorXd x(2);
  double sum = 0.0, sum2 = 0.0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    noise.Sample(rng, x);
    sum += x[0] + x[1];
    sum2 += x[0] * x[0] + x[1] * x[1];
  }
  const double mean = sum / (2 * n);
  const double std = std::sqrt(sum2 / (2 * n) - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);  // sd of the mean 0.1 / sqrt(1e5) = 3e-4
  EXPECT_NEAR(std, 0.1, 0.0015);  // sd of the std ~ 0.1 / sqrt(2e5) = 2.2e-4
}

// Mean reversion: E[x_k | x_0] = mu + (x_0 - mu) e^{-theta k dt}, averaged over many paths.
TEST(NoiseTest, OrnsteinUhlenbeckRevertsToTheMeanAtRateTheta) {
  const OrnsteinUhlenbeckConfig config{.mean = 0.2, .sigma = 0.1, .theta = 0.15, .dt = 0.1};
  std::mt19937_64 rng(2);
  const int paths = 4000, steps = 100;  // 10 s, e^{-1.5} = 0.223
  Eigen::VectorXd x(1);
  double sum = 0.0;
  for (int p = 0; p < paths; ++p) {
    OrnsteinUhlenbeckNoise noise(config, 1);
    noise.set_value(Eigen::VectorXd::Constant(1, 1.2));
    for (int k = 0; k < steps; ++k)
      noise.Sample(rng, x);
    sum += x[0];
  }
  const double expected = 0.2 + 1.0 * std::exp(-0.15 * 0.1 * steps);
  // Per-path sd at 10 s: sqrt(sigma^2 / 2 theta (1 - e^{-3})) = 0.18, over 4000 paths 0.0028.
  EXPECT_NEAR(sum / paths, expected, 0.012);
  EXPECT_GT(std::abs(expected - 1.2), 0.5);  // the test would notice no reversion
}

TEST(NoiseTest, OrnsteinUhlenbeckStationaryVarianceIsSigmaSquaredOverTwoTheta) {
  const OrnsteinUhlenbeckConfig config{.mean = 0.0, .sigma = 0.1, .theta = 0.15, .dt = 0.1};
  OrnsteinUhlenbeckNoise noise(config, 1);
  EXPECT_DOUBLE_EQ(noise.stationary_variance(), 0.01 / 0.3);
  std::mt19937_64 rng(3);
  Eigen::VectorXd x(1);
  // Many independent paths, each run for 100 s (15 time constants) from the mean.
  double sum2 = 0.0;
  const int paths = 4000;
  for (int p = 0; p < paths; ++p) {
    noise.Reset();
    for (int k = 0; k < 1000; ++k)
      noise.Sample(rng, x);
    sum2 += x[0] * x[0];
  }
  // Variance estimate from 4000 normal samples: relative sd sqrt(2 / 4000) = 2.2 %.
  EXPECT_NEAR(sum2 / paths, 0.01 / 0.3, 0.01 / 0.3 * 0.08);
  // The Euler scheme x' = x + theta (mu - x) dt + sigma sqrt(dt) N would settle at
  // sigma^2 / (theta (2 - theta dt)), 0.75 % higher: the exact scheme is what is implemented.
}

TEST(NoiseTest, OrnsteinUhlenbeckRejectsBadParameters) {
  EXPECT_THROW(OrnsteinUhlenbeckNoise({.theta = 0.0}, 2), std::invalid_argument);
  EXPECT_THROW(OrnsteinUhlenbeckNoise({.dt = -1.0}, 2), std::invalid_argument);
  EXPECT_THROW(OrnsteinUhlenbeckNoise({}, 0), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::agents
