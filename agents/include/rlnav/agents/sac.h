// Soft actor-critic (Section 3.3.3, Table 4.3): a tanh-squashed Gaussian actor, twin critics
// with Polyak targets, and a learned entropy weight alpha.
#pragma once

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/configs.h"
#include "rlnav/nn/optimizer.h"

namespace rlnav::agents {

namespace internal {
class PairRunner;
}  // namespace internal

/// log p(a) of a = tanh(u), u ~ N(mean, e^{2 log_std}), evaluated at the pre-squash value u:
/// log N(u; mean, std) - log(1 - tanh(u)^2), the latter as 2 (log 2 - u - softplus(-2u)) so it
/// stays finite for large |u|.
template <typename T>
T TanhGaussianLogProb(T u, T mean, T log_std) {
  const T z = (u - mean) * std::exp(-log_std);
  const T log_normal = T(-0.5) * z * z - log_std - T(0.91893853320467274178);  // log sqrt(2 pi)
  const T m2u = T(-2) * u;
  const T softplus = m2u > T(0) ? m2u + std::log1p(std::exp(-m2u)) : std::log1p(std::exp(m2u));
  return log_normal - T(2) * (T(0.69314718055994530942) - u - softplus);
}

/// SAC's exploration sample from one actor output `out` ((2 act_dim) values [mean; log_std]):
/// action_i = tanh(mean_i + e^{clamp(log_std_i, log_std_min, log_std_max)} n_i), with n_i ~ N(0, 1)
/// drawn from `rng` for i = 0, 1, ... in turn. SacAgent::Explore and agents::Collector draw their
/// actions with it, so the same RNG state gives the same action.
void SampleTanhGaussianAction(const Eigen::Ref<const Eigen::VectorXf>& out, double log_std_min,
                              double log_std_max, std::mt19937_64& rng,
                              Eigen::Ref<Eigen::VectorXd> action);

class SacAgent final : public Agent {
 public:
  SacAgent(int observation_dim, int action_dim, const SacConfig& config, std::mt19937_64& rng);
  ~SacAgent() override;

  std::string_view algorithm() const override { return "sac"; }
  double discount() const override { return config_.gamma; }
  /// A sample tanh(mean + std * N) of the current policy.
  void Explore(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
               Eigen::Ref<Eigen::VectorXd> action) override;
  UpdateStats Update(const Batch& batch, std::mt19937_64& rng) override;
  /// 2: each critic's share of an update (targets, fit, actor gradient) runs on its own thread.
  void SetUpdateThreads(int threads) override;
  double QValue(const Eigen::Ref<const Eigen::VectorXd>& observation,
                const Eigen::Ref<const Eigen::VectorXd>& action) override;
  void Save(ArchiveWriter& out) const override;
  void Load(const ArchiveReader& in) override;

  /// Soft Bellman targets (1 x B): y = r + gamma (1 - terminal) (min_i Q'_i(s', a') - alpha log
  /// pi(a'|s')), a' = tanh(mean(s') + std(s') * noise), `noise` standard normal (act_dim x B).
  void ComputeTargets(const Batch& batch, const nn::Matrix<float>& noise, nn::Matrix<float>* y);

  /// Current entropy weight alpha = exp(log_alpha).
  double alpha() const { return std::exp(static_cast<double>(log_alpha_[0].value(0, 0))); }
  nn::Sequential<float>& critic(int i) { return critics_[static_cast<std::size_t>(i)]; }
  nn::Sequential<float>& target_critic(int i) {
    return target_critics_[static_cast<std::size_t>(i)];
  }
  long updates() const { return updates_; }

 private:
  // From actor outputs `out` ((2A) x B) and noise: actions a, pre-squash u, clamped log std and
  // per-sample log-probabilities (1 x B).
  void Sample(const nn::Matrix<float>& out, const nn::Matrix<float>& noise);

  SacConfig config_;
  std::unique_ptr<internal::PairRunner> pair_;
  std::vector<nn::Sequential<float>> critics_;
  std::vector<nn::Sequential<float>> target_critics_;
  std::unique_ptr<nn::Adam<float>> actor_adam_;
  std::vector<std::unique_ptr<nn::Adam<float>>> critic_adams_;
  std::vector<nn::Parameter<float>> log_alpha_;  // one 1x1 parameter
  std::vector<nn::Parameter<float>*> log_alpha_ptr_;
  std::unique_ptr<nn::Adam<float>> alpha_adam_;
  long updates_ = 0;
  nn::Sequential<float>::Workspace actor_ws_, value_ws_;
  std::vector<nn::Sequential<float>::Workspace> critic_ws_, target_ws_;
  nn::Matrix<float> action_, pre_tanh_, log_std_, log_prob_, noise_;
  nn::Matrix<float> input_, y_, grad_, dq_, actor_grad_, q_min_, value_input_;
  nn::Matrix<float> q_[2];
  nn::Matrix<float> critic_grad_[2], critic_dq_[2];
};

}  // namespace rlnav::agents
