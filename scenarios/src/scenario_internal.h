// The pieces of the scenario binding that its files share: emitting (scenario_emit.cpp), layered
// loading (scenario.cpp) and encoder dataset files (encoder_dataset.cpp); the sections themselves
// are read and written by their schemas (config_yaml.h). yaml-cpp types stay in src/.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "config_yaml.h"
#include "rlnav/scenarios/scenario.h"
#include "rlnav/scenarios/yaml_node.h"

namespace rlnav::internal {

/// The sections of a scenario file that only some env kinds have: read (an error where one does
/// not apply) and emitted by that rule.
struct Section {
  std::string_view key;
  bool (*applies)(EnvKind kind);
  std::string_view why;  ///< why it does not apply to the others
};

inline bool HasLeaderPolicy(EnvKind kind) {
  return kind == EnvKind::kFollower || kind == EnvKind::kFormation;
}

inline constexpr std::array<Section, 3> kSections = {{
    {"encoder", [](EnvKind kind) { return kind != EnvKind::kNavigation; },
     "it observes no obstacles"},
    {"leader_policy", HasLeaderPolicy, "only follower and formation have a scripted leader"},
    {"follower_shield", HasLeaderPolicy, "only follower and formation have followers"},
}};

/// Whether the section `key` of kSections applies to `kind`.
inline bool SectionApplies(std::string_view key, EnvKind kind) {
  for (const Section& s : kSections) {
    if (s.key == key) return s.applies(kind);
  }
  return true;
}

// --- reading ---

/// Whether a name given for a scenario or an encoder dataset file is a path (it has a '/' or ends
/// in .yaml or .yml) rather than a built-in name: what LoadScenarioByName and
/// LoadEncoderDatasetByName both go by.
inline bool NamesAFile(std::string_view path_or_name) {
  return path_or_name.find('/') != std::string_view::npos || path_or_name.ends_with(".yaml") ||
         path_or_name.ends_with(".yml");
}

}  // namespace rlnav::internal
