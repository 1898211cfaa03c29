// Policies by name, as every door takes them (`--policy`, `rlnav.evaluate`, `rlnav.distributed`):
// a classical controller's name, a policy file or the name of a shipped model, or "default" for
// the best policy shipped for the agent; and the scenario's deployment layers (the follower
// shield) around them.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/agents/controllers.h"
#include "rlnav/env/gym.h"
#include "rlnav/scenarios/build.h"

namespace rlnav {

/// A policy and the name it is reported under.
struct NamedPolicy {
  std::unique_ptr<Policy> policy;
  std::string label;  ///< "go-to-goal", "navigation_sac.policy", ... (+ " + shield")
};

/// The classical controllers by name: go-to-goal, apf, dwa, follow, random.
inline constexpr std::string_view kControllerNames = "go-to-goal, apf, dwa, follow, random";

/// Whether `name` is one of kControllerNames.
bool IsControllerName(std::string_view name);

/// A policy as a door names it, made portable (a Ray actor on another machine makes the same
/// policy from it): a controller's name, or the name and bytes of a policy file.
struct PolicySource {
  std::string name;                  ///< the name as given ("go-to-goal", "models/x.policy")
  std::optional<std::string> bytes;  ///< a policy file's content; empty for a controller
};

/// Resolves `name`: a controller (kControllerNames), else a policy file (a path, or the name of a
/// shipped model in ModelDirectory(); ResolveModelPath), whose bytes are read. Throws
/// std::invalid_argument naming `option` for anything else.
PolicySource ResolvePolicySource(const std::string& name, const std::string& option = "--policy");

/// The policy of `source`, which must take `observation_dim` values (a policy file's input size).
/// Throws std::invalid_argument naming `option` for a file that is not a policy or does not fit.
NamedPolicy MakeNamedPolicy(const PolicySource& source, int observation_dim,
                            const std::string& option = "--policy");

/// MakeNamedPolicy(ResolvePolicySource(name, option), observation_dim, option).
NamedPolicy MakeNamedPolicy(const std::string& name, int observation_dim,
                            const std::string& option = "--policy");

/// The best policy available for agent `agent` of `env`: the first shipped model
/// <env>_sac.policy, <env>_td3.policy, <env>_ddpg.policy in ModelDirectory() whose observation
/// size fits, else the classical controller of the env (navigation: go-to-goal, leader: apf,
/// follower: follow). A formation's leader agent takes the leader's policies; its followers look
/// for formation_<algo>.policy first, then follower_<algo>.policy, else `follow`.
NamedPolicy BestAvailablePolicy(const EnvBase& env, int agent = 0);

/// The same for an env called `env_name` ("navigation", "leader", "follower", "formation") whose
/// agents observe `observation_dim` values.
NamedPolicy BestAvailablePolicy(std::string_view env_name, int observation_dim);

/// One policy per agent of `env` from the names a door was given, as `rlnav run --policy`: none,
/// every agent's BestAvailablePolicy; one, every agent's (one instance each); else one per agent
/// in agent order. "default" stands for that agent's BestAvailablePolicy. Throws
/// std::invalid_argument naming `option` for another count, or for one name given to agents that
/// observe different sizes.
std::vector<NamedPolicy> AgentPolicies(const EnvBase& env, std::span<const PolicySource> names,
                                       const std::string& option = "--policy");

/// Puts each follower agent's policy (policies[i] drives agent i of `env`) inside the scenario's
/// follower shield (MakeFollowerShields) when the scenario enables it, adding " + shield" to its
/// label; with share_paths and more than one follower, the shields share one
/// agents::ShieldBoard. Returns the shields (owned by the policies), none when nothing was done.
std::vector<const agents::ContactShield*> ApplyFollowerShield(const Scenario& scenario,
                                                              const EnvBase& env,
                                                              std::vector<NamedPolicy>* policies);

}  // namespace rlnav
