// `navigation`: the obstacle-free 5 x 5 m benchmark of the thesis's Section 4.3 (Eq. 3.5, 4.1-4.7).
#pragma once

#include <memory>
#include <optional>
#include <random>
#include <span>

#include "rlnav/env/gym.h"
#include "rlnav/env/schema.h"
#include "rlnav/env/world.h"

namespace rlnav {

/// Reward weights of Eq. 4.1-4.6 (thesis values as defaults).
struct NavigationReward {
  double success = 500.0;       ///< r_s when d <= goal_tolerance (Eq. 4.1)
  double goal_tolerance = 0.1;  ///< m
  double boundary = -100.0;     ///< r_c when |x| or |y| >= the bound (Eq. 4.2)
  double progress = 20.0;       ///< r_p = progress (d_{t-1} - d_t) (Eq. 4.3)
  double distance = -0.1;       ///< r_d = distance d_t (Eq. 4.4)
  double velocity = -1.0;       ///< r_v = velocity v^2 exp(-0.5 d^2) (Eq. 4.5)
  double angular = -0.1;        ///< r_w = angular w^2 (Eq. 4.6)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("success", &success, Range::Finite());
    a->Visit("goal_tolerance", &goal_tolerance, Range::Positive());
    a->Visit("boundary", &boundary, Range::Finite());
    a->Visit("progress", &progress, Range::Finite());
    a->Visit("distance", &distance, Range::Finite());
    a->Visit("velocity", &velocity, Range::Finite());
    a->Visit("angular", &angular, Range::Finite());
  }
};

/// Configuration of `navigation`.
struct NavigationConfig {
  /// One robot, no obstacles, workspace +-2.5 m (Section 4.3.2). The robot's pose is drawn at
  /// every reset.
  WorldConfig world = DefaultWorld();
  int max_steps = 300;                   ///< truncation (T_max, Table 4.4)
  double start_radius = 2.0;             ///< m, starts uniform in this disc (bound - 0.5 m)
  double start_min_goal_distance = 1.0;  ///< m, starts closer to the goal are redrawn
  NavigationReward reward;

  static WorldConfig DefaultWorld();

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitPart("world", &world);
    a->Rule("world.robots", world.robots.size() == 1, "exactly 1 robot",
            static_cast<double>(world.robots.size()));
    a->Visit("max_steps", &max_steps, IntRange::Between(1, kMaxEpisodeSteps));
    a->Visit("start_radius", &start_radius,
             Range::Open(0.0, world.workspace.half_extent.minCoeff(),
                         "the smaller workspace.half_extent: starts are drawn in this disc",
                         "the smaller `half_extent`"));
    a->Visit("start_min_goal_distance", &start_min_goal_distance, Range::NonNegative());
    a->Rule("start_radius", start_radius > start_min_goal_distance, "> start_min_goal_distance",
            start_radius);
    a->VisitPart("reward", &reward);
  }
};

/// Observation Eq. 3.5: [X, Y, v, w, cos(theta), sin(theta)]; action [a_F, a_T] in [-1, 1]^2.
/// Reward terms: r_s, r_c, r_p, r_d, r_v, r_w. Terminates on success (d <= 0.1) or boundary.
class NavigationEnv final : public Env {
 public:
  explicit NavigationEnv(const NavigationConfig& config = {});
  ~NavigationEnv() override;

  /// Name "navigation", one agent (robot 0, role robot), observation (6), action (2).
  const EnvSpec& spec() const override;
  /// The physics world (read-only: rendering and records); never null.
  const World* world() const override;
  void SetNextStart(std::span<const Pose2> poses) override;  ///< one pose: the robot's
  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override;
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override;
  std::unique_ptr<Env> Clone() const override;

  /// Starts the next episode from `start` instead of a random pose (evaluation on fixed starts).
  void SetNextStart(const Pose2& start);
  const NavigationConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
