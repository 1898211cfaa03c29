// DDPG and TD3 (Sections 3.3.1-3.3.2, Table 4.3): a deterministic tanh actor and one (DDPG) or
// two (TD3) Q critics on [s; a], Polyak-averaged target networks.
#pragma once

#include <memory>
#include <random>
#include <string_view>
#include <vector>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/configs.h"
#include "rlnav/agents/noise.h"
#include "rlnav/nn/optimizer.h"

namespace rlnav::agents {

/// Shared implementation of DDPG (one critic, actor every update, Gaussian noise) and TD3.
class DeterministicAgent : public Agent {
 public:
  std::string_view algorithm() const override { return twin_ ? "td3" : "ddpg"; }
  double discount() const override { return options_.common.gamma; }
  void Explore(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
               Eigen::Ref<Eigen::VectorXd> action) override;
  void ResetExploration() override;
  UpdateStats Update(const Batch& batch, std::mt19937_64& rng) override;
  double QValue(const Eigen::Ref<const Eigen::VectorXd>& observation,
                const Eigen::Ref<const Eigen::VectorXd>& action) override;
  void Save(ArchiveWriter& out) const override;
  void Load(const ArchiveReader& in) override;

  /// Bellman targets (1 x B): y = r + gamma (1 - terminal) min_i Q'_i(s', a'), with
  /// a' = clip(mu'(s') + clip(target_noise * noise, +-clip), -1, 1) for TD3 (`noise` is
  /// standard normal, act_dim x B) and a' = mu'(s') for DDPG (`noise` ignored, may be empty).
  void ComputeTargets(const Batch& batch, const nn::Matrix<float>& noise, nn::Matrix<float>* y);

  int num_critics() const { return twin_ ? 2 : 1; }
  nn::Sequential<float>& critic(int i) { return critics_[static_cast<std::size_t>(i)]; }
  nn::Sequential<float>& target_critic(int i) {
    return target_critics_[static_cast<std::size_t>(i)];
  }
  nn::Sequential<float>& target_actor() { return target_actor_; }
  /// Critic updates so far.
  long updates() const { return updates_; }

 public:
  /// DdpgConfig or Td3Config, and which of the two.
  struct Options {
    bool twin = false;  ///< TD3
    ActorCriticConfig common{};
    double gaussian_std = 0.0;                           ///< DDPG's noise
    OrnsteinUhlenbeckConfig ou{};                        ///< TD3's noise
    double target_noise = 0.0, target_noise_clip = 0.0;  ///< TD3
    int policy_delay = 1;
    /// DDPG with MATLAB's noise (OU, or a decaying Gaussian) instead of gaussian_std's.
    bool matlab_noise = false;
    MatlabActionNoiseConfig matlab{};  ///< its parameters
  };

 protected:
  DeterministicAgent(int observation_dim, int action_dim, const Options& options,
                     std::mt19937_64& rng);

 private:
  Options options_;
  bool twin_;
  nn::Sequential<float> target_actor_;
  std::vector<nn::Sequential<float>> critics_;
  std::vector<nn::Sequential<float>> target_critics_;
  std::unique_ptr<nn::Adam<float>> actor_adam_;
  std::vector<std::unique_ptr<nn::Adam<float>>> critic_adams_;
  OrnsteinUhlenbeckNoise ou_;
  MatlabActionNoise matlab_noise_;  // used only with options_.matlab_noise
  long updates_ = 0;
  // Preallocated batch buffers.
  nn::Sequential<float>::Workspace actor_ws_, target_actor_ws_, value_ws_;
  std::vector<nn::Sequential<float>::Workspace> critic_ws_, target_ws_;
  nn::Matrix<float> next_action_, next_input_, input_, y_, grad_, dq_, noise_, value_input_;
  Eigen::VectorXd explore_noise_;
};

/// DDPG with DdpgConfig; networks initialised from `rng`.
class DdpgAgent final : public DeterministicAgent {
 public:
  DdpgAgent(int observation_dim, int action_dim, const DdpgConfig& config, std::mt19937_64& rng);
};

/// TD3 with Td3Config; networks initialised from `rng`.
class Td3Agent final : public DeterministicAgent {
 public:
  Td3Agent(int observation_dim, int action_dim, const Td3Config& config, std::mt19937_64& rng);
};

}  // namespace rlnav::agents
