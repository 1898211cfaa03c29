#include "episodes.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "commands.h"
#include "rlnav/agents/agent.h"
#include "rlnav/agents/controllers.h"
#include "rlnav/agents/trainer.h"
#include "rlnav/env/follower_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/from_records.h"
#include "rlnav/render/plots.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

// A policy file that must take `observation_dim` values.
std::unique_ptr<agents::ActorPolicy> LoadSized(const fs::path& path, int observation_dim,
                                               const std::string& option) {
  std::unique_ptr<agents::ActorPolicy> policy;
  try {
    policy = agents::LoadPolicy(path);
  } catch (const std::exception& e) {
    std::string message = option;
    message += ": '";
    message += path.string();
    message += "' is not a policy file: ";
    message += e.what();
    throw UsageError(message);
  }
  const long inputs = static_cast<long>(policy->network().input_size());
  if (inputs != observation_dim) {
    std::string message = option;
    message += ": '";
    message += path.string();
    message += "' takes a " + std::to_string(inputs) + "-value observation, the env gives " +
               std::to_string(observation_dim);
    throw UsageError(message);
  }
  return policy;
}

}  // namespace

NamedPolicy MakeNamedPolicy(const std::string& name, int observation_dim,
                            const std::string& option) {
  if (name == "go-to-goal") return {std::make_unique<agents::GoToGoalController>(), name};
  if (name == "apf") return {std::make_unique<agents::ApfController>(), name};
  if (name == "follow") return {std::make_unique<agents::FollowerController>(), name};
  if (name == "random") return {std::make_unique<agents::RandomPolicy>(1), name};
  fs::path path;
  try {
    path = ResolveModelPath(name, fs::current_path());
  } catch (const std::invalid_argument& e) {
    std::string message = option;
    message += ": '";
    message += name;
    message += "' is neither one of ";
    message += kControllerNames;
    message += " nor a policy file (";
    message += e.what();
    message += ")";
    throw UsageError(message);
  }
  return {LoadSized(path, observation_dim, option), name};
}

NamedPolicy BestAvailablePolicy(const Env& env) {
  return BestAvailablePolicy(env.name(), static_cast<int>(env.observation_space().size()));
}

NamedPolicy BestAvailablePolicy(std::string_view env_name, int observation_dim) {
  // A formation's followers take a shipped formation follower first, else the follower's.
  std::vector<std::string_view> prefixes{env_name};
  if (env_name == "formation") prefixes.push_back("follower");
  for (std::string_view prefix : prefixes) {
    for (const char* algorithm : {"sac", "td3", "ddpg"}) {
      std::string file(prefix);
      file += "_";
      file += algorithm;
      file += ".policy";
      const fs::path path = ModelDirectory() / file;
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) continue;
      try {
        return {LoadSized(path, observation_dim, "--policy"), file};
      } catch (const UsageError&) {
        continue;  // trained for another observation (e.g. another encoder): not a fit
      }
    }
  }
  const std::string_view kind = env_name;
  if (kind == "leader") return {std::make_unique<agents::ApfController>(), "apf"};
  if (kind == "follower" || kind == "formation") {
    return {std::make_unique<agents::FollowerController>(), "follow"};
  }
  return {std::make_unique<agents::GoToGoalController>(), "go-to-goal"};
}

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
  recorder.Reserve(env.config().follower.max_steps);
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

EpisodePlan EvaluationPlan(const Scenario& scenario, int episodes) {
  const EvaluationSpec& e = scenario.evaluation;
  const int n = episodes > 0 ? episodes : e.episodes;
  EpisodePlan plan;
  for (int i = 0; i < n; ++i) {
    plan.seeds.push_back(e.SeedOf(i));
    if (static_cast<std::size_t>(i) < e.starts.size()) {
      plan.starts.push_back(EpisodeStart{e.starts[static_cast<std::size_t>(i)], {}});
    } else {
      plan.starts.push_back(std::nullopt);
    }
  }
  return plan;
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

void WriteEpisodeImages(std::span<const EpisodeRecord> records, const std::string& title,
                        const fs::path& trajectory, const fs::path& timeseries) {
  render::Scene scene = render::SceneFromRecords(records);
  scene.title = title;
  render::WritePng(render::DrawTrajectoryPlot(scene).image, trajectory);
  render::TimeSeriesPlot plot = render::TimeSeriesFromRecords(records);
  plot.title = title;
  render::Style style;
  // As `rlnav plot timeseries`: 160 px a panel plus margins, at least the default 900.
  style.height_px = std::max(style.height_px, 160 * static_cast<int>(plot.panels.size()) + 120);
  render::WritePng(render::DrawTimeSeries(plot, style).image, timeseries);
}

}  // namespace rlnav::tools
