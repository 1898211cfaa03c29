// Exploration noise for the deterministic-policy agents (Table 4.3): Gaussian for DDPG,
// Ornstein-Uhlenbeck for TD3. Each Sample takes the RNG explicitly; no distribution object keeps
// state between calls, so the RNG state alone (plus the OU value) determines what comes next.
#pragma once

#include <random>

#include <Eigen/Core>

namespace rlnav::agents {

/// Independent N(0, std^2) per action element.
struct GaussianNoise {
  double std = 0.1;  ///< standard deviation, in normalised action units

  /// Writes one sample into `out` (its size is the action size).
  void Sample(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> out) const;
};

/// Ornstein-Uhlenbeck process dx = theta (mean - x) dt + sigma dW, sampled with its exact
/// discretisation x' = mean + (x - mean) e^{-theta dt} + sigma sqrt((1 - e^{-2 theta dt}) / (2
/// theta)) N, so the stationary variance is sigma^2 / (2 theta) for any dt, as for the continuous
/// process.
struct OrnsteinUhlenbeckConfig {
  double mean = 0.0;    ///< long-run mean mu, action units
  double sigma = 0.1;   ///< diffusion sigma, action units per sqrt(s) (Table 4.3: 0.1)
  double theta = 0.15;  ///< mean attraction, 1/s (MATLAB's default 0.15)
  double dt = 0.1;      ///< s between samples (the control period, Table 4.4)
};

class OrnsteinUhlenbeckNoise {
 public:
  /// Throws std::invalid_argument if theta, dt or sigma is not positive, or dim < 1.
  OrnsteinUhlenbeckNoise(const OrnsteinUhlenbeckConfig& config, int dim);

  /// Advances the process one step and writes the new value into `out`.
  void Sample(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> out);
  /// Sets the value back to the mean (start of an episode).
  void Reset();
  /// The current value.
  const Eigen::VectorXd& value() const { return x_; }
  /// Overwrites the current value (checkpoint restore); size must be dim.
  void set_value(const Eigen::Ref<const Eigen::VectorXd>& x);
  const OrnsteinUhlenbeckConfig& config() const { return config_; }
  /// sigma^2 / (2 theta): the variance the process settles to.
  double stationary_variance() const;

 private:
  OrnsteinUhlenbeckConfig config_;
  Eigen::VectorXd x_;
  double decay_;     // e^{-theta dt}
  double step_std_;  // sigma sqrt((1 - e^{-2 theta dt}) / (2 theta))
};

}  // namespace rlnav::agents
