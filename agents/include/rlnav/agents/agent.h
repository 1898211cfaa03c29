// The learning agents' common interface: an env Policy (deterministic action, for evaluation)
// that can also explore and learn from replayed batches. Networks are float (nn::Sequential).
#pragma once

#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rlnav/agents/configs.h"
#include "rlnav/agents/replay_buffer.h"
#include "rlnav/env/gym.h"
#include "rlnav/io/archive.h"
#include "rlnav/nn/sequential.h"

namespace rlnav::agents {

/// A policy or checkpoint file could not be read as what it claims to be (missing, truncated,
/// checksum mismatch, wrong kind, missing entry, shape mismatch): the error of io's named-entry
/// archive, which both files are. The message names the file.
using CheckpointError = ArchiveError;

/// What one Update did. Fields that the update did not compute are NaN.
struct UpdateStats {
  double critic_loss = std::numeric_limits<double>::quiet_NaN();  ///< mean squared TD error
  double actor_loss = std::numeric_limits<double>::quiet_NaN();   ///< NaN when the actor waited
  double alpha = std::numeric_limits<double>::quiet_NaN();        ///< SAC entropy weight after
};

/// Which head the actor network has.
enum class ActorKind {
  kDeterministic,  ///< DDPG/TD3: output tanh(net(s)), (act_dim) values
  kTanhGaussian,   ///< SAC: net(s) = [mean; log_std] (2 act_dim); deterministic action tanh(mean)
};

/// The actor network of a trained agent as an inference-only Policy (what `rlnav eval` runs).
class ActorPolicy : public Policy {
 public:
  ActorPolicy(nn::Sequential<float> actor, ActorKind kind, int action_dim);
  /// The deterministic action for `input.observation`. Throws std::invalid_argument on a wrong
  /// observation size.
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;
  const nn::Sequential<float>& network() const { return actor_; }
  ActorKind kind() const { return kind_; }
  int action_dim() const { return action_dim_; }

 private:
  nn::Sequential<float> actor_;
  nn::Sequential<float>::Workspace workspace_;
  nn::Matrix<float> input_;
  ActorKind kind_;
  int action_dim_;
};

/// Reads a policy file written by Agent::SavePolicy. Throws CheckpointError if it is not one.
std::unique_ptr<ActorPolicy> LoadPolicy(const std::filesystem::path& path);

/// Parses the bytes of a policy file (Agent::PolicyBytes, or a .policy file's content); `name`
/// names them in messages. Throws CheckpointError as LoadPolicy.
std::unique_ptr<ActorPolicy> ParsePolicy(std::string_view bytes, const std::string& name);

/// An off-policy actor-critic agent. Act (the Policy interface) is deterministic and uses no
/// RNG; Explore and Update take the caller's RNG, so one std::mt19937_64 drives a whole run.
class Agent : public Policy {
 public:
  ~Agent() override = default;

  /// "ddpg", "td3" or "sac".
  virtual std::string_view algorithm() const = 0;
  int observation_dim() const { return observation_dim_; }
  int action_dim() const { return action_dim_; }

  /// The deterministic action (no noise; SAC: tanh of the mean) in [-1, 1]^action_dim.
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;
  /// The exploration action for `observation` (noise or a policy sample), in [-1, 1].
  virtual void Explore(const Eigen::Ref<const Eigen::VectorXd>& observation, std::mt19937_64& rng,
                       Eigen::Ref<Eigen::VectorXd> action) = 0;
  /// Called at the start of every training episode (resets temporally correlated noise).
  virtual void ResetExploration() {}
  /// One gradient update of the critics (and, when due, the actor, entropy weight and targets)
  /// on `batch`.
  virtual UpdateStats Update(const Batch& batch, std::mt19937_64& rng) = 0;
  /// The discount per env step its Bellman targets use (n-step returns need it).
  virtual double discount() const = 0;
  /// Threads an Update may use: 1, or 2 to run the twin critics' halves of the update at once
  /// (SAC). The results are bit-identical for either value; agents with one critic ignore it.
  virtual void SetUpdateThreads(int threads) { (void)threads; }
  /// Critic estimate Q_1(s, a) (Q0 of the training log at the first step of an episode).
  virtual double QValue(const Eigen::Ref<const Eigen::VectorXd>& observation,
                        const Eigen::Ref<const Eigen::VectorXd>& action) = 0;

  /// Every network, optimiser moment, counter and noise state under "agent/..." (checkpoints).
  virtual void Save(ArchiveWriter& out) const = 0;
  /// Restores what Save wrote (same algorithm and architecture, else CheckpointError).
  virtual void Load(const ArchiveReader& in) = 0;

  /// Writes the actor as a policy file (kind "rlnav-policy", algorithm, sizes, parameters).
  void SavePolicy(const std::filesystem::path& path) const;
  /// The bytes SavePolicy writes (how the actor's weights travel to other processes).
  std::string PolicyBytes() const;

  nn::Sequential<float>& actor() { return actor_; }
  const nn::Sequential<float>& actor() const { return actor_; }

 protected:
  Agent(int observation_dim, int action_dim, ActorKind kind, nn::Sequential<float> actor);

  int observation_dim_;
  int action_dim_;
  ActorKind kind_;
  nn::Sequential<float> actor_;
  nn::Sequential<float>::Workspace act_workspace_;
  nn::Matrix<float> act_input_;
};

}  // namespace rlnav::agents
