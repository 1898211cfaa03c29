// The scalar keys of each env config struct, as data: one table per struct drives reading, emitting
// and the key list of the strict reader, so that a field cannot be read but not written.
#pragma once

#include <array>
#include <string_view>
#include <variant>

#include <Eigen/Core>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/formation_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"

namespace rlnav::internal {

/// One scalar (or 2-vector) key of struct S.
template <class S>
struct Field {
  std::string_view key;
  std::variant<double S::*, int S::*, bool S::*, Eigen::Vector2d S::*> member;
};

inline constexpr std::array<Field<NavigationReward>, 7> kNavigationRewardFields{{
    {"success", &NavigationReward::success},
    {"goal_tolerance", &NavigationReward::goal_tolerance},
    {"boundary", &NavigationReward::boundary},
    {"progress", &NavigationReward::progress},
    {"distance", &NavigationReward::distance},
    {"velocity", &NavigationReward::velocity},
    {"angular", &NavigationReward::angular},
}};

inline constexpr std::array<Field<NavigationConfig>, 3> kNavigationFields{{
    {"max_steps", &NavigationConfig::max_steps},
    {"start_radius", &NavigationConfig::start_radius},
    {"start_min_goal_distance", &NavigationConfig::start_min_goal_distance},
}};

inline constexpr std::array<Field<LeaderReward>, 16> kLeaderRewardFields{{
    {"park", &LeaderReward::park},
    {"near_goal", &LeaderReward::near_goal},
    {"goal_tolerance", &LeaderReward::goal_tolerance},
    {"park_v", &LeaderReward::park_v},
    {"park_omega", &LeaderReward::park_omega},
    {"collision", &LeaderReward::collision},
    {"collision_distance", &LeaderReward::collision_distance},
    {"progress", &LeaderReward::progress},
    {"distance", &LeaderReward::distance},
    {"velocity", &LeaderReward::velocity},
    {"angular", &LeaderReward::angular},
    {"effort", &LeaderReward::effort},
    {"proximity", &LeaderReward::proximity},
    {"proximity_sigma", &LeaderReward::proximity_sigma},
    {"proximity_range", &LeaderReward::proximity_range},
    {"step", &LeaderReward::step},
}};

inline constexpr std::array<Field<LeaderConfig>, 5> kLeaderFields{{
    {"max_steps", &LeaderConfig::max_steps},
    {"start_radius", &LeaderConfig::start_radius},
    {"start_min_goal_distance", &LeaderConfig::start_min_goal_distance},
    {"start_min_clearance", &LeaderConfig::start_min_clearance},
    {"obstacle_jitter", &LeaderConfig::obstacle_jitter},
}};

inline constexpr std::array<Field<FollowerReward>, 21> kFollowerRewardFields{{
    {"joint_success", &FollowerReward::joint_success},
    {"leader_tolerance", &FollowerReward::leader_tolerance},
    {"slot_tolerance", &FollowerReward::slot_tolerance},
    {"boundary", &FollowerReward::boundary},
    {"relative_bound", &FollowerReward::relative_bound},
    {"collision", &FollowerReward::collision},
    {"collision_distance", &FollowerReward::collision_distance},
    {"velocity_match_v", &FollowerReward::velocity_match_v},
    {"velocity_match_omega", &FollowerReward::velocity_match_omega},
    {"progress", &FollowerReward::progress},
    {"distance", &FollowerReward::distance},
    {"lateral", &FollowerReward::lateral},
    {"in_zone", &FollowerReward::in_zone},
    {"aligned", &FollowerReward::aligned},
    {"aligned_y", &FollowerReward::aligned_y},
    {"proximity", &FollowerReward::proximity},
    {"proximity_sigma", &FollowerReward::proximity_sigma},
    {"proximity_range", &FollowerReward::proximity_range},
    {"orientation", &FollowerReward::orientation},
    {"velocity", &FollowerReward::velocity},
    {"angular", &FollowerReward::angular},
}};

/// FollowerConfig's own scalar keys. `slot` and `max_steps` come first: a formation's follower
/// section has neither (FormationConfig holds one slot per follower and its own step limit).
inline constexpr std::array<Field<FollowerConfig>, 5> kFollowerFields{{
    {"slot", &FollowerConfig::slot},
    {"max_steps", &FollowerConfig::max_steps},
    {"spawn_radius", &FollowerConfig::spawn_radius},
    {"spawn_heading_spread", &FollowerConfig::spawn_heading_spread},
    {"spawn_min_clearance", &FollowerConfig::spawn_min_clearance},
}};
inline constexpr std::size_t kFollowerFieldsNotInFormation = 2;

inline constexpr std::array<Field<FormationConfig>, 3> kFormationFields{{
    {"thesis_spawn_distance", &FormationConfig::thesis_spawn_distance},
    {"thesis_spawn_spacing", &FormationConfig::thesis_spawn_spacing},
    {"max_steps", &FormationConfig::max_steps},
}};

}  // namespace rlnav::internal
