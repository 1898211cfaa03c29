// Classical controllers with the learned agents' interface (env Policy, normalised [a_F, a_T]):
// baselines for `rlnav eval` and scripted leaders for the follower env.
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "rlnav/agents/configs.h"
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

/// The dynamic window approach (Fox, Burgard and Thrun, "The dynamic window approach to collision
/// avoidance", IEEE Robotics & Automation Magazine 4(1), 1997) for the unicycle, from the
/// navigation and leader observations [X, Y, v, w, cos(theta), sin(theta), ...] (goal at the
/// origin). Every control step it samples the velocities (v, w) reachable within one step under
/// the actuator limits (the window: v +- a_max dt, w +- alpha_max dt, inside |v| <= max_speed
/// and |w| <= max_turn_rate), rolls each out as a constant arc over `horizon`, and drops the arcs
/// that come within `safety_margin` of an obstacle (within its current clearance, if that is
/// smaller: a robot inside the margin may leave) or close in faster than they could stop (|v| <=
/// sqrt(2 a_max clearance)). Of the rest it takes the best of
///   heading_weight * (1 - |bearing of the goal from the arc's end pose| / pi)
///   + clearance_weight * min(clearance, clearance_cap) / clearance_cap
///   + speed_weight * v / max_speed,
/// and commands the accelerations that reach it in one step. It senses what APF senses: the
/// edge rows (PolicyInput.edges, the robot-frame nearest boundary points of SPEC §4), taken as
/// points that stay where they are over the horizon; without edges it is obstacle-free DWA.
/// Inside `handoff_radius` of the goal with no obstacle nearer than the goal, it parks as
/// GoToGoal does (DWA's sampled velocities do not stop within 0.1 m and 0.07 m/s).
struct DwaConfig {
  double max_speed = 2.0;          ///< m/s, |v| limit (SPEC §2's v_max)
  double max_reverse_speed = 0.0;  ///< m/s, the most it backs up (0: forward only, as Fox et al.)
  double max_turn_rate = 4.0;      ///< rad/s, |w| limit (SPEC §2's omega_max)
  double control_dt = 0.1;         ///< s, the env's control step (PhysicsConfig::control_dt)
  double horizon = 1.5;            ///< s, how far each arc is rolled out
  double rollout_dt = 0.1;         ///< s, the arc's sample spacing
  int speed_samples = 7;           ///< v samples across the window (>= 2)
  int turn_samples = 15;           ///< w samples across the window (>= 2)
  double robot_radius = 0.10;      ///< m, subtracted from the distance to a boundary point
  double safety_margin = 0.05;     ///< m, an arc whose clearance falls below this is refused
  double heading_weight = 0.8;
  double clearance_weight = 0.2;
  double clearance_cap = 1.0;  ///< m, clearance beyond this scores no more
  double speed_weight = 0.1;
  double handoff_radius = 0.5;  ///< m, inside this (and clear) GoToGoal parks the robot
  /// m/s^2: the arcs are no faster than sqrt(2 * this * d_goal), so that the robot can stop at
  /// the goal with this deceleration (below a_max, leaving the parking controller room).
  double approach_deceleration = 0.5;
  ActuatorLimits limits{};
  GoToGoalConfig parking{};  ///< the final approach
};

class DwaController final : public Policy {
 public:
  /// Throws std::invalid_argument naming a setting out of range (non-positive speeds, periods,
  /// sample counts below 2, negative weights or margins).
  explicit DwaController(const DwaConfig& config = {});
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;
  /// The velocities of the last Act's chosen arc (m/s, rad/s), and how many arcs it kept of
  /// speed_samples * turn_samples (0: none was safe, so it braked; -1: it parked as GoToGoal):
  /// for tests and diagnostics.
  double chosen_speed() const { return chosen_v_; }
  double chosen_turn_rate() const { return chosen_w_; }
  int admissible_arcs() const { return admissible_; }

 private:
  DwaConfig config_;
  double chosen_v_ = 0.0;
  double chosen_w_ = 0.0;
  int admissible_ = 0;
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

/// What ContactShield needs of the follower it protects (ShieldFollower reads it from an env).
struct ShieldedFollower {
  Eigen::Vector2d slot{-1.0, 0.0};  ///< m, the slot offset in the leader frame
  double contact_distance = 0.2;    ///< m, leader radius + follower radius
  double obstacle_distance = 0.1;   ///< m, d_min at which the follower collides (SPEC §5)
  double radius = 0.1;              ///< m, its own radius (against the other followers)
  double relative_bound = 5.0;      ///< m, the follower reward's relative bound (0: none)
  double control_period = 0.1;      ///< s, one env step
  double v_max = 2.0;               ///< m/s, the follower's speed limit (0: none)
  double omega_max = 4.0;           ///< rad/s, its turn-rate limit (0: none)
  ActuatorLimits limits{};          ///< its F_max / m and T_max / I_zz
};

/// What the shields of one formation's followers share (ContactShield::JoinBoard): the path each
/// follower will take over the horizon, as the positions in its leader's frame at each rollout
/// instant, so that each shield keeps off the other followers too (margin beyond the sum of the
/// radii). A follower acting later in a step reads this step's paths of those before it, one
/// acting earlier the previous step's (shifted by one control period).
class ShieldBoard {
 public:
  /// Room for `followers` (>= 1) paths; throws std::invalid_argument otherwise.
  explicit ShieldBoard(int followers);

 private:
  friend class ContactShield;
  struct Path {
    long step = -1;  // the shield's step that wrote it; -1: none this episode
    double radius = 0.1;
    std::vector<Eigen::Vector2d> points;  // rollout instants 1..K, leader frame
  };
  std::vector<Path> paths_;
};

/// A safety layer around a follower policy (the Eq. 4.18 observation): keeps the follower off its
/// leader, which does not see it, and (avoid_obstacles) off the obstacles. Every step it predicts
/// `horizon` seconds ahead: the leader keeping its current (v_L, w_L), each obstacle of the edge
/// reading standing still as the half-plane beyond its nearest boundary point, and the follower
/// holding the inner policy's action, as a unicycle with its actuator and speed limits. If at a
/// rollout step the follower comes within contact_distance + margin of the leader or within
/// obstacle_distance + obstacle_margin of an obstacle plane, or its slot error within
/// bound_margin of the relative bound, the action is replaced by the
/// candidate nearest to it (in action space) whose prediction stays clear, or, if none does, by
/// the one with the largest worst slack. Candidates: a_F in {-1, -0.5, 0, 0.5, 1} x a_T in
/// {-1, 0, 1}, and braking to rest with each a_T. The observation's slot error is the previous
/// step's (SPEC §5), so the leader's position is found one control period back and moved on with
/// the previous observation's speeds and the action this layer returned then. A deployment aid
/// (`follower_shield` in a scenario, for `rlnav run` and `rlnav eval`): it reads the observation
/// and the edge reading, nothing else of the env.
/// Its settings are a ContactShieldConfig (rlnav/agents/configs.h).
class ContactShield final : public Policy {
 public:
  /// Throws std::invalid_argument naming the field if a value is out of range (margin >= 0,
  /// 0 < rollout_dt <= horizon <= 10 s, range > 0, contact_distance > 0, control_period > 0,
  /// limits > 0, speed limits >= 0). A null `inner` makes a filter-only shield (Filter, for a
  /// policy that acts elsewhere, e.g. in Python).
  ContactShield(std::unique_ptr<Policy> inner, const ContactShieldConfig& config,
                const ShieldedFollower& follower);
  /// The inner policy's action, then Filter. Throws std::logic_error for a filter-only shield.
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override;
  /// Replaces `action` (the policy's, for `input`) if it is unsafe; once per control step, in
  /// step order (the shield keeps the previous step's speeds and action).
  void Filter(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action);
  void Reset() override;
  /// Steps whose action this layer replaced, since construction.
  long interventions() const { return interventions_; }
  /// Shares this follower's path on `board` as entry `index` and keeps off the other entries'
  /// followers. Throws std::invalid_argument if board is null or index out of its range.
  void JoinBoard(std::shared_ptr<ShieldBoard> board, int index);

 private:
  struct Motion;  // the follower and the leader, in the follower's frame at the current step
  enum class Checks { kNone, kAll, kStatic };  // kStatic: the obstacles and the bound only
  static constexpr double kNever = std::numeric_limits<double>::infinity();
  // Moves `m` on by `duration`: the follower holds [a_F, a_T] and brakes to rest from
  // `brake_after` seconds on (0: at once; kNever: never), the leader keeps its v and w. Returns
  // the smallest slack after each rollout step (the start is not counted, so that a follower
  // already inside a margin may move off): the leader's distance less contact + margin, the
  // other followers' (the board) likewise, each obstacle plane's clearance less
  // obstacle_distance + obstacle_margin, the bound less bound_margin less the slot error's
  // larger component; negative = unsafe. With `record`, the follower's position in the leader
  // frame after each rollout step is written there (what the board shares).
  double Advance(Motion* m, double a_force, double a_torque, double brake_after, double duration,
                 Checks checks, std::vector<Eigen::Vector2d>* record) const;
  // The worst slack of a candidate: held over the horizon (kAll), and applied for one control
  // period then braked to rest (kStatic).
  double Slack(const Motion& now, double a_force, double a_torque, bool brake) const;

  std::unique_ptr<Policy> inner_;
  ContactShieldConfig config_;
  ShieldedFollower follower_;
  bool has_previous_ = false;
  Eigen::Matrix<double, 6, 1> previous_;  // v_F, w_F, v_L, w_L, sin, cos of the previous step
  Eigen::Vector2d previous_action_{0.0, 0.0};
  long interventions_ = 0;
  bool leader_in_range_ = false;
  std::vector<Eigen::Vector3d> planes_;  // this step's obstacles: [n_x, n_y, d], n . p <= d
  std::shared_ptr<ShieldBoard> board_;   // null: not sharing
  int board_index_ = -1;
  long step_ = 0;  // steps since Reset
};

/// What a ContactShield needs of agent `agent` of `env`: its slot and leader from env.spec(), the
/// radii, the follower's actuators and speed limits from env.world(); obstacle_distance and
/// relative_bound keep their defaults (the env does not expose its reward). Throws
/// std::invalid_argument if the agent's robot is not a follower or the env has no world.
ShieldedFollower FollowerModel(const EnvBase& env, int agent);

/// `inner` inside a ContactShield with FollowerModel(env, agent).
std::unique_ptr<ContactShield> ShieldFollower(std::unique_ptr<Policy> inner, const EnvBase& env,
                                              int agent, const ContactShieldConfig& config);

}  // namespace rlnav::agents
