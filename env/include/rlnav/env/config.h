// Configuration of the physical layer: plain aggregates with SPEC defaults, copied into a World.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rlnav {

/// A planar pose in the world frame: position in metres, heading in radians from +x, CCW.
struct Pose2 {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double theta = 0.0;  ///< rad, wrapped to (-pi, pi] when read back from a World
};

/// Time stepping (SPEC §1).
struct PhysicsConfig {
  double control_dt = 0.1;  ///< s, one control step (10 Hz, Table 4.2)
  int substeps = 10;        ///< Bullet steps per control step; substep = control_dt / substeps
  /// Moving obstacles' Bullet bodies follow their motion law at every substep (kinematic bodies,
  /// about 0.9 us per moving obstacle per control step) instead of once per control step (at the
  /// step's midpoint). Only contact response sees the difference: the sensor, d_min and every
  /// obstacle state reported always use the exact closed-form position.
  bool obstacle_substep_sync = false;
};

/// The square workspace centred on the origin (SPEC §1, Table 4.2).
struct WorkspaceConfig {
  Eigen::Vector2d half_extent{10.0, 10.0};  ///< m, terminal bounds at |x| >= hx, |y| >= hy
};

/// A robot's body and motors (SPEC §2, Table 4.2): what a robot is, apart from its name and where
/// it starts. A follower env's config holds its followers as bodies, since the env names and
/// places them.
struct RobotBody {
  double mass = 1.0;         ///< kg
  double inertia = 0.005;    ///< kg m^2, I_zz
  double radius = 0.10;      ///< m, collision disc
  double force_max = 1.0;    ///< N, force at a_F = 1
  double torque_max = 0.02;  ///< N m, torque at a_T = 1
  double v_max = 0.0;        ///< m/s, |v| limit after every substep; 0 disables
  double omega_max = 0.0;    ///< rad/s, |omega| limit after every substep; 0 disables
  double v0 = 0.0;           ///< m/s, initial signed speed along the heading
  double omega0 = 0.0;       ///< rad/s, initial yaw rate
};

/// One unicycle robot of a world: a named body at its start pose.
struct RobotConfig : RobotBody {
  std::string name = "robot";  ///< unique within a world
  Pose2 pose;                  ///< start pose; v = omega = 0 at start unless v0, omega0 are set
};

/// The robot of every env (SPEC §2; `navigation` too since the Dec 24, 2026 amendment): the
/// Table 4.2 body with motor saturation v_max = 2.0 m/s (the thesis leader's peak speed,
/// Fig. 5.10) and omega_max = 4.0 rad/s, clamped after every substep. A bare RobotConfig (as
/// WORLD.yaml and the fidelity study use) has no limits.
RobotConfig SpeedLimitedRobot(const std::string& name);

/// Obstacle outline (SPEC §3).
enum class ObstacleShape { kCircle, kBox };

/// Obstacle motion law, evaluated in closed form at every substep (SPEC §3).
enum class ObstacleMotion {
  kStatic,     ///< never moves
  kLinear,     ///< c(t) = c0 + v t (Table 4.7)
  kBounce,     ///< constant velocity, reflected so the shape stays inside the workspace bounds
  kWaypoints,  ///< closed patrol c0 -> w1 -> ... -> wn -> c0 at constant speed
};

/// One obstacle (SPEC §3).
struct ObstacleConfig {
  ObstacleShape shape = ObstacleShape::kCircle;
  Eigen::Vector2d center{0.0, 0.0};  ///< m, position at t = 0
  double radius = 0.5;               ///< m, circles only
  Eigen::Vector2d size{1.0, 1.0};    ///< m, box width (local x) and height (local y)
  double yaw = 0.0;                  ///< rad, box orientation (constant)
  ObstacleMotion motion = ObstacleMotion::kStatic;
  Eigen::Vector2d velocity{0.0, 0.0};      ///< m/s, linear and bounce
  std::vector<Eigen::Vector2d> waypoints;  ///< m, waypoints motion (after the start centre)
  double speed = 0.0;                      ///< m/s, waypoints motion
};

/// Edge-distance sensor (SPEC §4).
struct SensorConfig {
  int max_rows = 10;                                       ///< N_max rows of the encoder input
  double pad_distance = 10.0;                              ///< m, d of padding rows [0, 0, pad]
  double range = std::numeric_limits<double>::infinity();  ///< m, farther obstacles are absent
  bool robots_as_obstacles = false;  ///< other robots' discs appear as obstacle rows
};

/// The most robots a world may hold: the largest formation's leader and its 16 followers
/// (kMaxFormationFollowers, rlnav/env/schema.h). Every robot is a Bullet body and, with
/// `robots_as_obstacles`, an obstacle row of every other robot's reading (O(n^2) per step).
inline constexpr int kMaxWorldRobots = 17;

/// The most obstacles a world may hold. The edge sensor measures every obstacle with FCL at every
/// step and sorts them, so a step costs O(n log n) in the obstacle count; 100 keeps a step of the
/// densest world below a millisecond while leaving room for ten times the thesis's densest layout.
inline constexpr int kMaxWorldObstacles = 100;

/// The most waypoints one obstacle's patrol may have: its position is found by walking the
/// polygon at every evaluation (O(n), up to twice per substep), and 100 corners are far more
/// than a patrol route needs.
inline constexpr int kMaxObstacleWaypoints = 100;

/// Everything a World is built from.
struct WorldConfig {
  PhysicsConfig physics;
  WorkspaceConfig workspace;
  SensorConfig sensor;
  std::vector<RobotConfig> robots;
  std::vector<ObstacleConfig> obstacles;
};

/// Throws std::invalid_argument naming the offending field (e.g. "robots[1].mass: expected 1e-06
/// <= value <= 1e+06 (kg), got -1") if `config` is not physically meaningful: every parameter
/// within the bounds of docs/world_yaml.md (wide enough for any real mobile robot, narrow enough
/// that no valid world reaches a non-finite state), at most kMaxWorldRobots robots,
/// kMaxWorldObstacles obstacles and kMaxObstacleWaypoints waypoints per obstacle.
void Validate(const WorldConfig& config);

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace rlnav
