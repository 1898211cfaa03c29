#include "rlnav/eval/episode_runner.h"

#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/io/file_io.h"

namespace rlnav {

namespace fs = std::filesystem;

EpisodeRecord RunEpisode(Env& env, Policy& policy, std::uint64_t seed, const EpisodeStart* start,
                         EpisodeRecorder& recorder, const StepObserver& observer) {
  auto* navigation = dynamic_cast<NavigationEnv*>(&env);
  auto* leader = dynamic_cast<LeaderEnv*>(&env);
  auto* follower = dynamic_cast<FollowerEnv*>(&env);
  if (navigation == nullptr && leader == nullptr && follower == nullptr) {
    throw std::invalid_argument("RunEpisode: env '" + std::string(env.name()) +
                                "' is not a navigation, leader or follower env");
  }
  if (start != nullptr) {
    if (navigation != nullptr) navigation->SetNextStart(start->first);
    if (leader != nullptr) leader->SetNextStart(start->first);
    if (follower != nullptr) follower->SetNextStart(start->first, start->second);
  }
  const World& world = navigation != nullptr ? navigation->world()
                       : leader != nullptr   ? leader->world()
                                             : follower->world();
  const int max_steps = navigation != nullptr ? navigation->config().max_steps
                        : leader != nullptr   ? leader->config().max_steps
                                              : follower->config().max_steps;
  recorder.Reserve(max_steps);
  ResetResult reset;
  env.ResetInto(seed, &reset);
  policy.Reset();
  if (follower != nullptr) {
    // Robot 0 is the scripted leader (not an agent), robot 1 the follower holding its slot.
    const RobotBinding bindings[] = {
        {RobotRole::kLeader, -1, -1, Eigen::Vector2d::Zero()},
        {RobotRole::kFollower, 0, 0, follower->config().slot},
    };
    const Info infos[] = {reset.info};
    recorder.Begin(world, bindings, infos, env.name(), seed);
  } else {
    recorder.Begin(world, reset.info, env.name(), seed,
                   leader != nullptr ? RobotRole::kLeader : RobotRole::kRobot);
  }
  Eigen::VectorXd observation = reset.observation;
  Eigen::VectorXd action(env.action_space().size());
  StepResult step;
  while (true) {
    const EdgeReading* edges = leader != nullptr ? &leader->edges() : nullptr;
    policy.Act(PolicyInput{observation, edges}, action);
    env.StepInto(action, &step);
    recorder.Append(world, step.info, action.cwiseMax(-1.0).cwiseMin(1.0));
    if (observer) observer(observation, action, step);
    observation = step.observation;
    if (step.terminated || step.truncated) break;
  }
  return recorder.record();
}

EpisodeRecord RunFormationEpisode(FormationEnv& env, std::span<Policy* const> policies,
                                  std::uint64_t seed, EpisodeRecorder& recorder) {
  const int agents = env.num_agents();
  if (static_cast<int>(policies.size()) != agents) {
    throw std::invalid_argument("RunFormationEpisode: expected " + std::to_string(agents) +
                                " policies (one per follower), got " +
                                std::to_string(policies.size()));
  }
  recorder.Reserve(env.config().max_steps);
  MultiResetResult reset;
  env.ResetInto(seed, &reset);
  std::vector<RobotBinding> bindings;
  bindings.push_back({RobotRole::kLeader, -1, -1, Eigen::Vector2d::Zero()});
  for (int i = 0; i < agents; ++i) {
    bindings.push_back(
        {RobotRole::kFollower, i, 0, env.config().slots[static_cast<std::size_t>(i)]});
    policies[static_cast<std::size_t>(i)]->Reset();
  }
  recorder.Begin(env.world(), bindings, reset.infos, "formation", seed);
  std::vector<Eigen::VectorXd> observations = reset.observations;
  Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(2, agents);
  Eigen::VectorXd action(2);
  MultiStepResult step;
  bool formation_success = false;
  TerminationReason reason = TerminationReason::kNone;
  while (true) {
    for (int i = 0; i < agents; ++i) {
      if (env.done(i)) {
        actions.col(i).setZero();  // a follower that is done no longer acts
        continue;
      }
      policies[static_cast<std::size_t>(i)]->Act(
          PolicyInput{observations[static_cast<std::size_t>(i)], nullptr}, action);
      actions.col(i) = action.cwiseMax(-1.0).cwiseMin(1.0);
    }
    env.StepInto(actions, &step);
    recorder.Append(env.world(), step.infos, actions);
    formation_success = formation_success || step.formation_success;
    observations = step.observations;
    if (step.all_done) break;
  }
  reason = recorder.record().reason;
  recorder.SetOutcome(reason, formation_success);
  return recorder.record();
}

void WriteRecordAtomically(const EpisodeRecord& record, const fs::path& dir) {
  const fs::path temp = TemporarySibling(dir);
  std::error_code ec;
  try {
    WriteEpisodeRecord(record, temp);
    fs::rename(temp, dir);
  } catch (...) {
    fs::remove_all(temp, ec);
    throw;
  }
}

}  // namespace rlnav
