// The scalar keys of each env config struct, as data: one table per struct drives reading, emitting
// and the key list of the strict reader, so that a field cannot be read but not written.
#pragma once

#include <array>
#include <string_view>
#include <variant>

#include <Eigen/Core>

#include "rlnav/agents/ddpg.h"
#include "rlnav/agents/noise.h"
#include "rlnav/agents/sac.h"
#include "rlnav/agents/trainer.h"
#include "rlnav/encoder/collision_dataset.h"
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

inline constexpr std::array<Field<FormationConfig>, 5> kFormationFields{{
    {"thesis_spawn_behind", &FormationConfig::thesis_spawn_behind},
    {"thesis_spawn_spacing", &FormationConfig::thesis_spawn_spacing},
    {"thesis_spawn_heading_spread", &FormationConfig::thesis_spawn_heading_spread},
    {"stop_on_failure", &FormationConfig::stop_on_failure},
    {"max_steps", &FormationConfig::max_steps},
}};

// --- agents (Table 4.3); `hidden` (a list) and TD3's `exploration` (a map) are read by hand ---

inline constexpr std::array<Field<agents::DdpgConfig>, 6> kDdpgFields{{
    {"actor_learning_rate", &agents::DdpgConfig::actor_learning_rate},
    {"critic_learning_rate", &agents::DdpgConfig::critic_learning_rate},
    {"gradient_threshold", &agents::DdpgConfig::gradient_threshold},
    {"tau", &agents::DdpgConfig::tau},
    {"gamma", &agents::DdpgConfig::gamma},
    {"exploration_std", &agents::DdpgConfig::exploration_std},
}};

inline constexpr std::array<Field<agents::Td3Config>, 8> kTd3Fields{{
    {"actor_learning_rate", &agents::Td3Config::actor_learning_rate},
    {"critic_learning_rate", &agents::Td3Config::critic_learning_rate},
    {"gradient_threshold", &agents::Td3Config::gradient_threshold},
    {"tau", &agents::Td3Config::tau},
    {"gamma", &agents::Td3Config::gamma},
    {"target_noise", &agents::Td3Config::target_noise},
    {"target_noise_clip", &agents::Td3Config::target_noise_clip},
    {"policy_delay", &agents::Td3Config::policy_delay},
}};

inline constexpr std::array<Field<agents::OrnsteinUhlenbeckConfig>, 4> kOuFields{{
    {"mean", &agents::OrnsteinUhlenbeckConfig::mean},
    {"sigma", &agents::OrnsteinUhlenbeckConfig::sigma},
    {"theta", &agents::OrnsteinUhlenbeckConfig::theta},
    {"dt", &agents::OrnsteinUhlenbeckConfig::dt},
}};

inline constexpr std::array<Field<agents::SacConfig>, 10> kSacFields{{
    {"actor_learning_rate", &agents::SacConfig::actor_learning_rate},
    {"critic_learning_rate", &agents::SacConfig::critic_learning_rate},
    {"gradient_threshold", &agents::SacConfig::gradient_threshold},
    {"tau", &agents::SacConfig::tau},
    {"gamma", &agents::SacConfig::gamma},
    {"initial_alpha", &agents::SacConfig::initial_alpha},
    {"alpha_learning_rate", &agents::SacConfig::alpha_learning_rate},
    {"target_entropy", &agents::SacConfig::target_entropy},
    {"log_std_min", &agents::SacConfig::log_std_min},
    {"log_std_max", &agents::SacConfig::log_std_max},
}};

/// TrainerConfig's int, double and bool keys (Table 4.4). The 64-bit `replay_capacity`, `seed`
/// and `eval_seed`, and the algorithm-dependent `stop_score` and `average_window`, are read by
/// hand.
inline constexpr std::array<Field<agents::TrainerConfig>, 14> kTrainerFields{{
    {"max_episodes", &agents::TrainerConfig::max_episodes},
    {"batch_size", &agents::TrainerConfig::batch_size},
    {"warmup_actions", &agents::TrainerConfig::warmup_actions},
    {"update_every", &agents::TrainerConfig::update_every},
    {"updates_per_round", &agents::TrainerConfig::updates_per_round},
    {"update_threads", &agents::TrainerConfig::update_threads},
    {"curriculum_episodes", &agents::TrainerConfig::curriculum_episodes},
    {"curriculum_start_radius", &agents::TrainerConfig::curriculum_start_radius},
    {"n_step", &agents::TrainerConfig::n_step},
    {"eval_every", &agents::TrainerConfig::eval_every},
    {"eval_episodes", &agents::TrainerConfig::eval_episodes},
    {"checkpoint_every", &agents::TrainerConfig::checkpoint_every},
    {"checkpoint_replay", &agents::TrainerConfig::checkpoint_replay},
    {"max_wall_seconds", &agents::TrainerConfig::max_wall_seconds},
}};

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
