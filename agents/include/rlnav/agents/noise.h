// Exploration noise for the deterministic-policy agents (Table 4.3): Gaussian for DDPG,
// Ornstein-Uhlenbeck for TD3, and MATLAB's decaying Gaussian/OU models as a DDPG option. Each
// Sample takes the RNG explicitly; no distribution object keeps state between calls, so the RNG
// state alone (plus the OU value) determines what comes next.
#pragma once

#include <random>

#include <Eigen/Core>

#include "rlnav/agents/configs.h"

namespace rlnav::agents {

/// Independent N(0, std^2) per action element.
struct GaussianNoise {
  double std = 0.1;  ///< standard deviation, in normalised action units

  /// Writes one sample into `out` (its size is the action size).
  void Sample(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> out) const;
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

/// MATLAB Reinforcement Learning Toolbox's exploration noise models, as its documentation gives
/// them (rl.option.GaussianActionNoise, rl.option.OrnsteinUhlenbeckActionNoise; R2021a+ names):
/// per action element, with s the current standard deviation,
///   Gaussian:            x = s N
///   Ornstein-Uhlenbeck:  x' = x + theta (0 - x) Ts + s sqrt(Ts) N   (Euler-Maruyama, mean 0)
/// and after every sample s <- max(s (1 - std_decay_rate), std_min). Reset (an episode start) puts
/// the OU value back to 0 and keeps s: the decay runs over the whole training. The Euler OU
/// settles at variance s^2 Ts / (1 - (1 - theta Ts)^2) = s^2 / (theta (2 - theta Ts)).
struct MatlabActionNoiseConfig {
  bool ornstein_uhlenbeck = false;  ///< OU (MATLAB's DDPG default) instead of Gaussian
  double std = 0.1;                 ///< initial s, action units (OU: per sqrt(second))
  double std_decay_rate = 0.0;      ///< StandardDeviationDecayRate, per sample, in [0, 1)
  double std_min = 0.0;             ///< StandardDeviationMin, action units, <= std
  double mean_attraction = 0.15;    ///< MeanAttractionConstant theta, 1/s (OU)
  double sample_time = 0.1;         ///< the agent's SampleTime Ts, s (OU)
};

/// The process of MatlabActionNoiseConfig; its state is the OU value and the current s.
class MatlabActionNoise {
 public:
  /// Throws std::invalid_argument, naming the field, on std or std_min < 0 or not finite,
  /// std_min > std, std_decay_rate outside [0, 1), or (OU) sample_time <= 0 or
  /// mean_attraction * sample_time outside (0, 2) (MATLAB's stability condition), or dim < 1.
  MatlabActionNoise(const MatlabActionNoiseConfig& config, int dim);

  /// Writes one sample into `out` (size dim), then decays the standard deviation.
  void Sample(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> out);
  /// OU value back to 0; the standard deviation is kept.
  void Reset();
  /// The standard deviation the next sample uses.
  double std() const { return std_; }
  /// The OU value (zeros for Gaussian).
  const Eigen::VectorXd& value() const { return x_; }
  /// Overwrites the state (checkpoint restore). Throws std::invalid_argument on a wrong size or
  /// a negative or non-finite std.
  void SetState(double std, const Eigen::Ref<const Eigen::VectorXd>& value);
  const MatlabActionNoiseConfig& config() const { return config_; }

 private:
  MatlabActionNoiseConfig config_;
  double std_;
  Eigen::VectorXd x_;
};

}  // namespace rlnav::agents
