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

NamedPolicy BestAvailablePolicy(const EnvBase& env, int agent) {
  const EnvSpec& spec = env.spec();
  const int dim = spec.ObservationSpaceOf(agent).size();
  // A formation's leader agent observes as the leader env's robot: it takes a leader's policy.
  const bool leader_agent =
      spec.name == "formation" &&
      spec.robots[static_cast<std::size_t>(spec.AgentRobot(agent))].role == RobotRole::kLeader;
  return BestAvailablePolicy(leader_agent ? std::string_view("leader") : env.name(), dim);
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

std::vector<const agents::ContactShield*> ApplyFollowerShield(const Scenario& scenario,
                                                              const EnvBase& env,
                                                              std::vector<NamedPolicy>* policies) {
  std::vector<const agents::ContactShield*> applied;
  if (!scenario.follower_shield.enabled) return applied;
  std::vector<std::unique_ptr<Policy>> inners;
  for (NamedPolicy& p : *policies)
    inners.push_back(std::move(p.policy));
  // The followers' policies move into their shields; the other entries keep theirs.
  std::vector<std::unique_ptr<agents::ContactShield>> shields =
      MakeFollowerShields(scenario, env, &inners);
  for (std::size_t i = 0; i < policies->size(); ++i) {
    NamedPolicy& p = (*policies)[i];
    if (!shields[i]) {
      p.policy = std::move(inners[i]);  // not a follower
      continue;
    }
    applied.push_back(shields[i].get());
    p.policy = std::move(shields[i]);
    p.label += " + shield";
  }
  return applied;
}

EpisodePlan EvaluationPlan(const Scenario& scenario, int episodes) {
  const EvaluationSpec& e = scenario.evaluation;
  const int n = episodes > 0 ? episodes : e.episodes;
  EpisodePlan plan;
  for (int i = 0; i < n; ++i) {
    plan.seeds.push_back(e.SeedOf(i));
    if (static_cast<std::size_t>(i) < e.starts.size()) {
      plan.starts.push_back({e.starts[static_cast<std::size_t>(i)]});
    } else {
      plan.starts.emplace_back();
    }
  }
  return plan;
}

void WriteEpisodeImages(std::span<const EpisodeRecord> records, const std::string& title,
                        const fs::path& trajectory, const fs::path& timeseries) {
  // One legend entry per robot of every episode: beyond kMaxLegendEntries the default-size
  // images have no room left for the plot, so the later episodes are left out of them.
  const std::size_t robots =
      records.empty() ? 1 : std::max<std::size_t>(1, records.front().robots.size());
  const std::size_t shown =
      std::min(records.size(), std::max<std::size_t>(1, kMaxLegendEntries / robots));
  std::string heading = title;
  if (shown < records.size()) {
    heading +=
        " (first " + std::to_string(shown) + " of " + std::to_string(records.size()) + " episodes)";
  }
  records = records.first(shown);
  render::Scene scene = render::SceneFromRecords(records);
  scene.title = heading;
  render::WritePng(render::DrawTrajectoryPlot(scene).image, trajectory);
  render::TimeSeriesPlot plot = render::TimeSeriesFromRecords(records);
  plot.title = heading;
  render::Style style;
  // As `rlnav plot timeseries`: 160 px a panel plus margins, at least the default 900.
  style.height_px = std::max(style.height_px, 160 * static_cast<int>(plot.panels.size()) + 120);
  render::WritePng(render::DrawTimeSeries(plot, style).image, timeseries);
}

}  // namespace rlnav::tools
