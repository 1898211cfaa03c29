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

// Upper bounds (docs/world_yaml.md): a control step longer than 1 s cannot be steered (a robot at
// its 2 m/s limit crosses the thesis's 5 m workspace in 2.5 s); 1000 substeps is a 0.1 ms Bullet
// step at 10 Hz, a hundred times finer than the thesis's, and keeps a step near 1 ms instead of
// hanging; a scenario holds at most 100 obstacles, so further encoder rows could only be padding.
constexpr double kMaxControlDt = 1.0;
// A workspace of +-1000 km is the fidelity harness's open field (eval/src/fidelity.cpp); a larger
// one is a typo, not a world (the thesis's is +-10 m).
constexpr double kMaxHalfExtent = 1e6;
constexpr int kMaxSubsteps = 1000;
constexpr int kMaxSensorRows = 100;

[[noreturn]] void FailInteger(const std::string& field, const std::string& expected, long actual) {
  throw std::invalid_argument(ExpectedGot(field, expected, std::to_string(actual)));
}

void RequirePositive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) Fail(field, "a finite value > 0", value);
}

void RequireNonNegative(const std::string& field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) Fail(field, "a finite value >= 0", value);
}

void RequireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) Fail(field, "a finite value", value);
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
  if (!(config.physics.control_dt > 0.0 && config.physics.control_dt <= kMaxControlDt)) {
    Fail("physics.control_dt", "0 < value <= 1 (s)", config.physics.control_dt);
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
  RequireFinite("sensor.pad_distance", config.sensor.pad_distance);
  if (!(config.sensor.range > 0.0)) Fail("sensor.range", "a value > 0", config.sensor.range);

  if (config.robots.empty()) {
    throw std::invalid_argument("robots: expected at least one robot, got 0");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < config.robots.size(); ++i) {
    const RobotConfig& r = config.robots[i];
    const std::string p = "robots[" + std::to_string(i) + "]";
    if (r.name.empty()) throw std::invalid_argument(p + ".name: expected a non-empty name");
    if (!names.insert(r.name).second) {
      throw std::invalid_argument(p + ".name: expected a unique name, got duplicate '" + r.name +
                                  "'");
    }
    RequireFinite(p + ".pose[0]", r.pose.x);
    RequireFinite(p + ".pose[1]", r.pose.y);
    RequireFinite(p + ".pose[2]", r.pose.theta);
    RequirePositive(p + ".mass", r.mass);
    RequirePositive(p + ".inertia", r.inertia);
    RequirePositive(p + ".radius", r.radius);
    RequireNonNegative(p + ".force_max", r.force_max);
    RequireNonNegative(p + ".torque_max", r.torque_max);
    RequireNonNegative(p + ".v_max", r.v_max);
    RequireNonNegative(p + ".omega_max", r.omega_max);
    RequireFinite(p + ".v0", r.v0);
    RequireFinite(p + ".omega0", r.omega0);
  }

  for (std::size_t i = 0; i < config.obstacles.size(); ++i) {
    const ObstacleConfig& o = config.obstacles[i];
    const std::string p = "obstacles[" + std::to_string(i) + "]";
    RequireFinite(p + ".center[0]", o.center.x());
    RequireFinite(p + ".center[1]", o.center.y());
    if (o.shape == ObstacleShape::kCircle) {
      RequirePositive(p + ".radius", o.radius);
    } else {
      RequirePositive(p + ".size[0]", o.size.x());
      RequirePositive(p + ".size[1]", o.size.y());
      RequireFinite(p + ".yaw", o.yaw);
    }
    RequireFinite(p + ".velocity[0]", o.velocity.x());
    RequireFinite(p + ".velocity[1]", o.velocity.y());
    RequireNonNegative(p + ".speed", o.speed);
    for (std::size_t k = 0; k < o.waypoints.size(); ++k) {
      RequireFinite(p + ".waypoints[" + std::to_string(k) + "][0]", o.waypoints[k].x());
      RequireFinite(p + ".waypoints[" + std::to_string(k) + "][1]", o.waypoints[k].y());
    }
    if (o.motion == ObstacleMotion::kWaypoints) {
      if (o.waypoints.empty()) {
        throw std::invalid_argument(p +
                                    ".waypoints: expected at least one waypoint for motion "
                                    "'waypoints', got none");
      }
      RequirePositive(p + ".speed", o.speed);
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
