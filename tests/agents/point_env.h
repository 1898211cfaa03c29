// A tiny env for the agent tests: a point on a line, x' = x + 0.2 a, that should reach 0.
// Observation [x], action [a] in [-1, 1], reward -x'^2 per step, 20 steps, no termination
// except the step limit. Deterministic given the reset seed and the actions.
#pragma once

#include <algorithm>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "rlnav/env/gym.h"

namespace rlnav::agents::testing {

class PointEnv final : public Env {
 public:
  PointEnv() {
    spec_.name = "point";
    spec_.observation_space = Box::Uniform(1, -2.0, 2.0);
    spec_.action_space = Box::Uniform(1, -1.0, 1.0);
    spec_.robots = {RobotSpec{.name = "point"}};
    spec_.max_steps = 20;
  }
  const EnvSpec& spec() const override { return spec_; }

  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override {
    if (seed) rng_.seed(*seed);
    ++resets_;
    x_ = std::uniform_real_distribution<double>(-1.0, 1.0)(rng_);
    step_ = 0;
    out->observation.resize(1);
    out->observation[0] = x_;
    out->info = {};
  }
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override {
    x_ = std::clamp(x_ + 0.2 * std::clamp(action[0], -1.0, 1.0), -2.0, 2.0);
    ++step_;
    ++total_steps_;
    out->observation.resize(1);
    out->observation[0] = x_;
    out->reward = -x_ * x_;
    out->terminated = false;
    out->truncated = step_ >= 20;
    out->info = {};
    out->info.d_goal = std::abs(x_);
    out->info.step = step_;
    if (stop_after_ > 0 && total_steps_ == stop_after_ && stop_flag_ != nullptr) {
      stop_flag_->store(true);
    }
  }
  std::unique_ptr<Env> Clone() const override { return std::make_unique<PointEnv>(); }

  /// ResetInto calls so far.
  long resets() const { return resets_; }
  /// What the trainer said before each reset (EnvBase::SetTrainingEpisode), in order.
  void SetTrainingEpisode(long episode) override { training_episodes_.push_back(episode); }
  const std::vector<long>& training_episodes() const { return training_episodes_; }

  /// Sets *flag after `steps` StepInto calls in total (to interrupt a trainer mid-episode).
  void StopAfter(long steps, std::atomic<bool>* flag) {
    stop_after_ = steps;
    stop_flag_ = flag;
  }

 private:
  EnvSpec spec_;
  std::mt19937_64 rng_;
  double x_ = 0.0;
  long step_ = 0;
  long resets_ = 0;
  std::vector<long> training_episodes_;
  long total_steps_ = 0;
  long stop_after_ = 0;
  std::atomic<bool>* stop_flag_ = nullptr;
};

/// Mean total reward of `policy` over `episodes` episodes reset with seeds 100 + i: written with
/// Env's Reset and Step, apart from EvaluatePolicy (ResetInto and StepInto) that it checks.
inline double AverageReturn(Env& env, Policy& policy, int episodes) {
  double total = 0.0;
  Eigen::VectorXd action(env.action_space().size());
  for (int i = 0; i < episodes; ++i) {
    Eigen::VectorXd obs = env.Reset(100 + i).observation;
    for (bool done = false; !done;) {
      policy.Act(PolicyInput{obs, nullptr}, action);
      const StepResult step = env.Step(action);
      total += step.reward;
      obs = step.observation;
      done = step.terminated || step.truncated;
    }
  }
  return total / episodes;
}

}  // namespace rlnav::agents::testing
