// Building a scenario (the rlnav::scenarios library): its env with the encoder it observes through
// and its leader policy, once (each model file read once, one physics world), so that the tests,
// benchmarks, examples and the `rlnav` command line share one description of each experiment;
// the env `rlnav train` trains; a scenario's follower shields.
//
//   const Scenario s = LoadScenarioByName("leader_deploy");  // rlnav/scenarios/scenario.h
//   BuiltScenario built = Build(s);                          // built.env: the LeaderEnv
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "rlnav/agents/controllers.h"
#include "rlnav/env/gym.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {

/// What a scenario builds: the env with the encoder it observes through and the factory of its
/// leader policy (the same objects the env holds).
struct BuiltScenario {
  /// leader, follower, formation: the encoder the env observes obstacles through; null for
  /// navigation
  std::shared_ptr<const ObservationEncoder> encoder;
  /// follower, formation: makes the leader policy (each env copy gets its own instance; a model
  /// file is read once and copied); empty otherwise
  PolicyFactory leader_policy;
  /// The env: a single-agent Env for navigation, leader and follower (env->single_agent()), a
  /// FormationEnv for formation.
  std::unique_ptr<EnvBase> env;

  /// The env (moved out).
  std::unique_ptr<EnvBase> TakeEnv() { return std::move(env); }
  /// The env as a single-agent Env (moved out); throws std::invalid_argument naming the env
  /// and its agent count for a formation.
  std::unique_ptr<Env> TakeSingleAgentEnv();
};

/// Validates `scenario` by building it, once: Validate, then the encoder (its model file read
/// once), the leader policy (its file read once), and the env (one World). Throws
/// std::invalid_argument "<key path>: <detail>", an InputError at the key's file and line when the
/// scenario was loaded from a file.
BuiltScenario Build(const Scenario& scenario);

/// The single-agent env `rlnav train` trains on: Build(scenario)'s env for navigation, leader
/// and follower; for formation a rlnav::OneLearnerEnv over the scenario's FormationEnv whose
/// partners act with training.partner_policy (its file read once). Throws as Build, and
/// std::invalid_argument at training.partner_policy for a formation without one.
std::unique_ptr<Env> BuildTrainingEnv(const Scenario& scenario);

/// The follower shields of `scenario` for `env` (an env built from it): one per agent of env, in
/// agent order, null for an agent that is not a follower; empty if the scenario's
/// follower_shield is off. Each takes the collision distance and relative bound of the scenario's
/// follower reward; with share_paths and more than one follower they share one ShieldBoard (and
/// must then act, or filter, in agent order every step). With `inners` (one entry per agent),
/// each follower agent's policy is moved out of its entry into its shield and the other entries
/// are left as they are; without it, or for a null entry, the shield is filter-only
/// (ContactShield::Filter).
std::vector<std::unique_ptr<agents::ContactShield>> MakeFollowerShields(
    const Scenario& scenario, const EnvBase& env,
    std::vector<std::unique_ptr<Policy>>* inners = nullptr);

}  // namespace rlnav
