// Classical controllers with the learned agents' interface (env Policy, normalised [a_F, a_T]):
// baselines for `rlnav eval` and scripted leaders for the follower env.
#pragma once

#include <memory>

#include "rlnav/env/gym.h"

namespace rlnav::agents {

/// Robot limits used to turn desired accelerations into normalised commands (SPEC §2:
/// F_max / m = 1 m/s^2, T_max / I_zz = 4 rad/s^2).
struct ActuatorLimits {
  double max_acceleration = 1.0;          ///< m/s^2 at a_F = 1
  double max_angular_acceleration = 4.0;  ///< rad/s^2 at a_T = 1
};

/// Go-to-goal unicycle controller for the navigation and leader observations
/// [X, Y, v, w, cos(theta), sin(theta), ...] with the goal at the origin. It drives forward or
/// backward, whichever faces the goal, with a speed that falls linearly with distance, tracks the
/// desired (v, w) with proportional acceleration commands, and parks (v = w = 0) inside
/// park_radius, so it ends with d <= 0.1 m, |v| < 0.07 m/s, |w| < 0.1 rad/s.
struct GoToGoalConfig {
  double max_speed = 0.6;          ///< m/s, cruise speed cap
  double speed_gain = 0.6;         ///< 1/s, desired speed = speed_gain * distance (capped)
  double heading_gain = 3.0;       ///< 1/s, desired w = heading_gain * heading error
  double max_turn_rate = 2.5;      ///< rad/s, |desired w| cap
  double velocity_gain = 3.0;      ///< 1/s, acceleration = velocity_gain * (v_d - v)
  double turn_gain = 6.0;          ///< 1/s, angular acceleration = turn_gain * (w_d - w)
  double approach_offset = 0.025;  ///< m, the speed profile is speed_gain * (d - this)
  double park_radius = 0.05;       ///< m, inside this the controller only brakes
  bool allow_reverse = true;       ///< drive backwards when the goal is behind
  ActuatorLimits limits{};
};

class GoToGoalController final : public Policy {
 public:
  explicit GoToGoalController(const GoToGoalConfig& config = {});
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;
  /// Shared by the APF and follower controllers: the normalised [a_F, a_T] that drive the
  /// robot's (v, w) towards (speed, heading_gain * heading_error), speed in m/s (signed forward),
  /// heading_error in rad, v in m/s, w in rad/s.
  static void Track(const GoToGoalConfig& config, double heading_error, double speed, double v,
                    double w, Eigen::Ref<Eigen::VectorXd> action);

 private:
  GoToGoalConfig config_;
};

/// Artificial potential field: attraction to the goal plus repulsion from every obstacle
/// boundary within influence_distance, read from PolicyInput.edges (robot-frame vectors to the
/// nearest boundary points, SPEC §4). The summed force gives the desired heading; speed as
/// GoToGoal. Without edges it reduces to go-to-goal.
struct ApfConfig {
  double attraction = 1.0;  ///< attractive gain, force = attraction * unit(goal) * min(d, 1)
  double repulsion = 0.6;   ///< repulsive gain (m^2 units: k (1/d - 1/d0) / d^2)
  double influence_distance = 1.5;  ///< m, d0: obstacles farther than this are ignored
  double robot_radius = 0.10;       ///< m, subtracted from the edge distance (clearance)
  GoToGoalConfig motion{};          ///< speed and tracking gains
};

class ApfController final : public Policy {
 public:
  explicit ApfController(const ApfConfig& config = {});
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;

 private:
  ApfConfig config_;
};

/// Slot-tracking follower from the follower observation (Eq. 4.18): [x_g, y_g, v_F, w_F,
/// sin(theta_rel), cos(theta_rel), X_L, Y_L, v_L, w_L, ...]. Kanayama-style tracking of the slot
/// (feed-forward of the leader's v and w, feedback on the local error) while close; goes to the
/// slot like GoToGoal when far.
struct FollowerControllerConfig {
  double along_gain = 0.8;            ///< 1/s, v_d = v_L cos(theta_rel) + along_gain x_g
  double lateral_gain = 4.0;          ///< 1/m^2, w_d += v_L lateral_gain y_g
  double orientation_gain = 2.0;      ///< 1/s, w_d += orientation_gain sin(theta_rel)
  double far_distance = 0.3;          ///< m, beyond this the controller steers at the slot
  double parked_leader_speed = 0.05;  ///< m/s, below this the leader counts as parked
  double park_radius = 0.02;          ///< m, with a parked leader: stop inside this of the slot
  GoToGoalConfig motion{};            ///< speed caps and tracking gains
};

class FollowerController final : public Policy {
 public:
  explicit FollowerController(const FollowerControllerConfig& config = {});
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;

 private:
  FollowerControllerConfig config_;
};

/// A start schedule around another policy: zero action ([0, 0]) for the first `hold_steps` control
/// steps of every episode, then `inner`. A leader at rest stays at rest while its followers close
/// in on their slots (the triangle's thesis spawn starts them 4.5 m behind). `inner` is reset at
/// every episode start and only sees the steps it acts on.
class HoldPolicy final : public Policy {
 public:
  /// Throws std::invalid_argument if `inner` is null or hold_steps < 0.
  HoldPolicy(std::unique_ptr<Policy> inner, int hold_steps);
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;
  void Reset() override;

 private:
  std::unique_ptr<Policy> inner_;
  int hold_steps_;
  int step_ = 0;
};

}  // namespace rlnav::agents
