// Experience collection apart from the learner (Ape-X, docs/distributed.md): a Collector steps a
// VectorEnv with a SAC actor whose weights arrive as policy bytes and hands out the transitions;
// a ReplayLearner takes transitions from any number of collectors into its replay buffer, updates
// its agent and gives its actor back as policy bytes. Neither knows about processes: the Python
// layer (rlnav.distributed.train_apex) runs collectors in Ray actors and the learner on the
// driver.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/replay_buffer.h"
#include "rlnav/agents/trainer.h"
#include "rlnav/env/gym.h"
#include "rlnav/env/vector_env.h"

namespace rlnav::agents {

/// Deterministic evaluation (Table 4.4): `episodes` episodes of `policy` (Act) on `env`, episode
/// i reset with seed first_seed + i; returns the mean total reward. What Trainer::Evaluate runs.
double EvaluatePolicy(Env& env, Policy& policy, int episodes, std::uint64_t first_seed);

/// The seed of collector `index` of an Ape-X run with `seed` (rlnav.distributed.train_apex): its
/// env i first resets with CollectorSeed(...) + i. `resume` counts the run's resumes (0: its first
/// call) and `restart` is the run's collector restart count when a collector was started in
/// place of a dead one (0: at the start of a call). A first collector gets (seed << 20) +
/// 1000003 (index + 1), mod 2^64; a resumed or restarted one a seed of its own, a SplitMix64 hash
/// of all four, so that it does not replay the episodes collected before.
std::uint64_t CollectorSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t resume = 0,
                            std::uint64_t restart = 0);

/// Configuration of a Collector.
struct CollectorConfig {
  int num_envs = 4;     ///< env copies stepped in lock-step (>= 1)
  int num_threads = 1;  ///< threads stepping them (the results do not depend on it)
  /// The first reset gives env i the seed `seed + i` (later resets continue each env's RNG); the
  /// action RNG is seeded with SplitMix64(seed).
  std::uint64_t seed = 1;
  /// The first transitions of this collector (counted over its envs, step-major) take uniform
  /// [-1, 1] actions instead of the actor's (SPEC §7's warm-up; a trainer splits its 512 over
  /// its collectors).
  std::int64_t random_actions = 512;
  double log_std_min = -20.0;  ///< SacConfig::log_std_min of the actor
  double log_std_max = 2.0;    ///< SacConfig::log_std_max of the actor
};

/// A batch of transitions; column j is transition j.
struct Transitions {
  Eigen::MatrixXd observations;       ///< (observation size x n) s
  Eigen::MatrixXd actions;            ///< (action size x n) a, each in [-1, 1]
  Eigen::VectorXd rewards;            ///< (n) r
  Eigen::MatrixXd next_observations;  ///< (observation size x n) s' (the final one at an end)
  FlagVector terminated;              ///< (n) s' is terminal (no bootstrap)
  FlagVector truncated;               ///< (n) the episode ended at s' by a limit or a failure
  /// Every episode that ended in the batch, in the order of its last transition: total reward,
  /// steps, and its first observation and action (columns; for Q0 of the training log).
  std::vector<double> episode_returns;
  std::vector<long> episode_lengths;
  Eigen::MatrixXd episode_first_observations;  ///< (observation size x episodes)
  Eigen::MatrixXd episode_first_actions;       ///< (action size x episodes)

  int size() const { return static_cast<int>(rewards.size()); }
};

/// N copies of an env stepped with a SAC actor's exploration actions (SampleTanhGaussianAction),
/// one RNG for all of them. Given the same config, the same policy bytes before the same Collect
/// calls give bit-identical transitions, in any process.
class Collector {
 public:
  /// N copies of `prototype` (autoreset kSameStep), reset at once. Throws std::invalid_argument
  /// for num_envs < 1, random_actions < 0 or log_std_min >= log_std_max.
  Collector(const Env& prototype, const CollectorConfig& config);

  /// The actor from policy bytes (Agent::PolicyBytes of a SAC agent). Throws CheckpointError if
  /// they are not a policy, std::invalid_argument naming the difference if it is not a SAC
  /// policy for this env's observation and action sizes.
  void SetPolicy(std::string_view policy_bytes);

  /// Steps every env `steps` times; `out` gets steps * N transitions, step-major (column
  /// t * N + i is env i's step t). Throws std::invalid_argument for steps < 1 and std::logic_error
  /// if an action past the random ones is due before SetPolicy.
  void Collect(int steps, Transitions* out);

  int num_envs() const { return vector_.num_envs(); }
  int observation_dim() const { return observation_dim_; }
  int action_dim() const { return action_dim_; }
  /// Transitions collected so far.
  std::int64_t total_steps() const { return total_steps_; }

 private:
  CollectorConfig config_;
  VectorEnv vector_;
  int observation_dim_ = 0;
  int action_dim_ = 0;
  std::unique_ptr<ActorPolicy> policy_;
  std::mt19937_64 rng_;
  std::int64_t total_steps_ = 0;
  Eigen::MatrixXd actions_;
  Eigen::MatrixXd observations_;  // the batch's observations before the step
  Eigen::VectorXd returns_;       // of each env's episode in progress
  Eigen::VectorXi lengths_;
  Eigen::MatrixXd first_observations_, first_actions_;
  nn::Matrix<float> input_;
  nn::Sequential<float>::Workspace workspace_;
};

/// What ReplayLearner::Update did.
struct LearnerStats {
  int updates = 0;                                                ///< gradient updates run
  double critic_loss = std::numeric_limits<double>::quiet_NaN();  ///< mean over them
  double actor_loss = std::numeric_limits<double>::quiet_NaN();   ///< mean over them
  double alpha = std::numeric_limits<double>::quiet_NaN();        ///< after the last
};

/// An agent and its replay buffer, fed transitions from outside: the learner of Ape-X training.
/// Replay sampling and the updates' noise come from one RNG seeded with config.seed.
class ReplayLearner {
 public:
  /// `agent` must outlive the learner. Uses config.batch_size, replay_capacity, seed and
  /// update_threads (checked as the Trainer checks them).
  ReplayLearner(Agent& agent, const TrainerConfig& config);

  /// Stores every transition of `t` (terminal = terminated). Throws std::invalid_argument if its
  /// sizes do not fit the agent.
  void Add(const Transitions& t);
  /// Runs `updates` gradient updates on replayed batches, none while the buffer holds fewer than
  /// one batch (SPEC §7). Throws std::invalid_argument for updates < 0.
  LearnerStats Update(int updates);

  Agent& agent() { return agent_; }
  const ReplayBuffer& replay() const { return replay_; }
  /// Updates run so far.
  long updates() const { return updates_; }

  /// Named byte strings a caller keeps in the learner's checkpoint beside the learner's own
  /// entries (under "apex/extra/<name>"; names are non-empty, without '\n'): train_apex keeps
  /// there the generation number that pairs the checkpoint with its state file, and its best
  /// policy.
  using CheckpointExtras = std::map<std::string, std::string, std::less<>>;

  /// Writes a checkpoint of the agent, the replay buffer, the learner's RNG and update count, and
  /// `extras` (atomic): kind "rlnav-checkpoint" with trainer/observation_dim, agent/... and
  /// replay/..., so that `rlnav train --warm-start` can start from it; apex/... holds the rest.
  /// LoadCheckpoint resumes from it; it is not an `rlnav train --resume` file. Throws
  /// std::invalid_argument for an extra's name that is empty or holds '\n'.
  void SaveCheckpoint(const std::filesystem::path& path, const CheckpointExtras& extras = {}) const;

  /// Restores what SaveCheckpoint wrote: the agent (networks, optimiser state, entropy weight,
  /// its update count), the replay buffer, the RNG and updates(), so that the next Add and Update
  /// calls give what they would have given the learner that wrote it, bit for bit; returns the
  /// file's extras. The configuration (batch size, update threads) stays this learner's. Throws
  /// CheckpointError naming the file and what differs if it is not a checkpoint, is another
  /// trainer's (`rlnav train`'s, resumable with `rlnav train --resume` only), or its agent or
  /// replay buffer has another observation size, action size or replay capacity; the learner is
  /// unchanged then (a file corrupt inside its agent or buffer entries can leave it partly
  /// restored: the CheckpointError says which entry).
  CheckpointExtras LoadCheckpoint(const std::filesystem::path& path);

 private:
  Agent& agent_;
  TrainerConfig config_;
  ReplayBuffer replay_;
  std::mt19937_64 rng_;
  Batch batch_;
  long updates_ = 0;
};

}  // namespace rlnav::agents
