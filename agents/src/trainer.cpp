#include "rlnav/agents/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "rlnav/io/csv.h"

namespace rlnav::agents {
namespace {

constexpr std::string_view kCheckpointKind = "rlnav-checkpoint";
constexpr int kLogFields = 10;

double Now() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  }
  return buffer;
}

}  // namespace

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void RandomPolicy::Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (Eigen::Index i = 0; i < action.size(); ++i)
    action[i] = uniform(rng_);
}

TrainerConfig DefaultTrainerConfig(std::string_view algorithm) {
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

Trainer::Trainer(Env& env, Agent& agent, const TrainerConfig& config, TrainerOutput output)
    : env_(env),
      agent_(agent),
      config_(config),
      output_(std::move(output)),
      eval_env_(env.Clone()),
      replay_(agent.observation_dim(), agent.action_dim(), config.replay_capacity),
      rng_(config.seed) {
  if (env.observation_space().size() != agent.observation_dim() ||
      env.action_space().size() != agent.action_dim()) {
    throw std::invalid_argument("Trainer: env '" + std::string(env.name()) + "' has observation " +
                                std::to_string(env.observation_space().size()) + " and action " +
                                std::to_string(env.action_space().size()) + ", the agent expects " +
                                std::to_string(agent.observation_dim()) + " and " +
                                std::to_string(agent.action_dim()));
  }
  if (config.batch_size < 1 || config.update_every < 1 || config.updates_per_round < 0 ||
      config.average_window < 1 || config.eval_episodes < 1) {
    throw std::invalid_argument(
        "TrainerConfig: batch_size, update_every, average_window and eval_episodes must be >= 1 "
        "and updates_per_round >= 0");
  }
  if (config.update_threads != 1 && config.update_threads != 2) {
    throw std::invalid_argument("TrainerConfig: update_threads: expected 1 or 2, got " +
                                std::to_string(config.update_threads));
  }
  agent.SetUpdateThreads(config.update_threads);
  if (config.n_step < 1 || config.n_step > 1000) {
    throw std::invalid_argument("TrainerConfig: n_step: expected in [1, 1000], got " +
                                std::to_string(config.n_step));
  }
  pending_.resize(static_cast<std::size_t>(config.n_step));
  for (Pending& p : pending_) {
    p.observation.resize(agent.observation_dim());
    p.action.resize(agent.action_dim());
  }
  action_.resize(agent.action_dim());
}

Trainer::~Trainer() = default;

void Trainer::BeginEpisode() {
  if (episode_hook_) episode_hook_(episodes());
  env_.ResetInto(SplitMix64(config_.seed + static_cast<std::uint64_t>(episodes())), &reset_);
  observation_ = reset_.observation;
  agent_.ResetExploration();
  in_episode_ = true;
  episode_actions_.clear();
  pending_head_ = pending_size_ = 0;
  episode_reward_ = 0.0;
  episode_q0_ = 0.0;
  critic_loss_sum_ = actor_loss_sum_ = 0.0;
  critic_loss_count_ = actor_loss_count_ = 0;
}

double Trainer::Evaluate() {
  double total = 0.0;
  ResetResult reset;
  StepResult step;
  Eigen::VectorXd action(agent_.action_dim());
  for (int i = 0; i < config_.eval_episodes; ++i) {
    eval_env_->ResetInto(config_.eval_seed + static_cast<std::uint64_t>(i), &reset);
    agent_.Reset();
    Eigen::VectorXd observation = reset.observation;
    while (true) {
      agent_.Act(PolicyInput{observation, nullptr}, action);
      eval_env_->StepInto(action, &step);
      total += step.reward;
      observation = step.observation;
      if (step.terminated || step.truncated) break;
    }
  }
  return total / config_.eval_episodes;
}

void Trainer::WriteLog() const {
  if (output_.log_csv.empty()) return;
  CsvWriter csv({"episode", "steps", "reward", "running_average", "eval_score", "q0", "critic_loss",
                 "actor_loss", "alpha", "wall_time"});
  auto add = [&](double v) {
    if (std::isnan(v)) {
      csv.Add(std::string_view());
    } else {
      csv.Add(v);
    }
  };
  for (const EpisodeLog& row : log_) {
    csv.Add(row.episode).Add(row.steps);
    add(row.reward);
    add(row.running_average);
    add(row.eval_score);
    add(row.q0);
    add(row.critic_loss);
    add(row.actor_loss);
    add(row.alpha);
    add(row.wall_time);
    csv.EndRow();
  }
  csv.Save(output_.log_csv);
}

void Trainer::Record(const Eigen::VectorXd& observation, const StepResult& step) {
  if (config_.n_step == 1) {
    replay_.Add(observation, action_, step.reward, step.observation, step.terminated);
    return;
  }
  PushPending(observation, action_, step.reward);
  if (pending_size_ == pending_.size()) EmitPending(step.observation, step.terminated);
  if (step.terminated || step.truncated) {
    while (pending_size_ > 0)
      EmitPending(step.observation, step.terminated);
  }
}

void Trainer::PushPending(const Eigen::Ref<const Eigen::VectorXd>& observation,
                          const Eigen::Ref<const Eigen::VectorXd>& action, double reward) {
  Pending& slot = pending_[(pending_head_ + pending_size_) % pending_.size()];
  slot.observation = observation;
  slot.action = action;
  slot.reward = reward;
  ++pending_size_;
}

void Trainer::EmitPending(const Eigen::VectorXd& next_observation, bool terminal) {
  const std::size_t n = pending_.size();
  const double gamma = agent_.discount();
  double ret = 0.0;
  double weight = 1.0;
  for (std::size_t k = 0; k < pending_size_; ++k) {
    ret += weight * pending_[(pending_head_ + k) % n].reward;
    weight *= gamma;
  }
  const Pending& oldest = pending_[pending_head_];
  replay_.Add(oldest.observation, oldest.action, ret, next_observation, terminal,
              static_cast<int>(pending_size_));
  pending_head_ = (pending_head_ + 1) % n;
  --pending_size_;
}

void Trainer::Progress(bool force) {
  if (!output_.progress) return;
  const double now = Now();
  const bool tty = ::isatty(2) != 0;
  if (!force && now - last_progress_ < (tty ? 0.5 : config_.progress_seconds)) return;
  last_progress_ = now;
  const double wall = wall_offset_ + (now - session_start_);
  const long done = episodes();
  const double fraction = static_cast<double>(done) / config_.max_episodes;
  const double eta = done > 0 ? wall / fraction - wall : -1.0;
  const EpisodeLog* last = log_.empty() ? nullptr : &log_.back();
  char text[256];
  std::snprintf(text, sizeof text, "ep %ld/%d steps %lld avg %.1f eval %.1f elapsed %s ETA %s",
                done, config_.max_episodes, static_cast<long long>(total_steps_),
                last ? last->running_average : 0.0, result_.last_eval_score,
                FormatDuration(wall).c_str(), FormatDuration(eta).c_str());
  if (tty) {
    constexpr int kWidth = 24;
    const int filled = static_cast<int>(fraction * kWidth);
    std::string bar(static_cast<std::size_t>(kWidth), '.');
    std::fill_n(bar.begin(), std::clamp(filled, 0, kWidth), '#');
    std::cerr << "\r[" << bar << "] " << text << "   " << std::flush;
  } else {
    std::cerr << "train: " << text << "\n";
  }
}

TrainResult Trainer::Run(const std::atomic<bool>* stop) {
  session_start_ = Now();
  auto wall = [&] { return wall_offset_ + (Now() - session_start_); };
  bool finished = false;
  while (!finished) {
    if (!in_episode_) {
      if (episodes() >= config_.max_episodes) {
        result_.outcome = TrainOutcome::kEpisodeLimit;
        break;
      }
      if (config_.max_wall_seconds > 0.0 && wall() >= config_.max_wall_seconds) {
        result_.outcome = TrainOutcome::kWallTimeLimit;
        break;
      }
      BeginEpisode();
    }
    if (stop != nullptr && stop->load()) {
      result_.outcome = TrainOutcome::kInterrupted;
      break;
    }
    if (total_steps_ < config_.warmup_actions) {
      std::uniform_real_distribution<double> uniform(-1.0, 1.0);
      for (Eigen::Index i = 0; i < action_.size(); ++i)
        action_[i] = uniform(rng_);
    } else {
      agent_.Explore(observation_, rng_, action_);
    }
    if (episode_actions_.empty()) episode_q0_ = agent_.QValue(observation_, action_);
    env_.StepInto(action_, &step_);
    Record(observation_, step_);
    episode_actions_.insert(episode_actions_.end(), action_.data(),
                            action_.data() + action_.size());
    episode_reward_ += step_.reward;
    ++total_steps_;
    if (replay_.size() >= config_.batch_size && total_steps_ % config_.update_every == 0) {
      for (int k = 0; k < config_.updates_per_round; ++k) {
        replay_.Sample(config_.batch_size, rng_, &batch_);
        const UpdateStats stats = agent_.Update(batch_, rng_);
        critic_loss_sum_ += stats.critic_loss;
        ++critic_loss_count_;
        if (!std::isnan(stats.actor_loss)) {
          actor_loss_sum_ += stats.actor_loss;
          ++actor_loss_count_;
        }
        if (!std::isnan(stats.alpha)) last_alpha_ = stats.alpha;
      }
    }
    observation_ = step_.observation;
    if (!step_.terminated && !step_.truncated) continue;

    // End of episode: log, evaluate, checkpoint.
    in_episode_ = false;
    EpisodeLog row;
    row.episode = episodes() + 1;
    row.steps = static_cast<long>(episode_actions_.size()) / agent_.action_dim();
    row.reward = episode_reward_;
    double sum = row.reward;
    int n = 1;
    for (auto it = log_.rbegin(); it != log_.rend() && n < config_.average_window; ++it, ++n)
      sum += it->reward;
    row.running_average = sum / n;
    row.q0 = episode_q0_;
    if (critic_loss_count_ > 0) row.critic_loss = critic_loss_sum_ / critic_loss_count_;
    if (actor_loss_count_ > 0) row.actor_loss = actor_loss_sum_ / actor_loss_count_;
    row.alpha = last_alpha_;
    episode_actions_.clear();
    if (config_.eval_every > 0 && row.episode % config_.eval_every == 0) {
      row.eval_score = Evaluate();
      result_.last_eval_score = row.eval_score;
      if (row.eval_score > best_eval_) {
        best_eval_ = row.eval_score;
        if (!output_.best_policy.empty()) agent_.SavePolicy(output_.best_policy);
      }
      if (row.eval_score >= config_.stop_score) {
        result_.outcome = TrainOutcome::kThresholdReached;
        result_.threshold_episode = row.episode;
        result_.threshold_wall_time = wall();
        finished = true;
      }
    }
    row.wall_time = wall();
    log_.push_back(row);
    const bool checkpoint_due =
        config_.checkpoint_every > 0 && row.episode % config_.checkpoint_every == 0;
    if (checkpoint_due && !output_.checkpoint.empty()) {
      wall_offset_ = wall();
      session_start_ = Now();
      SaveCheckpoint(output_.checkpoint);
    }
    if (checkpoint_due || row.episode % 10 == 0) WriteLog();
    Progress(finished);
  }
  wall_offset_ = wall();
  session_start_ = Now();
  if (!output_.checkpoint.empty()) SaveCheckpoint(output_.checkpoint);
  WriteLog();
  Progress(true);
  if (output_.progress && ::isatty(2)) std::cerr << "\n";
  result_.episodes = episodes();
  result_.steps = total_steps_;
  return result_;
}

void Trainer::SaveCheckpoint(const std::filesystem::path& path) const {
  ArchiveWriter out;
  out.PutString("kind", kCheckpointKind);
  out.PutString("trainer/env", env_.name());
  out.PutInt("trainer/observation_dim", agent_.observation_dim());
  std::ostringstream rng;
  rng << rng_;
  out.PutString("trainer/rng", rng.str());
  out.PutInt("trainer/total_steps", total_steps_);
  std::vector<double> rows;
  rows.reserve(log_.size() * kLogFields);
  for (const EpisodeLog& r : log_) {
    for (double v :
         {static_cast<double>(r.episode), static_cast<double>(r.steps), r.reward, r.running_average,
          r.eval_score, r.q0, r.critic_loss, r.actor_loss, r.alpha, r.wall_time}) {
      rows.push_back(v);
    }
  }
  out.PutDoubles("trainer/log", rows);
  out.PutInt("trainer/in_episode", in_episode_ ? 1 : 0);
  // The seed decides the reset of the episode in progress, which Resume replays.
  out.PutString("trainer/seed", std::to_string(config_.seed));
  out.PutDoubles("trainer/episode_actions", episode_actions_);
  out.PutDoubles(
      "trainer/episode",
      std::vector<double>{
          episode_reward_, episode_q0_, critic_loss_sum_, actor_loss_sum_,
          static_cast<double>(critic_loss_count_), static_cast<double>(actor_loss_count_),
          last_alpha_, best_eval_, wall_offset_ + (Now() - session_start_), result_.last_eval_score,
          static_cast<double>(result_.threshold_episode), result_.threshold_wall_time});
  out.PutInt("trainer/has_replay", config_.checkpoint_replay ? 1 : 0);
  if (config_.checkpoint_replay) replay_.Save("replay", out);
  agent_.Save(out);
  out.Save(path);
}

void Trainer::Resume(const std::filesystem::path& path) {
  const ArchiveReader in = ArchiveReader::Load(path);
  if (!in.Has("kind") || in.GetString("kind") != kCheckpointKind) {
    throw CheckpointError(path.string() + ": not an rlnav training checkpoint");
  }
  if (in.GetString("trainer/env") != env_.name() ||
      in.GetInt("trainer/observation_dim") != agent_.observation_dim()) {
    throw CheckpointError(path.string() + ": checkpoint is for env '" +
                          in.GetString("trainer/env") + "', this run uses '" +
                          std::string(env_.name()) + "'");
  }
  agent_.Load(in);
  if (in.GetInt("trainer/has_replay") != 0) replay_.Load("replay", in);
  std::istringstream rng(in.GetString("trainer/rng"));
  rng >> rng_;
  if (!rng) throw CheckpointError(path.string() + ": unreadable RNG state");
  total_steps_ = in.GetInt("trainer/total_steps");
  std::vector<double> rows(in.DoubleCount("trainer/log"));
  in.GetDoubles("trainer/log", rows);
  log_.clear();
  for (std::size_t k = 0; k + kLogFields <= rows.size(); k += kLogFields) {
    EpisodeLog r;
    r.episode = static_cast<long>(rows[k]);
    r.steps = static_cast<long>(rows[k + 1]);
    r.reward = rows[k + 2];
    r.running_average = rows[k + 3];
    r.eval_score = rows[k + 4];
    r.q0 = rows[k + 5];
    r.critic_loss = rows[k + 6];
    r.actor_loss = rows[k + 7];
    r.alpha = rows[k + 8];
    r.wall_time = rows[k + 9];
    log_.push_back(r);
  }
  std::vector<double> e(12);
  in.GetDoubles("trainer/episode", e);
  episode_reward_ = e[0];
  episode_q0_ = e[1];
  critic_loss_sum_ = e[2];
  actor_loss_sum_ = e[3];
  critic_loss_count_ = static_cast<long>(e[4]);
  actor_loss_count_ = static_cast<long>(e[5]);
  last_alpha_ = e[6];
  best_eval_ = e[7];
  wall_offset_ = e[8];
  result_.last_eval_score = e[9];
  result_.threshold_episode = static_cast<long>(e[10]);
  result_.threshold_wall_time = e[11];
  in_episode_ = in.GetInt("trainer/in_episode") != 0;
  episode_actions_.assign(in.DoubleCount("trainer/episode_actions"), 0.0);
  in.GetDoubles("trainer/episode_actions", episode_actions_);
  if (in_episode_) {
    // Rebuild the env's mid-episode state: same reset seed, same actions. Another seed resets
    // another episode, which the recorded actions would drive somewhere else (or end early).
    if (in.Has("trainer/seed") && in.GetString("trainer/seed") != std::to_string(config_.seed)) {
      throw CheckpointError(path.string() + ": the checkpoint was written in the middle of an " +
                            "episode of a run with seed " + in.GetString("trainer/seed") +
                            ", this run has seed " + std::to_string(config_.seed) +
                            "; resume with the same seed (--seed " + in.GetString("trainer/seed") +
                            ")");
    }
    if (episode_hook_) episode_hook_(episodes());
    env_.ResetInto(SplitMix64(config_.seed + static_cast<std::uint64_t>(episodes())), &reset_);
    observation_ = reset_.observation;
    const int a = agent_.action_dim();
    pending_head_ = pending_size_ = 0;
    const std::size_t steps = episode_actions_.size() / static_cast<std::size_t>(a);
    for (std::size_t k = 0; k < steps; ++k) {
      const Eigen::Map<const Eigen::VectorXd> action(
          episode_actions_.data() + k * static_cast<std::size_t>(a), a);
      env_.StepInto(action, &step_);
      if (config_.n_step > 1) {
        // Rebuild the n-step window; what it had emitted is already in the saved replay.
        PushPending(observation_, action, step_.reward);
        if (pending_size_ == pending_.size()) {
          pending_head_ = (pending_head_ + 1) % pending_.size();
          --pending_size_;
        }
      }
      observation_ = step_.observation;
      // The episode was in progress when the checkpoint was written: none of its steps ended it.
      if (step_.terminated || step_.truncated) {
        throw CheckpointError(path.string() +
                              ": replaying the episode in progress ended it after " +
                              std::to_string(k + 1) + " of its " + std::to_string(steps) +
                              " recorded steps: the env or the seed differs from the run that " +
                              "wrote the checkpoint");
      }
    }
  }
}

}  // namespace rlnav::agents
