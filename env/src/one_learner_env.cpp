#include "rlnav/env/one_learner_env.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace rlnav {

struct OneLearnerEnv::Impl {
  PolicyFactory partner;
  std::unique_ptr<EnvBase> inner;
  EnvSpec spec;
  int agents = 0;
  std::vector<std::unique_ptr<Policy>> partners;  // one per inner agent (the learner's idle)
  std::vector<ResetResult> resets;
  std::vector<StepResult> steps;  // every agent's last result (after a reset: its reset)
  Eigen::MatrixXd actions;
  int learner = 0;
  bool reset_once = false;
  bool in_episode = false;

  Impl(std::unique_ptr<EnvBase> env, PolicyFactory p)
      : partner(std::move(p)), inner(std::move(env)) {
    if (!inner) throw std::invalid_argument("OneLearnerEnv: inner env: expected an env, got null");
    if (!partner) throw std::invalid_argument("OneLearnerEnv: the partner policy factory is empty");
    spec = inner->spec();
    agents = spec.num_agents();
    if (agents < 1) {
      throw std::invalid_argument("OneLearnerEnv: env '" + spec.name +
                                  "' has no agents: expected at least one");
    }
    if (!spec.observations_alike() || !spec.agent_reward_terms.empty()) {
      // One learner and one partner policy for all agents needs agents that observe alike.
      throw std::invalid_argument("OneLearnerEnv: env '" + spec.name +
                                  "': expected agents that observe and are rewarded alike, got " +
                                  std::to_string(spec.agent_observation_spaces.size()) +
                                  " agents with their own spaces (a formation with leader_agent)");
    }
    for (int i = 0; i < agents; ++i) {
      partners.push_back(partner());
      if (!partners.back())
        throw std::invalid_argument("OneLearnerEnv: the partner factory made no policy");
    }
    actions = Eigen::MatrixXd::Zero(spec.action_space.size(), agents);
    MarkLearner(0);
  }

  // spec.robots: the learner's robot is agent 0, every other robot is driven by the env.
  void MarkLearner(int agent) {
    learner = agent;
    const EnvSpec& base = inner->spec();
    for (std::size_t r = 0; r < spec.robots.size(); ++r) {
      spec.robots[r].agent = base.robots[r].agent == agent ? 0 : -1;
    }
  }

  bool Done(int agent) const {
    const StepResult& s = steps[static_cast<std::size_t>(agent)];
    return s.terminated || s.truncated;
  }
};

OneLearnerEnv::OneLearnerEnv(std::unique_ptr<EnvBase> inner, PolicyFactory partner)
    : impl_(std::make_unique<Impl>(std::move(inner), std::move(partner))) {}

OneLearnerEnv::~OneLearnerEnv() = default;

const EnvSpec& OneLearnerEnv::spec() const {
  return impl_->spec;
}
const World* OneLearnerEnv::world() const {
  return impl_->inner->world();
}

const EdgeReading* OneLearnerEnv::edges(int agent) const {
  if (agent != 0) {
    throw std::out_of_range("OneLearnerEnv::edges: expected agent 0 (the learner), got " +
                            std::to_string(agent));
  }
  return impl_->inner->edges(impl_->learner);
}

void OneLearnerEnv::SetTrainingEpisode(long episode) {
  impl_->inner->SetTrainingEpisode(episode);
}

void OneLearnerEnv::SetNextStart(std::span<const Pose2> poses) {
  impl_->inner->SetNextStart(poses);
}

void OneLearnerEnv::ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) {
  Impl& m = *impl_;
  int agent = 0;
  if (seed) {
    agent = static_cast<int>(*seed % static_cast<std::uint64_t>(m.agents));
  } else if (m.reset_once) {
    agent = (m.learner + 1) % m.agents;
  }
  m.MarkLearner(agent);
  m.inner->ResetAgentsInto(seed, &m.resets);
  m.steps.resize(m.resets.size());
  for (std::size_t i = 0; i < m.resets.size(); ++i) {
    StepResult& s = m.steps[i];
    s.observation = m.resets[i].observation;
    s.info = m.resets[i].info;
    s.reward = 0.0;
    s.terminated = s.truncated = false;
  }
  for (const std::unique_ptr<Policy>& p : m.partners)
    p->Reset();
  m.reset_once = true;
  m.in_episode = true;
  *out = m.resets[static_cast<std::size_t>(m.learner)];
}

void OneLearnerEnv::StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) {
  Impl& m = *impl_;
  if (!m.in_episode) {
    throw std::logic_error("OneLearnerEnv: Step before Reset or after the episode ended");
  }
  if (action.size() != m.actions.rows()) {
    throw std::invalid_argument("OneLearnerEnv: expected an action of size " +
                                std::to_string(m.actions.rows()) + ", got " +
                                std::to_string(action.size()));
  }
  for (int j = 0; j < m.agents; ++j) {
    if (j == m.learner) {
      m.actions.col(j) = action;
    } else if (m.Done(j)) {
      m.actions.col(j).setZero();  // ignored by the inner env
    } else {
      const StepResult& s = m.steps[static_cast<std::size_t>(j)];
      m.partners[static_cast<std::size_t>(j)]->Act(PolicyInput{s.observation, m.inner->edges(j)},
                                                   m.actions.col(j));
    }
  }
  m.inner->StepAgentsInto(m.actions, &m.steps);
  *out = m.steps[static_cast<std::size_t>(m.learner)];
  if (out->terminated || out->truncated) m.in_episode = false;
}

std::unique_ptr<Env> OneLearnerEnv::Clone() const {
  return std::make_unique<OneLearnerEnv>(impl_->inner->Clone(), impl_->partner);
}

int OneLearnerEnv::learner() const {
  return impl_->learner;
}
const EnvBase& OneLearnerEnv::inner() const {
  return *impl_->inner;
}
std::span<const StepResult> OneLearnerEnv::agent_results() const {
  return impl_->steps;
}

}  // namespace rlnav
