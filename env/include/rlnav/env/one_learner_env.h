// One agent of a multi-agent env as a single-agent Env: each episode one agent learns and the
// others act with a fixed partner policy. What lets a single-agent trainer train a follower in
// the formation it will be deployed in, among the other followers (issue 10, Table 5.5).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/gym.h"

namespace rlnav {

/// Makes a fresh multi-agent env (each call its own instance, in its state after construction).

/// A single-agent view of a multi-agent env. At every reset one of its agents becomes the
/// learner: with a seed, agent `seed % num_agents` (so a trainer's seeded episodes visit every
/// agent, and an evaluation's consecutive seeds take them in turn); without one, the next agent
/// after the previous episode's. The learner's observation, reward, flags and Info are this
/// env's; every other agent acts with its own instance of the partner policy (reset with each
/// episode, fed that agent's observation and edge reading). This env's episode ends when the
/// learner's does; the partners may have ended theirs before.
///
/// The spec is the inner env's with one agent: the current learner's robot is agent 0, the other
/// agents' robots have agent -1 (driven by the env). It is the one spec whose robots' agent
/// fields change, at each reset (learner()); the object stays the same.
class OneLearnerEnv final : public Env {
 public:
  /// A view of `inner`, which must have at least one agent and the same observation/action size
  /// for every agent (each Clone clones it). `partner` makes the partner policies. Throws
  /// std::invalid_argument for a null env or factory, an env without agents or one whose agents
  /// observe differently (EnvSpec::agent_observation_spaces not empty).
  OneLearnerEnv(std::unique_ptr<EnvBase> inner, PolicyFactory partner);
  ~OneLearnerEnv() override;

  const EnvSpec& spec() const override;
  const World* world() const override;  ///< the inner env's
  /// The learner's edge reading (agent must be 0).
  const EdgeReading* edges(int agent) const override;
  /// One pose per world robot, as the inner env's SetNextStart.
  void SetNextStart(std::span<const Pose2> poses) override;
  /// Passed on to the inner env.
  void SetTrainingEpisode(long episode) override;
  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override;
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override;
  std::unique_ptr<Env> Clone() const override;

  /// The inner env's agent that learns in the current episode (0 before the first reset).
  int learner() const;
  /// The inner env (read-only), e.g. for its config.
  const EnvBase& inner() const;
  /// The inner env's results of the last reset/step for every agent, the partners' included.
  std::span<const StepResult> agent_results() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
