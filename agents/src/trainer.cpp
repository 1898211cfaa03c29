#include "rlnav/agents/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "rlnav/agents/collector.h"
#include "rlnav/io/text.h"

namespace rlnav::agents {
namespace {

constexpr std::string_view kCheckpointKind = "rlnav-checkpoint";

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

// Where `saved` (a checkpoint's scenario text) first differs from `now`, by line, each line
// without its indentation: "line 12: 'success: 500' in the checkpoint, 'success: 600' now";
// empty if the texts are equal.
std::string FirstDifference(std::string_view saved, std::string_view now) {
  if (saved == now) return {};
  const auto next_line = [](std::string_view* text) {
    const std::size_t end = text->find('\n');
    const std::string_view line = text->substr(0, end);
    text->remove_prefix(end == std::string_view::npos ? text->size() : end + 1);
    return line;
  };
  const auto shown = [](std::string_view line, bool ended) {
    return ended ? std::string("the end of the text") : Quote(Trim(line));
  };
  for (int line = 1;; ++line) {
    const bool saved_ended = saved.empty();
    const bool now_ended = now.empty();
    if (saved_ended && now_ended) return "line " + std::to_string(line - 1) + ": its line end";
    const std::string_view a = next_line(&saved);
    const std::string_view b = next_line(&now);
    if (a != b || saved_ended != now_ended) {
      return "line " + std::to_string(line) + ": " + shown(a, saved_ended) +
             " in the checkpoint, " + shown(b, now_ended) + " now";
    }
  }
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

Trainer::Trainer(Env& env, Agent& agent, const TrainerConfig& config, TrainerOutput output)
    : env_(env),
      agent_(agent),
      config_(config),
      output_(std::move(output)),
      eval_env_(env.Clone()),
      replay_(agent.observation_dim(), agent.action_dim(), config.replay_capacity) {
  state_.env = env.name();
  state_.observation_dim = agent.observation_dim();
  state_.seed = config.seed;
  state_.rng.seed(config.seed);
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
  env_.SetTrainingEpisode(episodes());
  if (episode_hook_) episode_hook_(episodes());
  env_.ResetInto(SplitMix64(config_.seed + static_cast<std::uint64_t>(episodes())), &reset_);
  observation_ = reset_.observation;
  agent_.ResetExploration();
  state_.in_episode = true;
  state_.episode_actions.clear();
  pending_head_ = pending_size_ = 0;
  state_.episode_reward = 0.0;
  state_.episode_q0 = 0.0;
  state_.critic_loss_sum = state_.actor_loss_sum = 0.0;
  state_.critic_loss_count = state_.actor_loss_count = 0;
}

double Trainer::Evaluate() {
  return EvaluatePolicy(*eval_env_, agent_, config_.eval_episodes, config_.eval_seed);
}

void Trainer::WriteLog() const {
  if (!output_.log_csv.empty()) SaveTrainingLogCsv(state_.log, output_.log_csv);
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
  const double wall = state_.wall_time + (now - session_start_);
  const long done = episodes();
  const double fraction = static_cast<double>(done) / config_.max_episodes;
  const double eta = done > 0 ? wall / fraction - wall : -1.0;
  const EpisodeLog* last = state_.log.empty() ? nullptr : &state_.log.back();
  char text[256];
  std::snprintf(text, sizeof text, "ep %ld/%d steps %lld avg %.1f eval %.1f elapsed %s ETA %s",
                done, config_.max_episodes, static_cast<long long>(state_.total_steps),
                last ? last->running_average : 0.0, state_.last_eval_score,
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
  auto wall = [&] { return state_.wall_time + (Now() - session_start_); };
  bool finished = false;
  while (!finished) {
    if (!state_.in_episode) {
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
    if (state_.total_steps < config_.warmup_actions) {
      std::uniform_real_distribution<double> uniform(-1.0, 1.0);
      for (Eigen::Index i = 0; i < action_.size(); ++i)
        action_[i] = uniform(state_.rng);
    } else {
      agent_.Explore(observation_, state_.rng, action_);
    }
    if (state_.episode_actions.empty()) state_.episode_q0 = agent_.QValue(observation_, action_);
    env_.StepInto(action_, &step_);
    Record(observation_, step_);
    state_.episode_actions.insert(state_.episode_actions.end(), action_.data(),
                                  action_.data() + action_.size());
    state_.episode_reward += step_.reward;
    ++state_.total_steps;
    if (replay_.size() >= config_.batch_size && state_.total_steps >= config_.update_after &&
        state_.total_steps % config_.update_every == 0) {
      for (int k = 0; k < config_.updates_per_round; ++k) {
        replay_.Sample(config_.batch_size, state_.rng, &batch_);
        const UpdateStats stats = agent_.Update(batch_, state_.rng);
        state_.critic_loss_sum += stats.critic_loss;
        ++state_.critic_loss_count;
        if (!std::isnan(stats.actor_loss)) {
          state_.actor_loss_sum += stats.actor_loss;
          ++state_.actor_loss_count;
        }
        if (!std::isnan(stats.alpha)) state_.last_alpha = stats.alpha;
      }
    }
    observation_ = step_.observation;
    if (!step_.terminated && !step_.truncated) continue;

    // End of episode: log, evaluate, checkpoint.
    state_.in_episode = false;
    EpisodeLog row;
    row.episode = episodes() + 1;
    row.steps = static_cast<long>(state_.episode_actions.size()) / agent_.action_dim();
    row.reward = state_.episode_reward;
    double sum = row.reward;
    int n = 1;
    for (auto it = state_.log.rbegin(); it != state_.log.rend() && n < config_.average_window;
         ++it, ++n)
      sum += it->reward;
    row.running_average = sum / n;
    row.q0 = state_.episode_q0;
    if (state_.critic_loss_count > 0)
      row.critic_loss = state_.critic_loss_sum / state_.critic_loss_count;
    if (state_.actor_loss_count > 0)
      row.actor_loss = state_.actor_loss_sum / state_.actor_loss_count;
    row.alpha = state_.last_alpha;
    state_.episode_actions.clear();
    if (config_.eval_every > 0 && row.episode % config_.eval_every == 0) {
      row.eval_score = Evaluate();
      state_.last_eval_score = row.eval_score;
      if (row.eval_score > state_.best_eval) {
        state_.best_eval = row.eval_score;
        if (!output_.best_policy.empty()) agent_.SavePolicy(output_.best_policy);
      }
      if (row.eval_score >= config_.stop_score) {
        result_.outcome = TrainOutcome::kThresholdReached;
        state_.threshold_episode = row.episode;
        state_.threshold_wall_time = wall();
        finished = true;
      }
    }
    row.wall_time = wall();
    state_.log.push_back(row);
    const bool checkpoint_due =
        config_.checkpoint_every > 0 && row.episode % config_.checkpoint_every == 0;
    if (checkpoint_due && !output_.checkpoint.empty()) {
      state_.wall_time = wall();
      session_start_ = Now();
      SaveCheckpoint(output_.checkpoint);
    }
    if (checkpoint_due && !output_.snapshot_dir.empty()) {
      agent_.SavePolicy(output_.snapshot_dir /
                        ("snapshot_ep" + std::to_string(row.episode) + ".policy"));
    }
    if (checkpoint_due || row.episode % 10 == 0) WriteLog();
    Progress(finished);
  }
  state_.wall_time = wall();
  session_start_ = Now();
  if (!output_.checkpoint.empty()) SaveCheckpoint(output_.checkpoint);
  WriteLog();
  Progress(true);
  if (output_.progress && ::isatty(2)) std::cerr << "\n";
  result_.episodes = episodes();
  result_.steps = state_.total_steps;
  result_.last_eval_score = state_.last_eval_score;
  result_.threshold_episode = state_.threshold_episode;
  result_.threshold_wall_time = state_.threshold_wall_time;
  return result_;
}

// The per-episode accumulators and the run's results, as the one "trainer/episode" entry of
// doubles, in this order.
using EpisodeField = std::variant<double TrainerState::*, long TrainerState::*>;
constexpr std::array<EpisodeField, 12> kEpisodeFields{
    &TrainerState::episode_reward,    &TrainerState::episode_q0,
    &TrainerState::critic_loss_sum,   &TrainerState::actor_loss_sum,
    &TrainerState::critic_loss_count, &TrainerState::actor_loss_count,
    &TrainerState::last_alpha,        &TrainerState::best_eval,
    &TrainerState::wall_time,         &TrainerState::last_eval_score,
    &TrainerState::threshold_episode, &TrainerState::threshold_wall_time};

void TrainerState::Save(ArchiveWriter& out) const {
  out.PutString("trainer/env", env);
  out.PutInt("trainer/observation_dim", observation_dim);
  std::ostringstream state;
  state << rng;
  out.PutString("trainer/rng", state.str());
  out.PutInt("trainer/total_steps", total_steps);
  out.PutDoubles("trainer/log", FlattenTrainingLog(log));
  out.PutInt("trainer/in_episode", in_episode ? 1 : 0);
  if (seed) out.PutString("trainer/seed", std::to_string(*seed));
  if (!scenario.empty()) out.PutString("trainer/scenario", scenario);
  out.PutDoubles("trainer/episode_actions", episode_actions);
  std::vector<double> fields;
  for (const EpisodeField& f : kEpisodeFields)
    std::visit([&](auto member) { fields.push_back(static_cast<double>(this->*member)); }, f);
  out.PutDoubles("trainer/episode", fields);
}

TrainerState TrainerState::Load(const ArchiveReader& in) {
  TrainerState s;
  s.env = in.GetString("trainer/env");
  s.observation_dim = in.GetInt("trainer/observation_dim");
  std::istringstream state(in.GetString("trainer/rng"));
  state >> s.rng;
  if (!state) in.Fail("trainer/rng", "unreadable RNG state");
  s.total_steps = in.GetInt("trainer/total_steps");
  std::vector<double> rows(in.DoubleCount("trainer/log"));
  in.GetDoubles("trainer/log", rows);
  try {
    s.log = UnflattenTrainingLog(rows);
  } catch (const std::invalid_argument& e) {
    in.Fail("trainer/log", e.what());
  }
  s.in_episode = in.GetInt("trainer/in_episode") != 0;
  if (in.Has("trainer/seed")) {
    const std::string& text = in.GetString("trainer/seed");
    std::uint64_t seed = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
    if (ec != std::errc() || end != text.data() + text.size()) {
      in.Fail("trainer/seed", "expected a seed, got " + QuoteExcerpt(text));
    }
    s.seed = seed;
  }
  if (in.Has("trainer/scenario")) s.scenario = in.GetString("trainer/scenario");
  s.episode_actions.assign(in.DoubleCount("trainer/episode_actions"), 0.0);
  in.GetDoubles("trainer/episode_actions", s.episode_actions);
  std::vector<double> fields(kEpisodeFields.size());
  in.GetDoubles("trainer/episode", fields);
  for (std::size_t k = 0; k < fields.size(); ++k) {
    std::visit(
        [&](auto member) {
          s.*member = static_cast<std::remove_reference_t<decltype(s.*member)>>(fields[k]);
        },
        kEpisodeFields[k]);
  }
  return s;
}

void Trainer::SaveCheckpoint(const std::filesystem::path& path) const {
  ArchiveWriter out;
  out.PutString("kind", kCheckpointKind);
  TrainerState state = state_;
  state.wall_time = state_.wall_time + (Now() - session_start_);
  state.Save(out);
  out.PutInt("trainer/has_replay", config_.checkpoint_replay ? 1 : 0);
  if (config_.checkpoint_replay) replay_.Save("replay", out);
  agent_.Save(out);
  out.Save(path);
}

void Trainer::WarmStart(const std::filesystem::path& path) {
  const ArchiveReader in = ArchiveReader::Load(path);
  if (!in.Has("kind") || in.GetString("kind") != kCheckpointKind) {
    throw CheckpointError(path.string() + ": not an rlnav training checkpoint");
  }
  if (in.GetInt("trainer/observation_dim") != agent_.observation_dim()) {
    throw CheckpointError(path.string() + ": the checkpoint's agent observes " +
                          std::to_string(in.GetInt("trainer/observation_dim")) +
                          " values, this run's env gives " +
                          std::to_string(agent_.observation_dim()));
  }
  agent_.Load(in);
}

void Trainer::SetScenario(std::string text, bool allow_change) {
  state_.scenario = std::move(text);
  allow_scenario_change_ = allow_change;
}

Trainer::ResumeReport Trainer::Resume(const std::filesystem::path& path) {
  const ArchiveReader in = ArchiveReader::Load(path);
  if (!in.Has("kind") || in.GetString("kind") != kCheckpointKind) {
    throw CheckpointError(path.string() + ": not an rlnav training checkpoint");
  }
  if (in.Has("apex/updates") && !in.Has("trainer/env")) {
    throw CheckpointError(path.string() +
                          ": a train_apex checkpoint (it has apex/... entries and no trainer "
                          "state): continue it with rlnav.distributed.train_apex(..., "
                          "resume=True), or start a run from its agent with --warm-start");
  }
  if (in.GetString("trainer/env") != env_.name() ||
      in.GetInt("trainer/observation_dim") != agent_.observation_dim()) {
    throw CheckpointError(path.string() + ": checkpoint is for env '" +
                          in.GetString("trainer/env") + "', this run uses '" +
                          std::string(env_.name()) + "'");
  }
  // The env kind and sizes can agree while the task differs (another reward, world or agent
  // setting): the scenario text tells, before anything is loaded.
  ResumeReport report;
  if (in.Has("trainer/scenario")) report.scenario = in.GetString("trainer/scenario");
  if (!report.scenario.empty() && !state_.scenario.empty()) {
    report.difference = FirstDifference(report.scenario, state_.scenario);
  }
  if (!report.difference.empty() && !allow_scenario_change_) {
    const std::string what =
        ": the checkpoint was trained on another scenario (first difference at ";
    throw ScenarioChangeError(path.string() + what + report.difference + ")");
  }
  agent_.Load(in);
  if (in.GetInt("trainer/has_replay") != 0) replay_.Load("replay", in);
  TrainerState state = TrainerState::Load(in);
  if (state.in_episode && state.seed && *state.seed != config_.seed) {
    // Another seed resets another episode, which the recorded actions would drive somewhere
    // else (or end early).
    throw CheckpointError(path.string() + ": the checkpoint was written in the middle of an " +
                          "episode of a run with seed " + std::to_string(*state.seed) +
                          ", this run has seed " + std::to_string(config_.seed) +
                          "; resume with the same seed (--seed " + std::to_string(*state.seed) +
                          ")");
  }
  state.seed = config_.seed;
  state.scenario = std::move(state_.scenario);  // this run's, in the checkpoints it writes
  state_ = std::move(state);
  if (state_.in_episode) {
    // Rebuild the env's mid-episode state: same reset seed, same actions.
    env_.SetTrainingEpisode(episodes());
    if (episode_hook_) episode_hook_(episodes());
    env_.ResetInto(SplitMix64(config_.seed + static_cast<std::uint64_t>(episodes())), &reset_);
    observation_ = reset_.observation;
    const int a = agent_.action_dim();
    pending_head_ = pending_size_ = 0;
    const std::size_t steps = state_.episode_actions.size() / static_cast<std::size_t>(a);
    for (std::size_t k = 0; k < steps; ++k) {
      const Eigen::Map<const Eigen::VectorXd> action(
          state_.episode_actions.data() + k * static_cast<std::size_t>(a), a);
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
  return report;
}

}  // namespace rlnav::agents
