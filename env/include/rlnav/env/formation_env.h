// `formation`: a leader driven by a Policy and K learned followers holding slots in the leader
// frame (Section 5.4's triangle), with a parallel multi-agent API.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "rlnav/env/follower_env.h"

namespace rlnav {

/// How the followers start.
enum class FormationSpawn {
  kNearSlots,  ///< each follower as in `follower`: within spawn_radius of its slot
  kThesis,     ///< all followers close together about thesis_spawn_distance from the leader
};

/// Configuration of `formation`.
struct FormationConfig {
  /// Leader world, follower body, rewards, spawn radius and thresholds, as for `follower`
  /// (its `slot` is ignored: `slots` below holds one per follower).
  FollowerConfig follower;
  /// m, one slot per follower in the leader frame; default: the triangle of Section 5.4.
  std::vector<Eigen::Vector2d> slots{{-1.0, 0.75}, {-1.0, -0.75}};
  FormationSpawn spawn = FormationSpawn::kNearSlots;
  double thesis_spawn_distance = 6.0;  ///< m, leader to the followers' cluster centre
  double thesis_spawn_spacing = 0.6;   ///< m, between neighbouring followers in the cluster
  int max_steps = 600;
};

/// Per-agent results of one Reset.
struct MultiResetResult {
  std::vector<Eigen::VectorXd> observations;  ///< one per follower, layout of `follower`
  std::vector<Info> infos;
};

/// Per-agent results of one Step. An agent that is done (terminated or truncated) keeps its last
/// observation, gets reward 0 and no longer acts; the episode ends when every agent is done.
struct MultiStepResult {
  std::vector<Eigen::VectorXd> observations;
  std::vector<double> rewards;
  std::vector<char> terminated;
  std::vector<char> truncated;
  std::vector<Info> infos;
  bool all_done = false;
  /// True when every follower sat in its slot with the leader parked at the same step.
  bool formation_success = false;
};

/// Leader + K followers. Followers' observations and rewards are those of `follower` for their own
/// slot. Robot-robot contact (centre distance <= sum of radii) is a collision for both robots.
/// Formation success (every follower within slot_tolerance, leader within leader_tolerance of
/// the goal, at the same step) terminates every remaining agent with reason `success`.
class FormationEnv {
 public:
  FormationEnv(const FormationConfig& config, std::shared_ptr<const ObservationEncoder> encoder,
               PolicyFactory leader_policy);
  ~FormationEnv();

  int num_agents() const;
  const Box& observation_space() const;  ///< per agent
  const Box& action_space() const;       ///< per agent
  void ResetInto(std::optional<std::uint64_t> seed, MultiResetResult* out);
  /// `actions` is (2 x num_agents), column i for follower i (ignored once it is done).
  void StepInto(const Eigen::Ref<const Eigen::MatrixXd>& actions, MultiStepResult* out);
  MultiResetResult Reset(std::optional<std::uint64_t> seed = std::nullopt);
  MultiStepResult Step(const Eigen::Ref<const Eigen::MatrixXd>& actions);

  /// Starts the next episode from these poses (one per follower) instead of random ones.
  void SetNextStart(const Pose2& leader, const std::vector<Pose2>& followers);
  bool done(int agent) const;
  const FormationConfig& config() const;
  const World& world() const;  ///< robot 0 is the leader, robot 1 + i follower i
  SlotError slot_error(int agent) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
