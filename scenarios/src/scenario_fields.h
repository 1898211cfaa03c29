// The scalar keys of the collision dataset config (an encoder dataset file's `dataset:`), as data:
// one table drives reading, emitting and the key list of the strict reader, so that a field cannot
// be read but not written. (Every scenario section has its schema instead: rlnav/env/schema.h.)
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <string_view>
#include <variant>

#include <Eigen/Core>

#include "rlnav/encoder/collision_dataset.h"
#include "scenario_internal.h"

namespace rlnav::internal {

/// Whether a key is written when it holds its default.
enum class EmitDefault {
  kAlways,
  /// Only when it differs from the default: a key added after checkpoints were written (their
  /// stored scenario text, which `rlnav train --resume` compares, stays the same).
  kWhenSet,
};

/// One scalar (or 2-vector) key of struct S.
template <class S>
struct Field {
  std::string_view key;
  std::variant<double S::*, int S::*, bool S::*, Eigen::Vector2d S::*> member;
  EmitDefault emit = EmitDefault::kAlways;
};

// --- the encoder's collision dataset (Section 4.4.1, Table 4.5); `sensor` is a map ---

inline constexpr std::array<Field<CollisionDatasetConfig>, 11> kCollisionDatasetFields{{
    {"num_samples", &CollisionDatasetConfig::num_samples},
    {"workspace_size", &CollisionDatasetConfig::workspace_size},
    {"min_obstacles", &CollisionDatasetConfig::min_obstacles},
    {"max_obstacles", &CollisionDatasetConfig::max_obstacles},
    {"min_radius", &CollisionDatasetConfig::min_radius},
    {"max_radius", &CollisionDatasetConfig::max_radius},
    {"robot_radius", &CollisionDatasetConfig::robot_radius},
    {"v_sim", &CollisionDatasetConfig::v_sim},
    {"horizon", &CollisionDatasetConfig::horizon},
    {"rollout_dt", &CollisionDatasetConfig::rollout_dt},
    {"d_safe", &CollisionDatasetConfig::d_safe},
}};

// --- the table's reading and writing ---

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
