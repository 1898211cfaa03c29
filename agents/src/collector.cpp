#include "rlnav/agents/collector.h"

#include "rlnav/agents/trainer.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rlnav/agents/sac.h"
#include "rlnav/io/archive.h"

namespace rlnav::agents {

std::uint64_t CollectorSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t resume,
                            std::uint64_t restart) {
  if (resume == 0 && restart == 0) return (seed << 20) + 1000003u * (index + 1);
  std::uint64_t x = SplitMix64(seed);
  for (const std::uint64_t value : {index, resume, restart})
    x = SplitMix64(x ^ value);
  return x;
}
double EvaluatePolicy(Env& env, Policy& policy, int episodes, std::uint64_t first_seed) {
  if (episodes < 1) {
    throw std::invalid_argument("EvaluatePolicy: episodes: expected >= 1, got " +
                                std::to_string(episodes));
  }
  double total = 0.0;
  ResetResult reset;
  StepResult step;
  Eigen::VectorXd action(env.action_space().size());
  for (int i = 0; i < episodes; ++i) {
    env.ResetInto(first_seed + static_cast<std::uint64_t>(i), &reset);
    policy.Reset();
    Eigen::VectorXd observation = reset.observation;
    while (true) {
      policy.Act(PolicyInput{observation, nullptr}, action);
      env.StepInto(action, &step);
      total += step.reward;
      observation = step.observation;
      if (step.terminated || step.truncated) break;
    }
  }
  return total / episodes;
}

namespace {

// The kind of every training checkpoint (Trainer's and ReplayLearner's): `rlnav train
// --warm-start` reads either.
constexpr std::string_view kCheckpointKind = "rlnav-checkpoint";

VectorEnvConfig VectorConfigOf(const CollectorConfig& config) {
  if (config.num_envs < 1) {
    throw std::invalid_argument("CollectorConfig.num_envs: expected >= 1, got " +
                                std::to_string(config.num_envs));
  }
  if (config.random_actions < 0) {
    throw std::invalid_argument("CollectorConfig.random_actions: expected >= 0, got " +
                                std::to_string(config.random_actions));
  }
  if (!(config.log_std_min < config.log_std_max)) {
    throw std::invalid_argument("CollectorConfig: log_std_min must be < log_std_max");
  }
  // Spinning helps only on idle cores; a collector shares its machine with others.
  return VectorEnvConfig{.num_envs = config.num_envs,
                         .num_threads = config.num_threads,
                         .spin_rounds = 0,
                         .autoreset = AutoresetMode::kSameStep};
}

}  // namespace

Collector::Collector(const Env& prototype, const CollectorConfig& config)
    : config_(config),
      vector_(prototype, VectorConfigOf(config)),
      observation_dim_(prototype.observation_space().size()),
      action_dim_(prototype.action_space().size()),
      rng_(SplitMix64(config.seed)) {
  const int n = vector_.num_envs();
  actions_.resize(action_dim_, n);
  returns_.setZero(n);
  lengths_.setZero(n);
  first_observations_.resize(observation_dim_, n);
  first_actions_.resize(action_dim_, n);
  vector_.Reset(config.seed);
}

void Collector::SetPolicy(std::string_view policy_bytes) {
  std::unique_ptr<ActorPolicy> policy = ParsePolicy(policy_bytes, "actor weights");
  const auto inputs = static_cast<int>(policy->network().input_size());
  if (policy->kind() != ActorKind::kTanhGaussian || policy->action_dim() != action_dim_ ||
      inputs != observation_dim_) {
    throw std::invalid_argument(
        "Collector: expected a SAC policy for " + std::to_string(observation_dim_) +
        " observations and " + std::to_string(action_dim_) + " actions, got " +
        (policy->kind() == ActorKind::kTanhGaussian ? "a SAC" : "a deterministic (DDPG/TD3)") +
        " policy for " + std::to_string(inputs) + " and " + std::to_string(policy->action_dim()));
  }
  policy_ = std::move(policy);
}

void Collector::Collect(int steps, Transitions* out) {
  if (steps < 1) {
    throw std::invalid_argument("Collector::Collect: steps: expected >= 1, got " +
                                std::to_string(steps));
  }
  const int n = vector_.num_envs();
  const Eigen::Index total = static_cast<Eigen::Index>(steps) * n;
  out->observations.resize(observation_dim_, total);
  out->actions.resize(action_dim_, total);
  out->rewards.resize(total);
  out->next_observations.resize(observation_dim_, total);
  out->terminated.resize(total);
  out->truncated.resize(total);
  out->episode_returns.clear();
  out->episode_lengths.clear();
  std::vector<int> ended;  // env indices, in the order their episodes ended
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int t = 0; t < steps; ++t) {
    observations_ = vector_.observations();
    for (int i = 0; i < n; ++i) {
      auto action = actions_.col(i);
      if (total_steps_ + i < config_.random_actions) {
        for (int k = 0; k < action_dim_; ++k)
          action[k] = uniform(rng_);
      } else {
        if (!policy_) {
          throw std::logic_error(
              "Collector::Collect: the random actions are used up and no actor weights were set "
              "(SetPolicy)");
        }
        input_.resize(observation_dim_, 1);
        input_.col(0) = observations_.col(i).cast<float>();
        const nn::Matrix<float>& head = policy_->network().Forward(input_, workspace_);
        SampleTanhGaussianAction(head.col(0), config_.log_std_min, config_.log_std_max, rng_,
                                 action);
      }
      if (lengths_[i] == 0) {
        first_observations_.col(i) = observations_.col(i);
        first_actions_.col(i) = action;
      }
    }
    vector_.Step(actions_);
    const Eigen::Index base = static_cast<Eigen::Index>(t) * n;
    out->observations.middleCols(base, n) = observations_;
    out->actions.middleCols(base, n) = actions_;
    out->rewards.segment(base, n) = vector_.rewards();
    out->terminated.segment(base, n) = vector_.terminated();
    out->truncated.segment(base, n) = vector_.truncated();
    for (int i = 0; i < n; ++i) {
      const bool done = vector_.terminated()[i] || vector_.truncated()[i];
      // Same-step autoreset: the batch holds the next episode's first observation where one
      // ended, and the ending's observation is kept apart.
      out->next_observations.col(base + i) =
          done ? vector_.final_observations().col(i) : vector_.observations().col(i);
      returns_[i] += vector_.rewards()[i];
      ++lengths_[i];
      if (done) {
        out->episode_returns.push_back(returns_[i]);
        out->episode_lengths.push_back(lengths_[i]);
        ended.push_back(i);
        out->episode_first_observations.conservativeResize(observation_dim_,
                                                           static_cast<Eigen::Index>(ended.size()));
        out->episode_first_actions.conservativeResize(action_dim_,
                                                      static_cast<Eigen::Index>(ended.size()));
        out->episode_first_observations.rightCols(1) = first_observations_.col(i);
        out->episode_first_actions.rightCols(1) = first_actions_.col(i);
        returns_[i] = 0.0;
        lengths_[i] = 0;
      }
    }
    total_steps_ += n;
  }
  if (ended.empty()) {
    out->episode_first_observations.resize(observation_dim_, 0);
    out->episode_first_actions.resize(action_dim_, 0);
  }
}

ReplayLearner::ReplayLearner(Agent& agent, const TrainerConfig& config)
    : agent_(agent),
      config_(config),
      replay_(agent.observation_dim(), agent.action_dim(), config.replay_capacity),
      rng_(config.seed) {
  if (config.batch_size < 1) {
    throw std::invalid_argument("TrainerConfig: batch_size: expected >= 1, got " +
                                std::to_string(config.batch_size));
  }
  if (config.update_threads != 1 && config.update_threads != 2) {
    throw std::invalid_argument("TrainerConfig: update_threads: expected 1 or 2, got " +
                                std::to_string(config.update_threads));
  }
  agent.SetUpdateThreads(config.update_threads);
}

void ReplayLearner::Add(const Transitions& t) {
  const Eigen::Index n = t.rewards.size();
  if (t.observations.rows() != agent_.observation_dim() ||
      t.next_observations.rows() != agent_.observation_dim() ||
      t.actions.rows() != agent_.action_dim() || t.observations.cols() != n ||
      t.next_observations.cols() != n || t.actions.cols() != n || t.terminated.size() != n) {
    std::ostringstream what;
    what << "ReplayLearner::Add: expected " << n << " transitions of " << agent_.observation_dim()
         << " observations and " << agent_.action_dim() << " actions, got observations ("
         << t.observations.rows() << " x " << t.observations.cols() << "), actions ("
         << t.actions.rows() << " x " << t.actions.cols() << "), next observations ("
         << t.next_observations.rows() << " x " << t.next_observations.cols() << "), "
         << t.terminated.size() << " terminal flags";
    throw std::invalid_argument(what.str());
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    replay_.Add(t.observations.col(j), t.actions.col(j), t.rewards[j], t.next_observations.col(j),
                t.terminated[j]);
  }
}

LearnerStats ReplayLearner::Update(int updates) {
  if (updates < 0) {
    throw std::invalid_argument("ReplayLearner::Update: updates: expected >= 0, got " +
                                std::to_string(updates));
  }
  LearnerStats stats;
  if (replay_.size() < config_.batch_size) return stats;
  double critic = 0.0, actor = 0.0;
  int actor_count = 0;
  for (int k = 0; k < updates; ++k) {
    replay_.Sample(config_.batch_size, rng_, &batch_);
    const UpdateStats s = agent_.Update(batch_, rng_);
    critic += s.critic_loss;
    if (!std::isnan(s.actor_loss)) {
      actor += s.actor_loss;
      ++actor_count;
    }
    if (!std::isnan(s.alpha)) stats.alpha = s.alpha;
  }
  stats.updates = updates;
  updates_ += updates;
  if (updates > 0) stats.critic_loss = critic / updates;
  if (actor_count > 0) stats.actor_loss = actor / actor_count;
  return stats;
}

void ReplayLearner::SaveCheckpoint(const std::filesystem::path& path,
                                   const CheckpointExtras& extras) const {
  ArchiveWriter out;
  out.PutString("kind", kCheckpointKind);
  out.PutInt("trainer/observation_dim", agent_.observation_dim());
  out.PutInt("trainer/has_replay", 1);
  replay_.Save("replay", out);
  agent_.Save(out);
  std::ostringstream rng;
  rng << rng_;
  out.PutString("apex/rng", rng.str());
  out.PutInt("apex/updates", updates_);
  out.PutInt("apex/action_dim", agent_.action_dim());
  out.PutInt("apex/replay_capacity", replay_.capacity());
  std::string names;
  for (const auto& [name, bytes] : extras) {
    if (name.empty() || name.find('\n') != std::string::npos) {
      throw std::invalid_argument(
          "ReplayLearner::SaveCheckpoint: extras: a name must be non-empty "
          "and without a newline, got '" +
          name + "'");
    }
    names += name + '\n';
    out.PutBytes(ArchiveKey("apex/extra", name), bytes);
  }
  out.PutString("apex/extra_names", names);
  out.Save(path);
}

ReplayLearner::CheckpointExtras ReplayLearner::LoadCheckpoint(const std::filesystem::path& path) {
  const ArchiveReader in = ArchiveReader::Load(path);
  const std::string file = path.string();
  if (!in.Has("kind") || in.GetString("kind") != kCheckpointKind) {
    throw CheckpointError(file + ": not an rlnav training checkpoint");
  }
  if (!in.Has("apex/rng")) {
    throw CheckpointError(file +
                          ": an `rlnav train` checkpoint (it has no apex/... entries), not a "
                          "ReplayLearner's (train_apex); resume it with `rlnav train --resume`");
  }
  // Everything that can differ is checked before anything is restored.
  const auto differs = [&](const char* what, std::int64_t theirs, std::int64_t ours) {
    if (theirs != ours) {
      throw CheckpointError(file + ": the checkpoint's " + what + " is " + std::to_string(theirs) +
                            ", this learner's " + std::to_string(ours));
    }
  };
  differs("observation size", in.GetInt("trainer/observation_dim"), agent_.observation_dim());
  // Checkpoints written before LoadCheckpoint existed lack these two; the agent's and the
  // buffer's own entries are checked by their Load.
  if (in.Has("apex/action_dim")) {
    differs("action size", in.GetInt("apex/action_dim"), agent_.action_dim());
  }
  if (in.Has("apex/replay_capacity")) {
    // A wrapped ring buffer is only meaningful at its own capacity.
    differs("replay capacity", in.GetInt("apex/replay_capacity"), replay_.capacity());
  }
  const std::int64_t size = in.GetInt("replay/size");
  if (size > replay_.capacity()) {
    throw CheckpointError(file + ": the checkpoint's replay buffer holds " + std::to_string(size) +
                          " transitions, more than this learner's capacity " +
                          std::to_string(replay_.capacity()));
  }
  std::mt19937_64 rng;
  std::istringstream state(in.GetString("apex/rng"));
  state >> rng;
  if (!state) in.Fail("apex/rng", "unreadable RNG state");
  const std::int64_t updates = in.GetInt("apex/updates");
  if (updates < 0) in.Fail("apex/updates", "expected >= 0, got " + std::to_string(updates));
  CheckpointExtras extras;
  if (in.Has("apex/extra_names")) {
    std::istringstream names(in.GetString("apex/extra_names"));
    for (std::string name; std::getline(names, name);)
      extras[name] = in.GetBytes(ArchiveKey("apex/extra", name));
  }
  agent_.Load(in);
  replay_.Load("replay", in);
  rng_ = rng;
  updates_ = static_cast<long>(updates);
  return extras;
}

}  // namespace rlnav::agents
