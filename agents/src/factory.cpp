#include "rlnav/agents/factory.h"

#include <stdexcept>
#include <string>

namespace rlnav::agents {

std::unique_ptr<Agent> MakeAgent(std::string_view algorithm, int observation_dim, int action_dim,
                                 const AgentConfigs& configs, std::mt19937_64& rng) {
  if (algorithm == "sac") {
    return std::make_unique<SacAgent>(observation_dim, action_dim, configs.sac, rng);
  }
  if (algorithm == "td3") {
    return std::make_unique<Td3Agent>(observation_dim, action_dim, configs.td3, rng);
  }
  if (algorithm == "ddpg") {
    return std::make_unique<DdpgAgent>(observation_dim, action_dim, configs.ddpg, rng);
  }
  std::string message = "unknown algorithm '";
  message += algorithm;
  message += "' (expected sac, td3 or ddpg)";
  throw std::invalid_argument(message);
}

}  // namespace rlnav::agents
