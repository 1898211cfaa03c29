// Agent configs for the agent tests: Table 4.3 defaults with small networks.
#pragma once

#include <utility>
#include <vector>

namespace rlnav::agents::testing {

// `Config`'s defaults with the hidden layers `hidden`.
template <class Config>
Config WithHidden(std::vector<int> hidden) {
  Config config;
  config.hidden = std::move(hidden);
  return config;
}

}  // namespace rlnav::agents::testing
