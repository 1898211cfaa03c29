// `leader`: SAC-LSTM leader navigation among obstacles, Section 4.4.2 (Eq. 3.6, 4.8-4.17,
// Table 4.7).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rlnav/env/gym.h"
#include "rlnav/env/schema.h"
#include "rlnav/env/world.h"

namespace rlnav {

/// Table 4.7: the leader's five training obstacles (two moving at constant velocity).
std::vector<ObstacleConfig> Table47Obstacles();

/// The Gaussian obstacle repulsion r_prox = proximity exp(-d_min^2 / 2 sigma^2) for d_min <=
/// proximity_range (Eq. 4.16, 4.26): the reward part `leader` and `follower` share.
struct ProximityReward {
  double proximity = -100.0;     ///< gain (negative: a penalty)
  double proximity_sigma = 0.5;  ///< m
  double proximity_range = 1.5;  ///< m, r_prox = 0 beyond

  template <class Archive>
  void SerializeProximity(Archive* a) {
    a->Visit("proximity", &proximity, Range::Finite());
    a->Visit("proximity_sigma", &proximity_sigma, Range::Positive());
    a->Visit("proximity_range", &proximity_range, Range::NonNegative());
  }
};

/// Reward weights and thresholds of Eq. 4.9-4.17 (thesis values as defaults).
struct LeaderReward : ProximityReward {
  double park = 2000.0;              ///< r_s when parked: d <= tol, |v| < park_v, |w| < park_omega
  double near_goal = 2.0;            ///< r_s when d <= tol without the velocity condition
  double goal_tolerance = 0.1;       ///< m
  double park_v = 0.07;              ///< m/s
  double park_omega = 0.1;           ///< rad/s
  double collision = -1000.0;        ///< r_c on boundary or collision (Eq. 4.10), terminal
  double collision_distance = 0.10;  ///< m, collision when d_min <= this
  double progress = 40.0;            ///< r_p = progress (d_{t-1} - d_t) (Eq. 4.11)
  double distance = -1.0;            ///< r_d = distance d_t (Eq. 4.12)
  double velocity = -1.0;            ///< r_v = velocity v^2 exp(-0.5 d^2) (Eq. 4.13)
  double angular = -0.1;             ///< r_w = angular w^2 (Eq. 4.14)
  double effort = -0.1;              ///< r_e = effort (a_F,t-1^2 + a_T,t-1^2) (Eq. 4.15)
  double step = -0.5;                ///< r_step every step (Eq. 4.17)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("park", &park, Range::Finite());
    a->Visit("near_goal", &near_goal, Range::Finite());
    a->Visit("goal_tolerance", &goal_tolerance, Range::Positive());
    a->Visit("park_v", &park_v, Range::Positive());
    a->Visit("park_omega", &park_omega, Range::Positive());
    a->Visit("collision", &collision, Range::Finite());
    a->Visit("collision_distance", &collision_distance, Range::NonNegative());
    a->Visit("progress", &progress, Range::Finite());
    a->Visit("distance", &distance, Range::Finite());
    a->Visit("velocity", &velocity, Range::Finite());
    a->Visit("angular", &angular, Range::Finite());
    a->Visit("effort", &effort, Range::Finite());
    SerializeProximity(a);  // r_prox (Eq. 4.16)
    a->Visit("step", &step, Range::Finite());
  }
};

/// Where a leader drives: its world (one robot, the leader), its start distribution and the
/// per-episode obstacle jitter. The `leader` env's config, and the leader's part of `follower` and
/// `formation`.
struct LeaderScene {
  /// One robot, Table 4.7 obstacles, workspace +-10 m. The robot's pose is drawn at every reset.
  WorldConfig world = DefaultWorld();
  double start_radius = 9.0;             ///< m, bound - 1 m (Section 4.2.2)
  double start_min_goal_distance = 1.0;  ///< m
  double start_min_clearance = 0.5;      ///< m, starts with d_min below this are redrawn
  /// m, every obstacle's start centre is shifted by U(-jitter, jitter) on each axis per episode
  /// (SPEC §3; 0 keeps the layout fixed).
  double obstacle_jitter = 1.0;

  static WorldConfig DefaultWorld();

  /// The world's keys (a file lists them first).
  template <class Archive>
  void SerializeWorld(Archive* a) {
    a->VisitPart("world", &world);
    a->Rule("world.robots", world.robots.size() == 1, "exactly 1 robot (the leader)",
            static_cast<double>(world.robots.size()));
  }
  /// The start and jitter keys.
  template <class Archive>
  void SerializeStarts(Archive* a) {
    const double bound = world.workspace.half_extent.minCoeff();
    a->Visit(
        "start_radius", &start_radius,
        Range::Open(0.0, bound, "the smaller workspace.half_extent: starts are drawn in this disc",
                    "the smaller `half_extent`"));
    a->Visit("start_min_goal_distance", &start_min_goal_distance, Range::NonNegative());
    a->Rule("start_radius", start_radius > start_min_goal_distance, "> start_min_goal_distance",
            start_radius);
    a->Visit("start_min_clearance", &start_min_clearance, Range::NonNegative());
    a->Visit("obstacle_jitter", &obstacle_jitter,
             Range::Closed(0.0, bound, "the smaller workspace.half_extent",
                           "the smaller `half_extent`"));
  }
};

/// A training schedule of the leader's starts: over the first `episodes` training episodes the
/// start radius grows linearly from `start_radius` to the config's (SetTrainingEpisode; 0: off).
/// Not a `config` key: a scenario builds it from training.curriculum_episodes and
/// training.curriculum_start_radius, the keys `rlnav train --curriculum-*` set.
struct StartCurriculum {
  int episodes = 0;
  double start_radius =
      2.0;  ///< m, the radius of training episode 0, in (start_min_goal_distance, start_radius]
};

/// Configuration of `leader`: the scene, the step limit, the reward and the training schedule.
struct LeaderConfig : LeaderScene {
  int max_steps = 300;  ///< truncation (Table 4.6)
  LeaderReward reward;
  StartCurriculum curriculum;  ///< off by default; checked by the env (not a schema key)

  template <class Archive>
  void Serialize(Archive* a) {
    SerializeWorld(a);
    a->Visit("max_steps", &max_steps, IntRange::Between(1, kMaxEpisodeSteps));
    SerializeStarts(a);
    a->VisitPart("reward", &reward);
  }
};

/// Observation Eq. 3.6: [X, Y, v, w, cos(theta), sin(theta), z], z = encoder(edge matrix).
/// Reward terms: r_s, r_c, r_p, r_d, r_v, r_w, r_e, r_prox, r_step. Terminates when parked
/// (success), on collision or at the boundary.
class LeaderEnv final : public Env {
 public:
  /// `encoder` is shared by clones (it must be const-thread-safe); not null.
  LeaderEnv(const LeaderConfig& config, std::shared_ptr<const ObservationEncoder> encoder);
  ~LeaderEnv() override;

  /// Name "leader", one agent (robot 0, role leader), observation (6 + latent), action (2).
  const EnvSpec& spec() const override;
  const World* world() const override;  ///< never null
  /// The robot's last edge reading (what the encoder saw); `agent` must be 0.
  const EdgeReading* edges(int agent) const override;
  void SetNextStart(std::span<const Pose2> poses) override;  ///< one pose: the leader's
  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override;
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override;
  std::unique_ptr<Env> Clone() const override;

  /// Starts the next episode from `start` instead of a random pose.
  void SetNextStart(const Pose2& start);
  /// m, the radius of the start disc from the next reset on (a training curriculum; clones made
  /// before keep theirs). Throws std::invalid_argument unless start_min_goal_distance < radius.
  void SetStartRadius(double radius);
  /// From now on the resets follow config().curriculum for training episode `episode`.
  void SetTrainingEpisode(long episode) override;
  const LeaderConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
