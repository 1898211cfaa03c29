#include "rlnav/env/config.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

WorldConfig OneRobot() {
  WorldConfig c;
  c.robots.push_back(RobotConfig{});
  return c;
}

// The first obstacle of `c` (a default circle, added if there is none); FirstBox makes it a box.
ObstacleConfig& FirstObstacle(WorldConfig& c) {
  if (c.obstacles.empty()) c.obstacles.emplace_back();
  return c.obstacles[0];
}

ObstacleConfig& FirstBox(WorldConfig& c) {
  FirstObstacle(c).shape = ObstacleShape::kBox;
  return c.obstacles[0];
}

std::string ErrorOf(const WorldConfig& c) {
  try {
    Validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A field of a one-robot world and the values Validate takes and refuses for it.
struct RangeCase {
  const char* field;
  void (*set)(WorldConfig&, double);
  double low, high;     // accepted: the bounds themselves
  double bad;           // refused with `message`
  const char* message;  // after "<field>: "
};

void ExpectRanges(const std::vector<RangeCase>& cases) {
  for (const RangeCase& k : cases) {
    SCOPED_TRACE(k.field);
    for (double accepted : {k.low, k.high}) {
      WorldConfig c = OneRobot();
      c.workspace.half_extent = {1e6, 1e6};  // room for the largest bodies
      k.set(c, accepted);
      EXPECT_EQ(ErrorOf(c), "") << accepted;
    }
    WorldConfig c = OneRobot();
    k.set(c, k.bad);
    EXPECT_EQ(ErrorOf(c), std::string(k.field) + ": " + k.message);
  }
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(std::numbers::pi), std::numbers::pi);
  EXPECT_DOUBLE_EQ(WrapAngle(-std::numbers::pi), std::numbers::pi);
  EXPECT_NEAR(WrapAngle(3.0 * std::numbers::pi / 2.0), -std::numbers::pi / 2.0, 1e-15);
  EXPECT_NEAR(WrapAngle(7.0), 7.0 - 2.0 * std::numbers::pi, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2.0 * std::numbers::pi, 1e-15);
}

TEST(Validate, DefaultsAreValidAndMatchSpec) {
  const WorldConfig c = OneRobot();
  EXPECT_NO_THROW(Validate(c));
  EXPECT_DOUBLE_EQ(c.physics.control_dt, 0.1);
  EXPECT_EQ(c.physics.substeps, 10);
  EXPECT_DOUBLE_EQ(c.robots[0].mass, 1.0);
  EXPECT_DOUBLE_EQ(c.robots[0].inertia, 0.005);
  EXPECT_DOUBLE_EQ(c.robots[0].radius, 0.10);
  EXPECT_DOUBLE_EQ(c.robots[0].force_max, 1.0);
  EXPECT_DOUBLE_EQ(c.robots[0].torque_max, 0.02);
  EXPECT_EQ(c.sensor.max_rows, 10);
  EXPECT_DOUBLE_EQ(c.sensor.pad_distance, 10.0);
  EXPECT_TRUE(std::isinf(c.sensor.range));
}

TEST(Validate, NamesTheFieldExpectedAndActual) {
  WorldConfig c = OneRobot();
  c.robots[0].mass = -1.0;
  EXPECT_EQ(ErrorOf(c), "robots[0].mass: expected 1e-06 <= value <= 1000000 (kg), got -1");

  c = OneRobot();
  c.physics.substeps = 0;
  EXPECT_EQ(ErrorOf(c), "physics.substeps: expected >= 1, got 0");

  c = OneRobot();
  c.robots.push_back(RobotConfig{});
  EXPECT_EQ(ErrorOf(c), "robots[1].name: expected a unique name, got duplicate 'robot'");
}

// Values that would hang a step or allocate without bound (issue 14, items 5 and 6).
TEST(Validate, BoundsTheStepAndTheSensorFromAbove) {
  auto substeps = [](WorldConfig& c, double v) { c.physics.substeps = static_cast<int>(v); };
  auto control_dt = [](WorldConfig& c, double v) { c.physics.control_dt = v; };
  auto max_rows = [](WorldConfig& c, double v) { c.sensor.max_rows = static_cast<int>(v); };
  ExpectRanges({
      {"physics.substeps", substeps, 1, 1000, 1e8, "expected <= 1000, got 100000000"},
      {"physics.control_dt", control_dt, 1e-4, 1.0, 1e6,
       "expected 0.0001 <= value <= 1 (s), got 1000000"},
      {"physics.control_dt", control_dt, 1e-4, 1.0, std::nan(""),
       "expected 0.0001 <= value <= 1 (s), got nan"},
      {"sensor.max_rows", max_rows, 1, 100, 1e8, "expected <= 100, got 100000000"},
  });
}

// Issue 29 item 1: `inertia: 1e-300` passed and gave a reward of -inf. Every physical parameter
// now has a physically meaningful range, wide enough for any real robot (both ends accepted)
// and narrow enough that the physics stays finite (world_test: the extreme bodies).
TEST(Validate, HoldsEveryPhysicalParameterToAPhysicalRange) {
  ExpectRanges({
      {"robots[0].mass", [](WorldConfig& c, double v) { c.robots[0].mass = v; }, 1e-6, 1e6, 1e-300,
       "expected 1e-06 <= value <= 1000000 (kg), got 1e-300"},
      {"robots[0].inertia", [](WorldConfig& c, double v) { c.robots[0].inertia = v; }, 1e-12, 1e9,
       1e-300, "expected 1e-12 <= value <= 1000000000 (kg m^2), got 1e-300"},
      {"robots[0].radius", [](WorldConfig& c, double v) { c.robots[0].radius = v; }, 1e-3, 10.0,
       100.0, "expected 0.001 <= value <= 10 (m), got 100"},
      {"robots[0].force_max", [](WorldConfig& c, double v) { c.robots[0].force_max = v; }, 0.0, 1e6,
       1e306, "expected 0 <= value <= 1000000 (N), got 1e+306"},
      {"robots[0].torque_max", [](WorldConfig& c, double v) { c.robots[0].torque_max = v; }, 0.0,
       1e6, -1.0, "expected 0 <= value <= 1000000 (N m), got -1"},
      {"robots[0].v_max", [](WorldConfig& c, double v) { c.robots[0].v_max = v; }, 0.0, 1e3, 1e300,
       "expected 0 <= value <= 1000 (m/s; 0: no limit), got 1e+300"},
      {"robots[0].omega_max", [](WorldConfig& c, double v) { c.robots[0].omega_max = v; }, 0.0, 1e3,
       2e3, "expected 0 <= value <= 1000 (rad/s; 0: no limit), got 2000"},
      {"robots[0].v0", [](WorldConfig& c, double v) { c.robots[0].v0 = v; }, -1e3, 1e3, -1e300,
       "expected -1000 <= value <= 1000 (m/s), got -1e+300"},
      {"robots[0].omega0", [](WorldConfig& c, double v) { c.robots[0].omega0 = v; }, -1e3, 1e3, 1e5,
       "expected -1000 <= value <= 1000 (rad/s), got 100000"},
      {"robots[0].pose[0]", [](WorldConfig& c, double v) { c.robots[0].pose.x = v; }, -1e7, 1e7,
       1e300, "expected -10000000 <= value <= 10000000 (m), got 1e+300"},
      {"physics.control_dt", [](WorldConfig& c, double v) { c.physics.control_dt = v; }, 1e-4, 1.0,
       1e-300, "expected 0.0001 <= value <= 1 (s), got 1e-300"},
      {"sensor.pad_distance", [](WorldConfig& c, double v) { c.sensor.pad_distance = v; }, -1e7,
       1e7, 1e300, "expected -10000000 <= value <= 10000000 (m), got 1e+300"},
      {"obstacles[0].radius", [](WorldConfig& c, double v) { FirstObstacle(c).radius = v; }, 1e-3,
       1e7, 1e-300, "expected 0.001 <= value <= 10000000 (m), got 1e-300"},
      {"obstacles[0].size[1]", [](WorldConfig& c, double v) { FirstBox(c).size.y() = v; }, 1e-3,
       1e7, 1e300, "expected 0.001 <= value <= 10000000 (m), got 1e+300"},
      {"obstacles[0].yaw", [](WorldConfig& c, double v) { FirstBox(c).yaw = v; }, -1e6, 1e6, 1e300,
       "expected -1000000 <= value <= 1000000 (rad), got 1e+300"},
      {"obstacles[0].center[1]", [](WorldConfig& c, double v) { FirstObstacle(c).center.y() = v; },
       -1e7, 1e7, -1e300, "expected -10000000 <= value <= 10000000 (m), got -1e+300"},
      {"obstacles[0].velocity[0]",
       [](WorldConfig& c, double v) {
         FirstObstacle(c).motion = ObstacleMotion::kLinear;
         FirstObstacle(c).velocity.x() = v;
       },
       -1e3, 1e3, 1e300, "expected -1000 <= value <= 1000 (m/s), got 1e+300"},
      {"obstacles[0].speed",
       [](WorldConfig& c, double v) {
         ObstacleConfig& o = FirstObstacle(c);
         o.motion = ObstacleMotion::kWaypoints;
         o.waypoints = {{1.0, 1.0}};
         o.speed = v;
       },
       1e-300, 1e3, 1e300, "expected 0 <= value <= 1000 (m/s), got 1e+300"},
      {"obstacles[0].waypoints[0][0]",
       [](WorldConfig& c, double v) {
         ObstacleConfig& o = FirstObstacle(c);
         o.motion = ObstacleMotion::kWaypoints;
         o.waypoints = {{v, 0.0}};
         o.speed = 0.5;
       },
       -1e7, 1e7, 1e300, "expected -10000000 <= value <= 10000000 (m), got 1e+300"},
  });
}

// Issue 29 item 2: a formation of 1,000 followers passed `rlnav check` and ran for minutes. The
// counts that multiply the cost of a step are capped where the obstacles' is, in Validate.
TEST(Validate, CapsTheRobotsObstaclesAndWaypointsOfAWorld) {
  WorldConfig c = OneRobot();
  for (int i = 1; i < kMaxWorldRobots; ++i) {
    c.robots.push_back(RobotConfig{});
    c.robots.back().name = std::to_string(i);  // ("r" + ... trips a GCC 12 false warning)
    c.robots.back().name.insert(0, 1, 'r');
  }
  EXPECT_EQ(ErrorOf(c), "");
  c.robots.push_back(RobotConfig{});
  c.robots.back().name = "one_too_many";
  EXPECT_EQ(ErrorOf(c), "robots: expected at most 17 robots, got 18");

  c = OneRobot();
  c.obstacles.assign(kMaxWorldObstacles, ObstacleConfig{});
  EXPECT_EQ(ErrorOf(c), "");
  c.obstacles.emplace_back();
  EXPECT_EQ(ErrorOf(c), "obstacles: expected at most 100 obstacles, got 101");

  c = OneRobot();
  ObstacleConfig patrol;
  patrol.motion = ObstacleMotion::kWaypoints;
  patrol.speed = 0.5;
  patrol.waypoints.assign(kMaxObstacleWaypoints, Eigen::Vector2d(1.0, 1.0));
  c.obstacles = {patrol};
  EXPECT_EQ(ErrorOf(c), "");
  c.obstacles[0].waypoints.emplace_back(2.0, 2.0);
  EXPECT_EQ(ErrorOf(c), "obstacles[0].waypoints: expected at most 100 waypoints, got 101");
}

TEST(Validate, NamesTheFieldOfRobotsAndObstacles) {
  WorldConfig c = OneRobot();

  c = OneRobot();
  c.robots.clear();
  EXPECT_EQ(ErrorOf(c), "robots: expected at least one robot, got 0");

  c = OneRobot();
  c.obstacles.push_back(ObstacleConfig{});
  c.obstacles[0].radius = 0.0;
  EXPECT_EQ(ErrorOf(c), "obstacles[0].radius: expected 0.001 <= value <= 10000000 (m), got 0");

  c = OneRobot();
  ObstacleConfig w;
  w.motion = ObstacleMotion::kWaypoints;
  w.speed = 1.0;
  c.obstacles.push_back(w);
  EXPECT_NE(ErrorOf(c).find("obstacles[0].waypoints: expected at least one waypoint"),
            std::string::npos);

  c = OneRobot();
  ObstacleConfig b;
  b.motion = ObstacleMotion::kBounce;
  b.center = {9.8, 0.0};
  b.radius = 0.5;
  c.obstacles.push_back(b);
  EXPECT_NE(ErrorOf(c).find("obstacles[0].center[0]: expected |x| <= half_extent"),
            std::string::npos);

  c = OneRobot();
  c.robots[0].name = "r\xff";  // records and metrics.md hold it (issue 29)
  EXPECT_EQ(ErrorOf(c), "robots[0].name: expected UTF-8 text, got 'r\\xff'");

  c = OneRobot();
  c.robots[0].pose.theta = std::nan("");
  EXPECT_EQ(ErrorOf(c), "robots[0].pose[2]: expected a finite value, got nan");
}

}  // namespace
}  // namespace rlnav
