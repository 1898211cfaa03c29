#include "rlnav/agents/noise.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rlnav::agents {

void GaussianNoise::Sample(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> out) const {
  std::normal_distribution<double> normal(0.0, std);
  for (Eigen::Index i = 0; i < out.size(); ++i)
    out[i] = normal(rng);
}

OrnsteinUhlenbeckNoise::OrnsteinUhlenbeckNoise(const OrnsteinUhlenbeckConfig& config, int dim)
    : config_(config) {
  if (!(config.theta > 0.0) || !(config.dt > 0.0) || !(config.sigma > 0.0) || dim < 1) {
    throw std::invalid_argument(
        "OrnsteinUhlenbeckConfig: theta, dt and sigma must be > 0 and dim >= 1, got theta " +
        std::to_string(config.theta) + ", dt " + std::to_string(config.dt) + ", sigma " +
        std::to_string(config.sigma) + ", dim " + std::to_string(dim));
  }
  x_ = Eigen::VectorXd::Constant(dim, config.mean);
  decay_ = std::exp(-config.theta * config.dt);
  step_std_ = config.sigma *
              std::sqrt((1.0 - std::exp(-2.0 * config.theta * config.dt)) / (2.0 * config.theta));
}

void OrnsteinUhlenbeckNoise::Sample(std::mt19937_64& rng, Eigen::Ref<Eigen::VectorXd> out) {
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Eigen::Index i = 0; i < x_.size(); ++i)
    x_[i] = config_.mean + (x_[i] - config_.mean) * decay_ + step_std_ * normal(rng);
  out = x_;
}

void OrnsteinUhlenbeckNoise::Reset() {
  x_.setConstant(config_.mean);
}

void OrnsteinUhlenbeckNoise::set_value(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != x_.size()) {
    throw std::invalid_argument("OrnsteinUhlenbeckNoise::set_value: expected size " +
                                std::to_string(x_.size()) + ", got " + std::to_string(x.size()));
  }
  x_ = x;
}

double OrnsteinUhlenbeckNoise::stationary_variance() const {
  return config_.sigma * config_.sigma / (2.0 * config_.theta);
}

}  // namespace rlnav::agents
