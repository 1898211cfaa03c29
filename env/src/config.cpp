#include "rlnav/env/config.h"

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "rlnav/io/text.h"

namespace rlnav {
namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& expected, double actual) {
  FailExpected(field, expected, actual);  // the shortest text that reads back as `actual`
}

// The bounds of docs/world_yaml.md. Wide enough for any real mobile robot, they keep every valid
// world finite: the largest accelerations they allow, kMaxForce / kMinMass = 1e12 m/s^2 and
// kMaxTorque / kMinInertia = 1e18 rad/s^2, over the longest run (10^5 control steps of 1 s in an
// env, ~2e8 from rollout's largest ACTIONS.csv) give speeds below 1e27 and squares (the rewards')
// below 1e54 (issue 29: inertia 1e-300 gave a yaw rate whose square was inf, reward -inf).
//
// A control step longer than 1 s cannot be steered (a robot at its 2 m/s limit crosses the
// thesis's 5 m workspace in 2.5 s); one shorter than 0.1 ms (10 kHz, ten times a fast motor loop)
// is no control step, and keeps the Bullet step, and the 1 / h of its contact solver, finite.
constexpr double kMinControlDt = 1e-4;
constexpr double kMaxControlDt = 1.0;
// 1000 substeps is a 0.1 ms Bullet step at 10 Hz, a hundred times finer than the thesis's, and
// keeps a step near 1 ms instead of hanging.
constexpr int kMaxSubsteps = 1000;
// A workspace of +-1000 km is the fidelity harness's open field (eval/src/fidelity.cpp); a larger
// one is a typo, not a world (the thesis's is +-10 m).
constexpr double kMaxHalfExtent = 1e6;
// A scenario holds at most 100 obstacles, so further encoder rows could only be padding.
constexpr int kMaxSensorRows = 100;
// m: a position (start pose, obstacle centre, waypoint) or the sensor's padding distance within
// ten times the largest workspace, as records hold lengths (1e300 made distances inf).
constexpr double kMaxPosition = 1e7;
constexpr double kMinMass = 1e-6;      // kg: a 1 mg microrobot
constexpr double kMaxMass = 1e6;       // kg: a 1000 t haul truck
constexpr double kMinInertia = 1e-12;  // kg m^2: 1 mg at a 1 mm radius of gyration
constexpr double kMaxInertia = 1e9;    // kg m^2: 1000 t at a 30 m radius of gyration
constexpr double kMinRadius = 1e-3;    // m: a 2 mm microrobot's disc
constexpr double kMaxRadius = 10.0;    // m: a 20 m disc is a building, not a mobile robot
constexpr double kMaxForce = 1e6;      // N: above the traction of the largest haul trucks
constexpr double kMaxTorque = 1e6;     // N m: as kMaxForce at a 1 m lever
// m/s and rad/s: a speed limit, initial speed or obstacle speed up to three times the speed of
// sound, a turn rate up to 160 turns a second; records hold up to 1e6.
constexpr double kMaxSpeed = 1e3;
constexpr double kMaxTurnRate = 1e3;
// m: an obstacle's radius or side, from a 1 mm post to a wall across the largest workspace ten
// times over (records hold lengths up to 1e7).
constexpr double kMinObstacleSize = 1e-3;
constexpr double kMaxObstacleSize = 1e7;
// rad: a box's yaw as records hold it (they do not wrap it).
constexpr double kMaxYaw = 1e6;

[[noreturn]] void FailInteger(const std::string& field, const std::string& expected, long actual) {
  throw std::invalid_argument(ExpectedGot(field, expected, std::to_string(actual)));
}

// "low <= value <= high (unit)", numbers as they read back.
std::string Between(double low, double high, const char* unit) {
  return FormatShortestDouble(low) + " <= value <= " + FormatShortestDouble(high) + " (" + unit +
         ")";
}

void RequireIn(const std::string& field, double value, double low, double high, const char* unit) {
  if (!(value >= low && value <= high)) Fail(field, Between(low, high, unit), value);
}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) Fail(field, "a finite value", value);
}

void RequireCount(const std::string& field, std::size_t count, int most, const char* what) {
  if (count > static_cast<std::size_t>(most)) {
    throw std::invalid_argument(field + ": expected at most " + std::to_string(most) + " " + what +
                                ", got " + std::to_string(count));
  }
}

}  // namespace

double WrapAngle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::remainder(angle, kTwoPi);  // [-pi, pi]
  if (a <= -std::numbers::pi) a += kTwoPi;
  return a;
}

RobotConfig SpeedLimitedRobot(const std::string& name) {
  RobotConfig r;
  r.name = name;
  r.v_max = 2.0;      // m/s, SPEC §2
  r.omega_max = 4.0;  // rad/s, SPEC §2
  return r;
}

void Validate(const WorldConfig& config) {
  const double dt = config.physics.control_dt;
  if (!(dt >= kMinControlDt && dt <= kMaxControlDt)) {
    Fail("physics.control_dt", Between(kMinControlDt, kMaxControlDt, "s"), dt);
  }
  if (config.physics.substeps < 1 || config.physics.substeps > kMaxSubsteps) {
    FailInteger("physics.substeps", "an integer in [1, " + std::to_string(kMaxSubsteps) + "]",
                config.physics.substeps);
  }
  for (int i = 0; i < 2; ++i) {
    const double h = config.workspace.half_extent[i];
    if (!(h > 0.0 && h <= kMaxHalfExtent)) {
      Fail("workspace.half_extent[" + std::to_string(i) + "]", "0 < value <= 1e6 (m)", h);
    }
  }
  if (config.sensor.max_rows < 1 || config.sensor.max_rows > kMaxSensorRows) {
    FailInteger("sensor.max_rows", "an integer in [1, " + std::to_string(kMaxSensorRows) + "]",
                config.sensor.max_rows);
  }
  RequireIn("sensor.pad_distance", config.sensor.pad_distance, -kMaxPosition, kMaxPosition, "m");
  if (!(config.sensor.range > 0.0)) Fail("sensor.range", "a value > 0", config.sensor.range);

  if (config.robots.empty()) {
    throw std::invalid_argument("robots: expected at least one robot, got 0");
  }
  // The counts before the items, so that a huge list is refused before it is walked.
  RequireCount("robots", config.robots.size(), kMaxWorldRobots, "robots");
  RequireCount("obstacles", config.obstacles.size(), kMaxWorldObstacles, "obstacles");
  std::set<std::string> names;
  for (std::size_t i = 0; i < config.robots.size(); ++i) {
    const RobotConfig& r = config.robots[i];
    const std::string p = "robots[" + std::to_string(i) + "]";
    if (r.name.empty()) throw std::invalid_argument(p + ".name: expected a non-empty name");
    if (FindInvalidUtf8(r.name) != std::string::npos) {  // records and metrics.md hold it
      throw std::invalid_argument(p + ".name: expected UTF-8 text, got " + QuoteExcerpt(r.name));
    }
    if (!names.insert(r.name).second) {
      throw std::invalid_argument(p + ".name: expected a unique name, got duplicate " +
                                  Quote(r.name));
    }
    RequireIn(p + ".pose[0]", r.pose.x, -kMaxPosition, kMaxPosition, "m");
    RequireIn(p + ".pose[1]", r.pose.y, -kMaxPosition, kMaxPosition, "m");
    RequireFinite(p + ".pose[2]", r.pose.theta);
    RequireIn(p + ".mass", r.mass, kMinMass, kMaxMass, "kg");
    RequireIn(p + ".inertia", r.inertia, kMinInertia, kMaxInertia, "kg m^2");
    RequireIn(p + ".radius", r.radius, kMinRadius, kMaxRadius, "m");
    RequireIn(p + ".force_max", r.force_max, 0.0, kMaxForce, "N");
    RequireIn(p + ".torque_max", r.torque_max, 0.0, kMaxTorque, "N m");
    RequireIn(p + ".v_max", r.v_max, 0.0, kMaxSpeed, "m/s; 0: no limit");
    RequireIn(p + ".omega_max", r.omega_max, 0.0, kMaxTurnRate, "rad/s; 0: no limit");
    RequireIn(p + ".v0", r.v0, -kMaxSpeed, kMaxSpeed, "m/s");
    RequireIn(p + ".omega0", r.omega0, -kMaxTurnRate, kMaxTurnRate, "rad/s");
  }

  for (std::size_t i = 0; i < config.obstacles.size(); ++i) {
    const ObstacleConfig& o = config.obstacles[i];
    const std::string p = "obstacles[" + std::to_string(i) + "]";
    RequireIn(p + ".center[0]", o.center.x(), -kMaxPosition, kMaxPosition, "m");
    RequireIn(p + ".center[1]", o.center.y(), -kMaxPosition, kMaxPosition, "m");
    if (o.shape == ObstacleShape::kCircle) {
      RequireIn(p + ".radius", o.radius, kMinObstacleSize, kMaxObstacleSize, "m");
    } else {
      RequireIn(p + ".size[0]", o.size.x(), kMinObstacleSize, kMaxObstacleSize, "m");
      RequireIn(p + ".size[1]", o.size.y(), kMinObstacleSize, kMaxObstacleSize, "m");
      RequireIn(p + ".yaw", o.yaw, -kMaxYaw, kMaxYaw, "rad");
    }
    RequireIn(p + ".velocity[0]", o.velocity.x(), -kMaxSpeed, kMaxSpeed, "m/s");
    RequireIn(p + ".velocity[1]", o.velocity.y(), -kMaxSpeed, kMaxSpeed, "m/s");
    RequireIn(p + ".speed", o.speed, 0.0, kMaxSpeed, "m/s");
    RequireCount(p + ".waypoints", o.waypoints.size(), kMaxObstacleWaypoints, "waypoints");
    for (std::size_t k = 0; k < o.waypoints.size(); ++k) {
      const std::string w = p + ".waypoints[" + std::to_string(k) + "]";
      RequireIn(w + "[0]", o.waypoints[k].x(), -kMaxPosition, kMaxPosition, "m");
      RequireIn(w + "[1]", o.waypoints[k].y(), -kMaxPosition, kMaxPosition, "m");
    }
    if (o.motion == ObstacleMotion::kWaypoints) {
      if (o.waypoints.empty()) {
        throw std::invalid_argument(p +
                                    ".waypoints: expected at least one waypoint for motion "
                                    "'waypoints', got none");
      }
      if (!(o.speed > 0.0)) Fail(p + ".speed", "a value > 0 for motion 'waypoints'", o.speed);
    }
    if (o.motion == ObstacleMotion::kBounce) {
      // The AABB must fit and start inside the bounds, otherwise the reflection is undefined.
      const double ex = o.shape == ObstacleShape::kCircle
                            ? o.radius
                            : 0.5 * (std::abs(std::cos(o.yaw)) * o.size.x() +
                                     std::abs(std::sin(o.yaw)) * o.size.y());
      const double ey = o.shape == ObstacleShape::kCircle
                            ? o.radius
                            : 0.5 * (std::abs(std::sin(o.yaw)) * o.size.x() +
                                     std::abs(std::cos(o.yaw)) * o.size.y());
      const Eigen::Vector2d h = config.workspace.half_extent;
      if (std::abs(o.center.x()) > h.x() - ex) {
        Fail(p + ".center[0]", "|x| <= half_extent - shape extent for motion 'bounce'",
             o.center.x());
      }
      if (std::abs(o.center.y()) > h.y() - ey) {
        Fail(p + ".center[1]", "|y| <= half_extent - shape extent for motion 'bounce'",
             o.center.y());
      }
    }
  }
}

}  // namespace rlnav
