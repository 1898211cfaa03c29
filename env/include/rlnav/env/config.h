// Configuration of the physical layer: plain aggregates with SPEC defaults, copied into a World.
// Each names its fields, their YAML keys and valid ranges in `Serialize` (the schema,
// rlnav/env/schema.h): WORLD.yaml is read, written and checked from it (docs/world_yaml.md).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/lidar.h"
#include "rlnav/env/range.h"

namespace rlnav {

// The bounds of docs/world_yaml.md. Wide enough for any real mobile robot, they keep every valid
// world finite: the largest accelerations they allow, kMaxForce / kMinMass = 1e12 m/s^2 and
// kMaxTorque / kMinInertia = 1e18 rad/s^2, over the longest run (10^5 control steps of 1 s in an
// env, ~2e8 from rollout's largest ACTIONS.csv) give speeds below 1e27 and squares (the rewards')
// below 1e54 (issue 29: inertia 1e-300 gave a yaw rate whose square was inf, reward -inf).
namespace world_limits {
// s: a control step longer than 1 s cannot be steered (a robot at its 2 m/s limit crosses the
// thesis's 5 m workspace in 2.5 s); one shorter than 0.1 ms (10 kHz, ten times a fast motor loop)
// is no control step, and keeps the Bullet step, and the 1 / h of its contact solver, finite.
inline constexpr double kMinControlDt = 1e-4;
inline constexpr double kMaxControlDt = 1.0;
// 1000 substeps is a 0.1 ms Bullet step at 10 Hz, a hundred times finer than the thesis's, and
// keeps a step near 1 ms instead of hanging.
inline constexpr int kMaxSubsteps = 1000;
// m: a workspace of +-1000 km is the fidelity harness's open field (eval/src/fidelity.cpp); a
// larger one is a typo, not a world (the thesis's is +-10 m).
inline constexpr double kMaxHalfExtent = 1e6;
// A scenario holds at most 100 obstacles, so further encoder rows could only be padding.
inline constexpr int kMaxSensorRows = 100;
// m: a position (start pose, obstacle centre, waypoint) or the sensor's padding distance within
// ten times the largest workspace, as records hold lengths (1e300 made distances inf).
inline constexpr double kMaxPosition = 1e7;
inline constexpr double kMinMass = 1e-6;      // kg: a 1 mg microrobot
inline constexpr double kMaxMass = 1e6;       // kg: a 1000 t haul truck
inline constexpr double kMinInertia = 1e-12;  // kg m^2: 1 mg at a 1 mm radius of gyration
inline constexpr double kMaxInertia = 1e9;    // kg m^2: 1000 t at a 30 m radius of gyration
inline constexpr double kMinRadius = 1e-3;    // m: a 2 mm microrobot's disc
inline constexpr double kMaxRadius = 10.0;    // m: a 20 m disc is a building, not a mobile robot
inline constexpr double kMaxForce = 1e6;      // N: above the traction of the largest haul trucks
inline constexpr double kMaxTorque = 1e6;     // N m: as kMaxForce at a 1 m lever
// m/s and rad/s: a speed limit, initial speed or obstacle speed up to three times the speed of
// sound, a turn rate up to 160 turns a second; records hold up to 1e6.
inline constexpr double kMaxSpeed = 1e3;
inline constexpr double kMaxTurnRate = 1e3;
// m: an obstacle's radius or side, from a 1 mm post to a wall across the largest workspace ten
// times over (records hold lengths up to 1e7).
inline constexpr double kMinObstacleSize = 1e-3;
inline constexpr double kMaxObstacleSize = 1e7;
// rad: a box's yaw as records hold it (they do not wrap it).
inline constexpr double kMaxYaw = 1e6;

/// A position coordinate: |value| <= kMaxPosition.
inline Range Position() {
  return Range::Closed(-kMaxPosition, kMaxPosition, "m");
}
}  // namespace world_limits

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

  template <class Archive>
  void Serialize(Archive* a) {
    using namespace world_limits;
    a->Visit("control_dt", &control_dt, Range::Closed(kMinControlDt, kMaxControlDt, "s"));
    a->Visit("substeps", &substeps, IntRange::Between(1, kMaxSubsteps));
    a->Visit("obstacle_substep_sync", &obstacle_substep_sync);
  }
};

/// The square workspace centred on the origin (SPEC §1, Table 4.2).
struct WorkspaceConfig {
  Eigen::Vector2d half_extent{10.0, 10.0};  ///< m, terminal bounds at |x| >= hx, |y| >= hy

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("half_extent", &half_extent,
             Range{0.0, world_limits::kMaxHalfExtent, true, false, true, "m", {}});
  }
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

  template <class Archive>
  void Serialize(Archive* a) {
    using namespace world_limits;
    a->Visit("mass", &mass, Range::Closed(kMinMass, kMaxMass, "kg"));
    a->Visit("inertia", &inertia, Range::Closed(kMinInertia, kMaxInertia, "kg m^2"));
    a->Visit("radius", &radius, Range::Closed(kMinRadius, kMaxRadius, "m"));
    a->Visit("force_max", &force_max, Range::Closed(0.0, kMaxForce, "N"));
    a->Visit("torque_max", &torque_max, Range::Closed(0.0, kMaxTorque, "N m"));
    a->Visit("v_max", &v_max, Range::Closed(0.0, kMaxSpeed, "m/s; 0: no limit"));
    a->Visit("omega_max", &omega_max, Range::Closed(0.0, kMaxTurnRate, "rad/s; 0: no limit"));
    a->Visit("v0", &v0, Range::Closed(-kMaxSpeed, kMaxSpeed, "m/s"));
    a->Visit("omega0", &omega0, Range::Closed(-kMaxTurnRate, kMaxTurnRate, "rad/s"));
  }
};

/// One unicycle robot of a world: a named body at its start pose.
struct RobotConfig : RobotBody {
  std::string name = "robot";  ///< unique within a world
  Pose2 pose;                  ///< start pose; v = omega = 0 at start unless v0, omega0 are set
  /// The robot's range sensor (rlnav/env/lidar.h, docs/sensors.md), if it carries one: what
  /// `rlnav rollout --sensor` writes as lidar_0 ... Not yet part of an env's observation.
  std::optional<LidarConfig> lidar;

  /// `named_and_placed`: a world's robot, whose name and pose a file must set; false: a follower
  /// body read as a robot (the env names and places it; VisitBody).
  template <class Archive>
  void Serialize(Archive* a, bool named_and_placed = true) {
    a->VisitName("name", &name);
    a->Require("name", named_and_placed);
    a->Visit("pose", &pose, world_limits::Position());
    a->Require("pose", named_and_placed);
    RobotBody::Serialize(a);
    a->VisitOptionalPart("lidar", &lidar);
  }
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

/// The spellings of the shapes and motions in files.
inline constexpr std::array<Choice<ObstacleShape>, 2> kObstacleShapes = {
    {{ObstacleShape::kCircle, "circle"}, {ObstacleShape::kBox, "box"}}};
inline constexpr std::array<Choice<ObstacleMotion>, 4> kObstacleMotions = {
    {{ObstacleMotion::kStatic, "static"},
     {ObstacleMotion::kLinear, "linear"},
     {ObstacleMotion::kBounce, "bounce"},
     {ObstacleMotion::kWaypoints, "waypoints"}}};

/// The most waypoints one obstacle's patrol may have: its position is found by walking the
/// polygon at every evaluation (O(n), up to twice per substep), and 100 corners are far more
/// than a patrol route needs.
inline constexpr int kMaxObstacleWaypoints = 100;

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

  /// The keys of the other shape and motions do not apply (a `radius` on a box is an error, not
  /// ignored), and are neither written nor checked.
  template <class Archive>
  void Serialize(Archive* a) {
    using namespace world_limits;
    a->VisitChoice("shape", &shape, kObstacleShapes);
    a->Visit("center", &center, Position());
    a->Require("center", true);
    const bool circle = shape == ObstacleShape::kCircle;
    if (a->Applies("radius", circle,
                   "key does not apply to shape 'box' (a box has a size [w, h] and a yaw)")) {
      a->Visit("radius", &radius, Range::Closed(kMinObstacleSize, kMaxObstacleSize, "m"));
    }
    constexpr std::string_view kNotOnCircles =
        "key does not apply to shape 'circle' (a circle has a radius)";
    if (a->Applies("size", !circle, kNotOnCircles)) {
      a->Visit("size", &size, Range::Closed(kMinObstacleSize, kMaxObstacleSize, "m"));
    }
    if (a->Applies("yaw", !circle, kNotOnCircles)) {
      a->Visit("yaw", &yaw, Range::Closed(-kMaxYaw, kMaxYaw, "rad"));
    }
    a->VisitChoice("motion", &motion, kObstacleMotions);
    const bool constant_velocity =
        motion == ObstacleMotion::kLinear || motion == ObstacleMotion::kBounce;
    const bool patrol = motion == ObstacleMotion::kWaypoints;
    const std::string not_this_motion = "key does not apply to motion '" +
                                        std::string(ChoiceName(kObstacleMotions, motion)) + "'" +
                                        (constant_velocity ? " (it moves with a constant velocity)"
                                         : patrol          ? " (it moves at a constant speed)"
                                                           : "");
    if (a->Applies("velocity", constant_velocity, not_this_motion)) {
      a->Visit("velocity", &velocity, Range::Closed(-kMaxSpeed, kMaxSpeed, "m/s"));
    }
    if (a->Applies("waypoints", patrol, not_this_motion)) {
      a->Visit("waypoints", &waypoints, Position());
      a->Rule("waypoints", !waypoints.empty(), "at least one waypoint for motion 'waypoints'",
              std::string_view("none"));
      a->Rule("waypoints", waypoints.size() <= static_cast<std::size_t>(kMaxObstacleWaypoints),
              "at most " + std::to_string(kMaxObstacleWaypoints) + " waypoints",
              static_cast<double>(waypoints.size()));
    }
    if (a->Applies("speed", patrol, not_this_motion)) {
      a->Visit("speed", &speed, Range::Closed(0.0, kMaxSpeed, "m/s"));
      a->Rule("speed", speed > 0.0, "a value > 0 for motion 'waypoints'", speed);
    }
  }
};

/// Edge-distance sensor (SPEC §4).
struct SensorConfig {
  int max_rows = 10;                                       ///< N_max rows of the encoder input
  double pad_distance = 10.0;                              ///< m, d of padding rows [0, 0, pad]
  double range = std::numeric_limits<double>::infinity();  ///< m, farther obstacles are absent
  bool robots_as_obstacles = false;  ///< other robots' discs appear as obstacle rows

  template <class Archive>
  void Serialize(Archive* a) {
    using namespace world_limits;
    a->Visit("max_rows", &max_rows, IntRange::Between(1, kMaxSensorRows));
    a->Visit("pad_distance", &pad_distance, Position());
    // (0, inf]: .inf is no range limit.
    a->Visit("range", &range, Range{0.0, Range::kInf, true, false, false, {}, {}});
    a->Visit("robots_as_obstacles", &robots_as_obstacles);
  }
};

/// The most robots a world may hold: the largest formation's leader and its 16 followers
/// (kMaxFormationFollowers, rlnav/env/schema.h). Every robot is a Bullet body and, with
/// `robots_as_obstacles`, an obstacle row of every other robot's reading (O(n^2) per step).
inline constexpr int kMaxWorldRobots = 17;

/// The length limits of a list of parts (VisitList, rlnav/env/schema.h).
struct ListLimits {
  int min = 0;
  int max = 0;
  std::string_view item;   ///< "robot", for "at least one robot"
  std::string_view items;  ///< "robots", for "at most 17 robots"
  bool flow = false;       ///< each item written on one line
};

/// The half extents of the axis-aligned box around an obstacle's shape.
Eigen::Vector2d BoundingHalfExtent(const ObstacleConfig& obstacle);

/// `name` quoted for a message (QuoteExcerpt, rlnav/io/text.h).
std::string QuotedName(const std::string& name);

/// The most obstacles a world may hold. The edge sensor measures every obstacle with FCL at every
/// step and sorts them, so a step costs O(n log n) in the obstacle count; 100 keeps a step of the
/// densest world below a millisecond while leaving room for ten times the thesis's densest layout.
inline constexpr int kMaxWorldObstacles = 100;

/// Everything a World is built from.
struct WorldConfig {
  PhysicsConfig physics;
  WorkspaceConfig workspace;
  SensorConfig sensor;
  std::vector<RobotConfig> robots;
  std::vector<ObstacleConfig> obstacles;

  /// A file's `robots` and `obstacles` replace the lists whole; `physics`, `workspace` and
  /// `sensor` merge key by key. Obstacles are written one per line (flow maps).
  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitPart("physics", &physics);
    a->VisitPart("workspace", &workspace);
    a->VisitPart("sensor", &sensor);
    a->VisitList("robots", &robots, ListLimits{1, kMaxWorldRobots, "robot", "robots", false});
    // Names compared pairwise only within the count limit (a file may list thousands before the
    // check refuses it).
    for (std::size_t i = 0; i < robots.size() && robots.size() <= kMaxWorldRobots; ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (robots[j].name != robots[i].name) continue;
        a->Rule("robots[" + std::to_string(i) + "].name", false, "a unique name",
                "duplicate " + QuotedName(robots[i].name));
        break;
      }
    }
    a->VisitList("obstacles", &obstacles,
                 ListLimits{0, kMaxWorldObstacles, "obstacle", "obstacles", true});
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const ObstacleConfig& o = obstacles[i];
      if (o.motion != ObstacleMotion::kBounce) continue;
      // The shape's box must fit and start inside the bounds, otherwise the reflection is
      // undefined.
      const Eigen::Vector2d extent = BoundingHalfExtent(o);
      const std::string center = "obstacles[" + std::to_string(i) + "].center";
      a->Rule(center + "[0]", std::abs(o.center.x()) <= workspace.half_extent.x() - extent.x(),
              "|x| <= half_extent - shape extent for motion 'bounce'", o.center.x());
      a->Rule(center + "[1]", std::abs(o.center.y()) <= workspace.half_extent.y() - extent.y(),
              "|y| <= half_extent - shape extent for motion 'bounce'", o.center.y());
    }
  }
};

/// Throws std::invalid_argument naming the offending field (e.g. "robots[1].mass: expected 1e-06
/// <= value <= 1000000 (kg), got -1") if `config` is not physically meaningful: every parameter
/// within the bounds of docs/world_yaml.md (wide enough for any real mobile robot, narrow enough
/// that no valid world reaches a non-finite state), at most kMaxWorldRobots robots,
/// kMaxWorldObstacles obstacles and kMaxObstacleWaypoints waypoints per obstacle.
void Validate(const WorldConfig& config);

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace rlnav
