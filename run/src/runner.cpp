#include "rlnav/run/runner.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "rlnav/agents/controllers.h"

namespace rlnav {
namespace {

std::unique_ptr<EnvBase> BuildEnv(Scenario* scenario, ShieldChoice shield) {
  if (shield == ShieldChoice::kRequired && !scenario->follower_shield.enabled) {
    throw std::invalid_argument("shield: scenario '" + scenario->name + "' has no follower_shield");
  }
  if (shield == ShieldChoice::kOff) scenario->follower_shield.enabled = false;
  return Build(*scenario).TakeEnv();
}

}  // namespace

void CheckStartPoses(const EnvBase& env, std::span<const Pose2> start) {
  const EnvSpec& spec = env.spec();
  if (start.size() != spec.robots.size()) {
    throw std::invalid_argument("start: expected " + std::to_string(spec.robots.size()) +
                                " poses (one per robot: " + std::to_string(spec.robots.size()) +
                                " in env '" + spec.name + "'), got " +
                                std::to_string(start.size()));
  }
  if (env.world() == nullptr) {
    throw std::invalid_argument("start: env '" + spec.name + "' has no world to start in");
  }
  const WorldConfig& world = env.world()->config();
  for (std::size_t i = 0; i < start.size(); ++i) {
    try {
      CheckStartPose(world, world.robots.at(i).radius, start[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("start[" + std::to_string(i) + "] (" + spec.robots[i].name +
                                  "): " + e.what());
    }
  }
}

ScenarioRunner::ScenarioRunner(Scenario scenario, std::span<const PolicySource> policies,
                               ShieldChoice shield, const std::string& option)
    : scenario_(std::move(scenario)), env_(BuildEnv(&scenario_, shield)) {
  Init(AgentPolicies(*env_, policies, option));
}

ScenarioRunner::ScenarioRunner(Scenario scenario, std::vector<NamedPolicy> policies,
                               ShieldChoice shield)
    : scenario_(std::move(scenario)), env_(BuildEnv(&scenario_, shield)) {
  if (policies.size() != static_cast<std::size_t>(env_->num_agents())) {
    throw std::invalid_argument("policies: expected one per agent (" +
                                std::to_string(env_->num_agents()) + "), got " +
                                std::to_string(policies.size()));
  }
  for (const NamedPolicy& p : policies) {
    if (!p.policy) throw std::invalid_argument("policies: a policy is null");
  }
  Init(std::move(policies));
}

ScenarioRunner::~ScenarioRunner() = default;

void ScenarioRunner::Init(std::vector<NamedPolicy> policies) {
  policies_ = std::move(policies);
  shields_ = ApplyFollowerShield(scenario_, *env_, &policies_);
  for (NamedPolicy& p : policies_)
    agents_.push_back(p.policy.get());
}

EpisodeRecord ScenarioRunner::Run(const EpisodePlan& plan, std::size_t index,
                                  const StepObserver& observer) {
  if (index >= plan.size()) {
    throw std::invalid_argument("episode " + std::to_string(index) + ": the plan has " +
                                std::to_string(plan.size()) + " episodes");
  }
  return Run(plan.seeds[index], plan.starts[index], observer);
}

EpisodeRecord ScenarioRunner::Run(std::uint64_t seed, std::span<const Pose2> start,
                                  const StepObserver& observer) {
  if (!start.empty()) CheckStartPoses(*env_, start);
  return RunEpisode(*env_, agents_, seed, start, recorder_, observer);
}

const std::string& ScenarioRunner::policy_label(int agent) const {
  return policies_.at(static_cast<std::size_t>(agent)).label;
}

std::string ScenarioRunner::label() const {
  std::vector<std::string> distinct;
  for (const NamedPolicy& p : policies_)
    if (std::find(distinct.begin(), distinct.end(), p.label) == distinct.end())
      distinct.push_back(p.label);
  std::string label;
  for (const std::string& l : distinct)
    label += label.empty() ? l : " + " + l;
  return label;
}

long ScenarioRunner::interventions() const {
  long total = 0;
  for (const agents::ContactShield* s : shields_)
    total += s->interventions();
  return total;
}

}  // namespace rlnav
