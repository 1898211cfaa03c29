// Builds an agent by algorithm name, for the command line and the scenario files.
#pragma once

#include <memory>
#include <random>
#include <string_view>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/ddpg.h"
#include "rlnav/agents/sac.h"

namespace rlnav::agents {

/// A new "ddpg", "td3" or "sac" agent for `observation_dim` inputs and `action_dim` actions,
/// networks initialised from `rng`. Throws std::invalid_argument for another name.
std::unique_ptr<Agent> MakeAgent(std::string_view algorithm, int observation_dim, int action_dim,
                                 const AgentConfigs& configs, std::mt19937_64& rng);

}  // namespace rlnav::agents
