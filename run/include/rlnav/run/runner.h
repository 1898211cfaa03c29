// Running a scenario's episodes, the one library call behind every door: `rlnav run`, `rlnav eval`,
// `rlnav.evaluate` / `rlnav.run_episodes` and each actor of `rlnav.distributed.evaluate`. It builds
// the scenario's env, puts the agents' policies inside the scenario's deployment layers (the
// follower shield) and runs and records episodes of an EpisodePlan.
//
//   // Its shipped policies (no names: each agent's BestAvailablePolicy).
//   ScenarioRunner runner(LoadScenarioByName("follower_deploy"), std::vector<PolicySource>{});
//   const EpisodePlan plan = MakeEpisodePlan(runner.scenario());
//   for (std::size_t i = 0; i < plan.size(); ++i) records.push_back(runner.Run(plan, i));
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "rlnav/env/gym.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/episode_runner.h"
#include "rlnav/run/episode_plan.h"
#include "rlnav/run/policies.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {

/// Whether the scenario's follower shield wraps the followers' policies.
enum class ShieldChoice {
  kScenario,  ///< as the scenario says (`rlnav eval`; Python's shield=None)
  kOff,       ///< the policies alone (`--no-shield`; shield=False)
  kRequired,  ///< as the scenario says, which must have one (shield=True)
};

/// Checks a start for `env` as `rlnav eval --seeds` does (CheckStartPose): one pose per world
/// robot, each finite, inside the workspace and clear of the obstacles. Throws
/// std::invalid_argument "start[1] (follower): expected a start clear of the obstacles, ...".
void CheckStartPoses(const EnvBase& env, std::span<const Pose2> start);

/// The scenario's env with one policy per agent inside the scenario's deployment layers.
class ScenarioRunner {
 public:
  /// Agent policies from their names (AgentPolicies: none, one, or one per agent); errors name
  /// `option` ("--policy", Python's "policy").
  ScenarioRunner(Scenario scenario, std::span<const PolicySource> policies,
                 ShieldChoice shield = ShieldChoice::kScenario,
                 const std::string& option = "--policy");
  /// Agent policies made by the caller (a Python object behind a Policy): one per agent.
  ScenarioRunner(Scenario scenario, std::vector<NamedPolicy> policies,
                 ShieldChoice shield = ShieldChoice::kScenario);
  ~ScenarioRunner();
  ScenarioRunner(const ScenarioRunner&) = delete;
  ScenarioRunner& operator=(const ScenarioRunner&) = delete;

  /// Episode `index` of `plan`, recorded (RunEpisode). `observer` sees every agent's every step.
  EpisodeRecord Run(const EpisodePlan& plan, std::size_t index, const StepObserver& observer = {});
  /// One episode reset with `seed` from `start` (empty: drawn).
  EpisodeRecord Run(std::uint64_t seed, std::span<const Pose2> start,
                    const StepObserver& observer = {});

  /// The scenario as run (its follower shield off under ShieldChoice::kOff).
  const Scenario& scenario() const { return scenario_; }
  EnvBase& env() { return *env_; }
  const EnvBase& env() const { return *env_; }
  /// Agent i's policy label ("follower_sac.policy + shield").
  const std::string& policy_label(int agent) const;
  /// The agents' distinct policy labels in agent order, joined by " + ".
  std::string label() const;
  /// The follower shields in use (owned by the policies), in agent order; empty without one.
  const std::vector<const agents::ContactShield*>& shields() const { return shields_; }
  /// Actions the shields replaced since the runner was made, summed over the followers.
  long interventions() const;

 private:
  // The policies inside the scenario's shield (BuildEnv has applied the ShieldChoice to it).
  void Init(std::vector<NamedPolicy> policies);

  Scenario scenario_;
  std::unique_ptr<EnvBase> env_;
  std::vector<NamedPolicy> policies_;
  std::vector<Policy*> agents_;
  std::vector<const agents::ContactShield*> shields_;
  EpisodeRecorder recorder_;
};

}  // namespace rlnav
