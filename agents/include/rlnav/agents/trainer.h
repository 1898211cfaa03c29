// Off-policy training loop (Section 4.3.1, Table 4.4): episodes with one env, replayed updates,
// a periodic deterministic evaluator with a stop threshold, a per-episode CSV log, progress
// output and resumable checkpoints.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/configs.h"
#include "rlnav/agents/replay_buffer.h"
#include "rlnav/env/gym.h"
#include "rlnav/io/archive.h"
#include "rlnav/io/training_log.h"

namespace rlnav::agents {

/// One row of the training log (train_log.csv): io's definition, which the plots read too.
using EpisodeLog = TrainingLogRow;

/// How Run ended.
enum class TrainOutcome { kThresholdReached, kEpisodeLimit, kWallTimeLimit, kInterrupted };

struct TrainResult {
  TrainOutcome outcome = TrainOutcome::kEpisodeLimit;
  long episodes = 0;       ///< completed episodes in total
  std::int64_t steps = 0;  ///< env steps in total
  double last_eval_score = std::numeric_limits<double>::quiet_NaN();
  long threshold_episode = 0;        ///< episode whose evaluation reached the threshold (0: none)
  double threshold_wall_time = 0.0;  ///< s of training when it did
};

/// Everything of a training run that is not the env, the agent or the replay buffer and that a
/// resumed run needs to continue step for step: the trainer's state, one struct, written into a
/// checkpoint and read back by one pair of functions.
struct TrainerState {
  std::string env;                   ///< Env::name() of the run
  std::int64_t observation_dim = 0;  ///< of the agent
  /// TrainerConfig::seed, which decides the episodes' resets; unset in a checkpoint written
  /// before the seed was stored.
  std::optional<std::uint64_t> seed;
  /// What the run trains on, as the caller names it (Trainer::SetScenario; `rlnav train`: the
  /// scenario's TrainingScenarioText); empty if none was set or the checkpoint was written before
  /// it was stored.
  std::string scenario;
  std::mt19937_64 rng;                  ///< exploration, warm-up actions and replay sampling
  std::int64_t total_steps = 0;         ///< env steps in total
  std::vector<EpisodeLog> log;          ///< completed episodes
  bool in_episode = false;              ///< a checkpoint in the middle of an episode
  std::vector<double> episode_actions;  ///< flattened actions of the episode in progress
  // The episode in progress.
  double episode_reward = 0.0;
  double episode_q0 = 0.0;
  double critic_loss_sum = 0.0;
  double actor_loss_sum = 0.0;
  long critic_loss_count = 0;
  long actor_loss_count = 0;
  double last_alpha = std::numeric_limits<double>::quiet_NaN();
  // The run so far.
  double best_eval = -std::numeric_limits<double>::infinity();
  double wall_time = 0.0;  ///< s of training before the current session
  double last_eval_score = std::numeric_limits<double>::quiet_NaN();
  long threshold_episode = 0;
  double threshold_wall_time = 0.0;

  /// Writes the state under "trainer/..." (docs/agents.md, "Checkpoint format").
  void Save(ArchiveWriter& out) const;
  /// Reads what Save wrote. Throws CheckpointError naming the file for a missing or malformed
  /// entry.
  static TrainerState Load(const ArchiveReader& in);
};

/// Resume was given a checkpoint of another scenario (Trainer::SetScenario) and the change is not
/// allowed; the message names the first line that differs.
class ScenarioChangeError : public CheckpointError {
 public:
  using CheckpointError::CheckpointError;
};

/// Where the trainer writes; empty paths are skipped.
struct TrainerOutput {
  std::filesystem::path log_csv;      ///< train_log.csv, rewritten atomically after each episode
  std::filesystem::path checkpoint;   ///< checkpoint file (every checkpoint_every and at the end)
  std::filesystem::path best_policy;  ///< policy file of the best evaluation so far
  /// When set, every periodic checkpoint (checkpoint_every) also keeps the agent's policy as
  /// snapshot_ep<N>.policy in this directory, so that a policy can be chosen afterwards by an
  /// evaluation larger than the in-training one.
  std::filesystem::path snapshot_dir;
  bool progress = false;  ///< progress bar (TTY) or periodic lines on stderr
};

/// Trains `agent` on `env`. The env is reset with seed SplitMix64(seed + episode) per episode,
/// so its state follows from the episode number and the actions taken; the agent, replay buffer
/// and trainer RNG are in the checkpoint. Resume(checkpoint) then Run() continues so that an
/// interrupted run equals an uninterrupted one step for step, also when interrupted mid-episode
/// (the episode's actions are stored and replayed into the env).
class Trainer {
 public:
  /// `env` and `agent` must outlive the trainer; an evaluation env is env.Clone().
  Trainer(Env& env, Agent& agent, const TrainerConfig& config, TrainerOutput output = {});
  ~Trainer();

  /// Trains until the threshold, the episode limit, the wall-time limit, or `*stop` becomes true
  /// (checked between env steps; then a checkpoint is written and kInterrupted returned).
  TrainResult Run(const std::atomic<bool>* stop = nullptr);

  /// Writes the full training state to `path` (atomic, checksummed).
  void SaveCheckpoint(const std::filesystem::path& path) const;
  /// Names what this run trains on (`text`: anything that changes when the task does; `rlnav
  /// train` passes the scenario's TrainingScenarioText). Every checkpoint keeps it, and Resume
  /// refuses a checkpoint that holds another unless `allow_change` (a deliberate change of the
  /// task in the middle of a run). Not set (empty): Resume does not compare. Call before Resume.
  void SetScenario(std::string text, bool allow_change = false);

  /// What Resume found of the scenario the checkpoint was trained on.
  struct ResumeReport {
    /// The checkpoint's TrainerState::scenario: empty if it holds none (written before scenarios
    /// were stored, or by a trainer without SetScenario).
    std::string scenario;
    /// Where it first differs from SetScenario's text (a change `allow_change` let through):
    /// "line 12: 'success: 500' in the checkpoint, 'success: 600' now"; empty if it does not
    /// differ or either is empty.
    std::string difference;
  };

  /// Restores the state SaveCheckpoint wrote; the checkpoints written after it hold this run's
  /// SetScenario text. Throws CheckpointError if the file is corrupt or belongs to another
  /// algorithm, architecture or env, and ScenarioChangeError (a CheckpointError) if, unless
  /// allowed, it belongs to another scenario (the message names the first line that differs).
  ResumeReport Resume(const std::filesystem::path& path);
  /// Starts this run from the agent of the checkpoint at `path` (its networks, optimiser state
  /// and entropy weight), written by a run of the same algorithm and sizes on any env: a
  /// fine-tune in another env (e.g. the formation from a follower run). The trainer's own state
  /// (episode count, replay buffer, RNG, log) starts fresh, and the hyper-parameters (learning
  /// rates, target entropy) are this run's agent's. Call before Run; throws
  /// CheckpointError if the file is corrupt or its agent does not fit.
  void WarmStart(const std::filesystem::path& path);

  /// Called with the 0-based index of every training episode just before its reset (also when a
  /// resumed checkpoint replays its unfinished episode), right after the env is told the same
  /// index (EnvBase::SetTrainingEpisode, which the start curriculum follows), so that a schedule
  /// can depend on the episode alone and a resumed run stays exact.
  void SetEpisodeHook(std::function<void(long episode)> hook) { episode_hook_ = std::move(hook); }

  /// Runs `episodes` deterministic episodes (agent.Act) on the evaluation env with reset seeds
  /// eval_seed + i; returns the mean total reward.
  double Evaluate();

  const std::vector<EpisodeLog>& log() const { return state_.log; }
  const ReplayBuffer& replay() const { return replay_; }
  std::int64_t total_steps() const { return state_.total_steps; }
  /// Episodes completed.
  long episodes() const { return static_cast<long>(state_.log.size()); }
  const TrainerState& state() const { return state_; }

 private:
  void BeginEpisode();
  // n-step returns: appends (s, a, r) to the window (which must not be full).
  void PushPending(const Eigen::Ref<const Eigen::VectorXd>& observation,
                   const Eigen::Ref<const Eigen::VectorXd>& action, double reward);
  // n-step returns: stores the oldest pending transition, spanning the rest of the window.
  void EmitPending(const Eigen::VectorXd& next_observation, bool terminal);
  // Adds the step just taken to the replay buffer (directly, or through the n-step window).
  void Record(const Eigen::VectorXd& observation, const StepResult& step);
  void WriteLog() const;
  void Progress(bool force);

  Env& env_;
  Agent& agent_;
  TrainerConfig config_;
  TrainerOutput output_;
  std::unique_ptr<Env> eval_env_;
  std::function<void(long)> episode_hook_;
  bool allow_scenario_change_ = false;
  struct Pending {
    Eigen::VectorXd observation, action;
    double reward = 0.0;
  };
  std::vector<Pending> pending_;  // ring of the last n_step (s, a, r) of the episode
  std::size_t pending_head_ = 0, pending_size_ = 0;
  ReplayBuffer replay_;
  TrainerState state_;
  TrainResult result_;
  ResetResult reset_;
  StepResult step_;
  Eigen::VectorXd observation_, action_;
  Batch batch_;
  double session_start_ = 0.0;
  double last_progress_ = -1e9;
};

/// Uniform [-1, 1] actions (the warm-up policy, and the "random" baseline).
class RandomPolicy final : public Policy {
 public:
  explicit RandomPolicy(std::uint64_t seed) : rng_(seed) {}
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;

 private:
  std::mt19937_64 rng_;
};

/// SplitMix64: decorrelated 64-bit seeds from consecutive integers.
std::uint64_t SplitMix64(std::uint64_t x);

}  // namespace rlnav::agents
