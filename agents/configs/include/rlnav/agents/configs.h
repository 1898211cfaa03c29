// The settings of the agents, the trainer and the follower shield, with their schemas: each struct
// names its fields next to their definitions, in the order a scenario file lists them, with their
// valid ranges (`Serialize`, the archive vocabulary of rlnav/env/schema.h). The scenario loader
// reads, writes and checks them with it, the agents and the shield check their config with it
// (ValidateConfig), and a test holds docs/scenarios.md's key tables to it. A light header: no
// networks, no envs.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/env/schema.h"

namespace rlnav {

/// The most episodes `evaluation.episodes` (and `rlnav run|eval --episodes`) and
/// `training.eval_episodes` may ask for.
inline constexpr int kMaxEvaluationEpisodes = 10000;
/// The most episodes `training.max_episodes` (and `rlnav train --max-episodes`) may ask for: a
/// hundred times the thesis's E_max of 10^4 (the log keeps a row per episode in memory).
inline constexpr int kMaxTrainingEpisodes = 1'000'000;
/// The largest `training.replay_capacity` (the thesis's is 10^6; the buffer grows to it).
inline constexpr long kMaxReplayCapacity = 100'000'000;
/// The widest hidden layer `agent.<algo>.hidden` may ask for (the thesis's is 128 or 256).
inline constexpr int kMaxHiddenSize = 4096;
/// The longest n-step return `training.n_step` may ask for.
inline constexpr int kMaxNStep = 1000;

}  // namespace rlnav

namespace rlnav::agents {

/// The hyper-parameters every actor-critic agent has (Table 4.3 defaults); DdpgConfig, Td3Config
/// and SacConfig add their own.
struct ActorCriticConfig {
  std::vector<int> hidden = {128, 128, 128};  ///< units per hidden ReLU layer, actor and critics
  double actor_learning_rate = 1e-4;          ///< Adam step size of the actor
  double critic_learning_rate = 1e-3;         ///< Adam step size of the critic(s)
  double gradient_threshold = 5.0;            ///< L2 gradient-norm clip, per network or tensor
  double tau = 5e-3;    ///< target smoothing factor (Polyak), per target update
  double gamma = 0.99;  ///< discount per control step (MATLAB's default)
  // MATLAB's optimiser and network defaults (docs/ddpg_matlab_defaults.md), off by default.
  /// Clip each parameter tensor's gradient to gradient_threshold on its own (MATLAB's
  /// GradientThresholdMethod "l2norm", its default) instead of the network's global norm.
  bool gradient_threshold_per_parameter = false;
  /// L2 regularisation factor lambda (MATLAB's L2RegularizationFactor, default 1e-4): lambda w is
  /// added to every weight gradient of the actor and the critics before clipping; 0 = none.
  double l2_regularization = 0.0;
  /// Regularise the biases too (MATLAB's layers default to BiasL2Factor 0: weights only).
  bool l2_biases = false;
  /// Glorot-uniform weights in every layer (MATLAB's fullyConnectedLayer default) instead of
  /// He-uniform in the ReLU layers; biases start at 0 either way.
  bool glorot_init = false;

  /// The keys every algorithm starts with: `hidden` and the Table 4.3 optimiser settings.
  template <class A>
  void SerializeCommon(A* a) {
    // An agent may have no hidden layer (a linear one, as the tests' hand-computed ones); a
    // scenario's must have one (AgentSpec).
    a->Visit("hidden", &hidden, IntRange::Between(1, kMaxHiddenSize));
    a->Visit("actor_learning_rate", &actor_learning_rate, Range::Positive());
    a->Visit("critic_learning_rate", &critic_learning_rate, Range::Positive());
    a->Visit("gradient_threshold", &gradient_threshold, Range::Positive());
    a->Visit("tau", &tau, Range::LeftOpen(0.0, 1.0));
    a->Visit("gamma", &gamma, Range::LeftOpen(0.0, 1.0));
  }
  /// The MATLAB-default options, written only when set (they came after checkpoints were
  /// written, whose stored scenario text `--resume` compares).
  template <class A>
  void SerializeMatlab(A* a) {
    const ActorCriticConfig d;
    if (a->WrittenIf("gradient_threshold_per_parameter",
                     gradient_threshold_per_parameter != d.gradient_threshold_per_parameter)) {
      a->Visit("gradient_threshold_per_parameter", &gradient_threshold_per_parameter);
    }
    if (a->WrittenIf("l2_regularization", l2_regularization != d.l2_regularization)) {
      a->Visit("l2_regularization", &l2_regularization, Range::NonNegative());
    }
    if (a->WrittenIf("l2_biases", l2_biases != d.l2_biases)) a->Visit("l2_biases", &l2_biases);
    if (a->WrittenIf("glorot_init", glorot_init != d.glorot_init)) {
      a->Visit("glorot_init", &glorot_init);
    }
  }
};

/// SAC hyper-parameters (Table 4.3 defaults): the common ones and the entropy weight's.
struct SacConfig : ActorCriticConfig {
  double initial_alpha = 1.0;         ///< entropy weight at the start
  double alpha_learning_rate = 1e-4;  ///< Adam step size of log(alpha)
  double target_entropy = -2.0;       ///< nats; -act_dim (Table 4.3)
  double log_std_min = -20.0;         ///< clamp of the actor's log std (rad-free units)
  double log_std_max = 2.0;           ///< clamp of the actor's log std

  template <class A>
  void Serialize(A* a) {
    SerializeCommon(a);
    a->Visit("initial_alpha", &initial_alpha, Range::Positive());
    a->Visit("alpha_learning_rate", &alpha_learning_rate, Range::Positive());
    a->Visit("target_entropy", &target_entropy, Range::Finite());
    a->Visit("log_std_min", &log_std_min, Range::Finite());
    a->Visit("log_std_max", &log_std_max, Range::Finite());
    a->Rule(
        "log_std_max", log_std_min < log_std_max,
        "a finite value > log_std_min (" + ::rlnav::internal::FormatRangeNumber(log_std_min) + ")",
        log_std_max);
    SerializeMatlab(a);
  }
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

  template <class A>
  void Serialize(A* a) {
    a->Visit("mean", &mean, Range::Finite());
    // > 0, as OrnsteinUhlenbeckNoise requires (a scenario that passed with 0 failed to train).
    a->Visit("sigma", &sigma, Range::Positive());
    a->Visit("theta", &theta, Range::Positive());
    a->Visit("dt", &dt, Range::Positive());
  }
};

/// TD3 hyper-parameters (Table 4.3 defaults): the common ones (its targets move once per actor
/// update), OU exploration noise, target policy smoothing and the delayed actor.
struct Td3Config : ActorCriticConfig {
  OrnsteinUhlenbeckConfig exploration{};  ///< OU noise sigma 0.1, theta 0.15, dt 0.1 s
  double target_noise = 0.2;              ///< target policy smoothing noise sigma, action units
  double target_noise_clip = 0.5;         ///< |target noise| clip, action units
  int policy_delay = 2;                   ///< critic updates per actor and target update

  template <class A>
  void Serialize(A* a) {
    SerializeCommon(a);
    a->Visit("target_noise", &target_noise, Range::NonNegative());
    a->Visit("target_noise_clip", &target_noise_clip, Range::NonNegative());
    a->Visit("policy_delay", &policy_delay, IntRange::AtLeast(1));
    SerializeMatlab(a);
    a->VisitPart("exploration", &exploration);
  }
};

/// DDPG hyper-parameters (Table 4.3 defaults): the common ones and its Gaussian action noise.
/// The exploration_* and ou_* keys after exploration_std switch to MATLAB's noise models
/// (MatlabActionNoise, docs/ddpg_matlab_defaults.md); left at their defaults, the noise is the
/// plain Gaussian of exploration_std, drawn as before.
struct DdpgConfig : ActorCriticConfig {
  double exploration_std = 0.1;  ///< Gaussian action noise sigma, action units (OU: its s)
  /// MATLAB's DDPG default noise, Ornstein-Uhlenbeck x' = x - theta x Ts + s sqrt(Ts) N, instead
  /// of Gaussian; s starts at exploration_std (MATLAB's default StandardDeviation is 0.3).
  bool exploration_ou = false;
  double ou_mean_attraction = 0.15;  ///< OU theta, 1/s (MATLAB's MeanAttractionConstant)
  double ou_sample_time = 0.1;       ///< OU Ts, s: the control period (MATLAB's SampleTime)
  /// s <- max(s (1 - rate), exploration_std_min) after every exploration action, over the whole
  /// training (MATLAB's StandardDeviationDecayRate, default 0), in [0, 1).
  double exploration_std_decay_rate = 0.0;
  double exploration_std_min = 0.0;  ///< floor of the decay, action units (StandardDeviationMin)

  template <class A>
  void Serialize(A* a) {
    const DdpgConfig d;
    SerializeCommon(a);
    a->Visit("exploration_std", &exploration_std, Range::NonNegative());
    SerializeMatlab(a);
    if (a->WrittenIf("exploration_ou", exploration_ou != d.exploration_ou)) {
      a->Visit("exploration_ou", &exploration_ou);
    }
    if (a->WrittenIf("ou_mean_attraction", ou_mean_attraction != d.ou_mean_attraction)) {
      a->Visit("ou_mean_attraction", &ou_mean_attraction, Range::Finite());
    }
    if (a->WrittenIf("ou_sample_time", ou_sample_time != d.ou_sample_time)) {
      a->Visit("ou_sample_time", &ou_sample_time, Range::Positive());
    }
    // MATLAB's stability condition |1 - theta Ts| < 1 (and no undamped random walk).
    const double pull = ou_mean_attraction * ou_sample_time;
    a->Rule("ou_mean_attraction", !exploration_ou || (pull > 0.0 && pull < 2.0),
            "0 < ou_mean_attraction * ou_sample_time (" +
                ::rlnav::internal::FormatRangeNumber(ou_sample_time) + " s) < 2",
            ou_mean_attraction);
    if (a->WrittenIf("exploration_std_decay_rate",
                     exploration_std_decay_rate != d.exploration_std_decay_rate)) {
      a->Visit("exploration_std_decay_rate", &exploration_std_decay_rate,
               Range{0.0, 1.0, false, true, true, {}, {}});
    }
    if (a->WrittenIf("exploration_std_min", exploration_std_min != d.exploration_std_min)) {
      a->Visit("exploration_std_min", &exploration_std_min,
               Range::Closed(0.0, exploration_std, "exploration_std", "`exploration_std`"));
    }
  }
};

/// Training management (Table 4.4 defaults; the SAC column for the threshold and window).
struct TrainerConfig {
  int max_episodes = 10000;                  ///< E_max
  int batch_size = 512;                      ///< transitions per update (Table 4.3)
  std::int64_t replay_capacity = 1'000'000;  ///< transitions (Table 4.3)
  int warmup_actions = 512;                  ///< first env steps with uniform random actions
  /// Env steps before the first update (a training aid; 0: updates start once the buffer holds
  /// one batch, SPEC §7). A warm-started fine-tune (Trainer::WarmStart) can fill its empty buffer
  /// with the warm policy's own experience before the critics and the actor move.
  int update_after = 0;
  int update_every = 1;       ///< env steps between update rounds
  int updates_per_round = 1;  ///< gradient updates per round (UTD ratio numerator)
  /// Threads of each update (1 or 2: SAC's twin critics in parallel); bit-identical results.
  int update_threads = 1;
  /// Start-distance curriculum (a training aid; evaluation always uses the env's own starts):
  /// over the first curriculum_episodes episodes the start radius grows linearly from
  /// curriculum_start_radius to the env's own (`leader` only; 0 episodes: off).
  int curriculum_episodes = 0;
  /// Transitions of n-step returns (a training aid): r is the discounted sum of the next n
  /// rewards (fewer at the end of an episode) and the target bootstraps gamma^n later; 1 is
  /// one-step TD (Table 4.3), bit-identical to before this option existed.
  int n_step = 1;
  double curriculum_start_radius = 2.0;  ///< m, the radius of episode 1
  int eval_every = 50;                   ///< episodes between evaluations (0: never)
  int eval_episodes = 10;                ///< deterministic episodes per evaluation
  std::uint64_t eval_seed = 1'000'000;   ///< evaluation episode i resets with eval_seed + i
  double stop_score = 505.0;             ///< stop when an evaluation mean reaches this
  int average_window = 100;              ///< episodes in the running average of the log
  std::uint64_t seed = 1;                ///< seeds the network init, noise, replay and env
  int checkpoint_every = 50;             ///< episodes between checkpoints (0: never)
  bool checkpoint_replay = true;         ///< include the replay buffer (exact resume)
  double max_wall_seconds = 0.0;         ///< s of training before stopping (0: no limit)
  double progress_seconds = 10.0;        ///< s between progress lines when not a TTY

  /// The keys of a scenario's `training` map that are this struct's. stop_score and
  /// average_window, whose defaults depend on the algorithm and the env, are the scenario's
  /// (TrainingSpec); progress_seconds is not a key.
  template <class A>
  void Serialize(A* a) {
    a->Visit("max_episodes", &max_episodes, IntRange::Between(1, kMaxTrainingEpisodes));
    a->Visit("batch_size", &batch_size, IntRange::AtLeast(1));
    a->Visit("warmup_actions", &warmup_actions, IntRange::AtLeast(0));
    a->Visit("update_after", &update_after, IntRange::AtLeast(0));
    a->Visit("update_every", &update_every, IntRange::AtLeast(1));
    a->Visit("updates_per_round", &updates_per_round, IntRange::AtLeast(1));
    a->Visit("update_threads", &update_threads, IntRange::Between(1, 2));
    a->Visit("curriculum_episodes", &curriculum_episodes, IntRange::AtLeast(0));
    // Its relation to the leader's start radius is checked where the curriculum is set up.
    a->Visit("curriculum_start_radius", &curriculum_start_radius, Range::Positive());
    a->Visit("n_step", &n_step, IntRange::Between(1, kMaxNStep));
    a->Visit("eval_every", &eval_every, IntRange::AtLeast(0));
    a->Visit("eval_episodes", &eval_episodes, IntRange::Between(1, kMaxEvaluationEpisodes));
    a->Visit("checkpoint_every", &checkpoint_every, IntRange::AtLeast(0));
    a->Visit("checkpoint_replay", &checkpoint_replay);
    a->Visit("max_wall_seconds", &max_wall_seconds, Range::NonNegative());
    a->Visit("replay_capacity", &replay_capacity,
             IntRange::Between(batch_size, kMaxReplayCapacity, "`batch_size`"));
    a->Visit("seed", &seed);
    a->Visit("eval_seed", &eval_seed);
  }
};

/// TrainerConfig with the Table 4.4 threshold and window of `algorithm` ("ddpg"/"td3": 495, 50;
/// "sac": 505, 100). Throws std::invalid_argument for another algorithm.
inline TrainerConfig DefaultTrainerConfig(std::string_view algorithm) {
  TrainerConfig config;
  if (algorithm == "sac") {
    config.stop_score = 505.0;
    config.average_window = 100;
  } else if (algorithm == "td3" || algorithm == "ddpg") {
    config.stop_score = 495.0;
    config.average_window = 50;
  } else {
    throw std::invalid_argument("unknown algorithm '" + std::string(algorithm) +
                                "' (expected sac, td3 or ddpg)");
  }
  return config;
}

/// The hyper-parameters of every algorithm (Table 4.3 defaults); MakeAgent (rlnav/agents/factory.h)
/// uses the one named.
struct AgentConfigs {
  DdpgConfig ddpg;  ///< algorithm "ddpg"
  Td3Config td3;    ///< algorithm "td3"
  SacConfig sac;    ///< algorithm "sac"
};

/// The follower shield's settings (ContactShield, rlnav/agents/controllers.h).
struct ContactShieldConfig {
  double margin = 0.1;       ///< m, kept beyond contact (> 0 predicted centre distance)
  double horizon = 1.0;      ///< s, prediction length
  double rollout_dt = 0.05;  ///< s, prediction step (<= horizon)
  double range = 3.0;        ///< m, a leader or obstacle farther than this is not checked
  /// Keep off the obstacles too: each obstacle of the edge reading (PolicyInput.edges) within
  /// range, as the half-plane beyond its nearest boundary point, held still over the horizon.
  bool avoid_obstacles = true;
  double obstacle_margin = 0.1;  ///< m, kept beyond the obstacle collision distance
  /// m, kept inside the follower's relative bound (|x_rel|, |y_rel| < relative_bound - this):
  /// leaving it is a failure too.
  double bound_margin = 0.25;

  template <class A>
  void Serialize(A* a) {
    a->Visit("margin", &margin, Range::NonNegative());
    a->Visit("horizon", &horizon, Range::LeftOpen(0.0, 10.0));
    a->Visit("rollout_dt", &rollout_dt,
             Range::Closed(0.0, horizon, "horizon", "`horizon`").OpenAtLow());
    a->Visit("range", &range, Range::Positive());
    a->Visit("avoid_obstacles", &avoid_obstacles);
    a->Visit("obstacle_margin", &obstacle_margin, Range::NonNegative());
    a->Visit("bound_margin", &bound_margin, Range::NonNegative());
  }
};

}  // namespace rlnav::agents
