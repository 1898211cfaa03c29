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
#include "scenario_fields.h"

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

// The keys of `fields` (from `first` on) followed by `extra`.
template <class S, std::size_t N>
std::vector<std::string_view> KeysOf(const std::array<Field<S>, N>& fields,
                                     std::initializer_list<std::string_view> extra,
                                     std::size_t first = 0) {
  std::vector<std::string_view> keys;
  for (std::size_t i = first; i < N; ++i)
    keys.push_back(fields[i].key);
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

// Reads the keys of `fields` (from `first` on) that the map `node` has onto `*out`.
template <class S, std::size_t N>
void ReadFields(const YamlNode& node, const std::array<Field<S>, N>& fields, S* out,
                std::size_t first = 0) {
  for (std::size_t i = first; i < N; ++i) {
    std::visit([&](auto member) { node.Get(fields[i].key, &(out->*member)); }, fields[i].member);
  }
}

// --- emitting ---

/// A double as FormatNumber writes it.
void EmitNumber(YAML::Emitter& out, double value);

/// [x, y] as a flow list.
void EmitVector2(YAML::Emitter& out, const Eigen::Vector2d& v);

// Emits the keys of `fields` (from `first` on) into the current map; a kWhenSet key only when
// it differs from its default.
template <class S, std::size_t N>
void EmitFields(YAML::Emitter& out, const std::array<Field<S>, N>& fields, const S& value,
                std::size_t first = 0) {
  static const S defaults{};
  for (std::size_t i = first; i < N; ++i) {
    if (fields[i].emit == internal::EmitDefault::kWhenSet &&
        std::visit([&](auto member) { return value.*member == defaults.*member; },
                   fields[i].member)) {
      continue;
    }
    out << YAML::Key << std::string(fields[i].key) << YAML::Value;
    std::visit(
        [&](auto member) {
          const auto& v = value.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            EmitNumber(out, v);
          } else if constexpr (std::is_same_v<T, int>) {
            out << v;
          } else if constexpr (std::is_same_v<T, bool>) {
            out << (v ? "true" : "false");
          } else {
            EmitVector2(out, v);
          }
        },
        fields[i].member);
  }
}

}  // namespace rlnav::internal
