// What `rlnav run` and `rlnav eval` share beyond the episode runner (rlnav/eval/episode_runner.h):
// policies by name, the scenario's evaluation episodes, and the images drawn from the records.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/agents/controllers.h"
#include "rlnav/env/gym.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/episode_runner.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::tools {

/// The most episodes `rlnav run` and `rlnav eval` run in one command (each writes a record of
/// about 0.1 MB; the thesis evaluates 10 or 20).
inline constexpr int kMaxEpisodes = kMaxEvaluationEpisodes;
/// The images of a run or an evaluation overlay at most this many episodes (the first ones): more
/// cannot be told apart, and the records of every episode would otherwise stay in memory.
inline constexpr int kMaxImageEpisodes = 100;

/// A policy and the name it is reported under.
struct NamedPolicy {
  std::unique_ptr<Policy> policy;
  std::string label;  ///< "go-to-goal", "navigation_sac.policy", ...
};

/// The classical controllers by name: go-to-goal, apf, follow, random.
inline constexpr const char* kControllerNames = "go-to-goal, apf, follow, random";

/// `name` is a controller (kControllerNames) or a policy file (a path, or the name of a shipped
/// model in ModelDirectory()). A policy file must take `observation_dim` values. Throws
/// UsageError naming `option` ("--policy") for anything else.
NamedPolicy MakeNamedPolicy(const std::string& name, int observation_dim,
                            const std::string& option = "--policy");

/// The best policy available for `env`: the first shipped model <env>_sac.policy,
/// <env>_td3.policy, <env>_ddpg.policy in ModelDirectory() whose observation size fits, else
/// the classical controller of the env (navigation: go-to-goal, leader: apf, follower: follow).
/// `agent` is the agent it drives (its observation size; a formation's leader agent takes the
/// leader's policies).
NamedPolicy BestAvailablePolicy(const EnvBase& env, int agent = 0);

/// The same for an env called `env_name` ("navigation", "leader", "follower", "formation") whose
/// agents observe `observation_dim` values. "formation" (what drives each follower of a formation)
/// looks for formation_<algo>.policy first, then follower_<algo>.policy, else `follow`.
NamedPolicy BestAvailablePolicy(std::string_view env_name, int observation_dim);

/// Puts each follower agent's policy (policies[i] drives agent i of `env`) inside the scenario's
/// follower shield (agents::ShieldFollower with scenario.follower_shield) when the scenario
/// enables it, adding " + shield" to its label; with share_paths and more than one follower, the
/// shields share one agents::ShieldBoard. Returns the shields (owned by the policies), none when
/// nothing was done.
std::vector<const agents::ContactShield*> ApplyFollowerShield(const Scenario& scenario,
                                                              const EnvBase& env,
                                                              std::vector<NamedPolicy>* policies);

/// The evaluation set of `scenario` with `episodes` episodes (0: evaluation.episodes): episode i
/// is reset with evaluation.SeedOf(i), from evaluation.starts[i] where the scenario has one
/// (starts[i] then holds that pose, else nothing: a drawn start).
struct EpisodePlan {
  std::vector<std::uint64_t> seeds;
  std::vector<std::vector<Pose2>> starts;
};
EpisodePlan EvaluationPlan(const Scenario& scenario, int episodes);

/// The most legend entries (one per robot of each episode) the images of WriteEpisodeImages
/// hold: two legend columns beside a plot at the default 1200 x 900 px.
inline constexpr std::size_t kMaxLegendEntries = 40;

/// Draws the trajectory plot and the stacked time series of `records` (the episodes overlaid,
/// labelled "episode 1", ...) to `trajectory` and `timeseries` (PNG, written atomically). Only
/// the first kMaxLegendEntries / robots-per-episode episodes are drawn (all of them up to 40
/// one-robot or 13 three-robot episodes); the title then says "(first K of N episodes)".
void WriteEpisodeImages(std::span<const EpisodeRecord> records, const std::string& title,
                        const std::filesystem::path& trajectory,
                        const std::filesystem::path& timeseries);

}  // namespace rlnav::tools
