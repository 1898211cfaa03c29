// The scalar keys of the collision dataset config (an encoder dataset file's `dataset:`), as data:
// one table drives reading, emitting and the key list of the strict reader, so that a field cannot
// be read but not written. (Every scenario section has its schema instead: rlnav/env/schema.h.)
#pragma once

#include <array>
#include <string_view>
#include <variant>

#include <Eigen/Core>

#include "rlnav/encoder/collision_dataset.h"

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

}  // namespace rlnav::internal
