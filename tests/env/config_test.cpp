#include "rlnav/env/config.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

WorldConfig OneRobot() {
  WorldConfig c;
  c.robots.push_back(RobotConfig{});
  return c;
}

std::string ErrorOf(const WorldConfig& c) {
  try {
    Validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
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
  EXPECT_EQ(ErrorOf(c), "robots[0].mass: expected a finite value > 0, got -1");

  c = OneRobot();
  c.physics.substeps = 0;
  EXPECT_EQ(ErrorOf(c), "physics.substeps: expected an integer in [1, 1000], got 0");

  c = OneRobot();
  c.robots.push_back(RobotConfig{});
  EXPECT_EQ(ErrorOf(c), "robots[1].name: expected a unique name, got duplicate 'robot'");
}

// Values that would hang a step or allocate without bound (issue 14, items 5 and 6).
TEST(Validate, BoundsTheStepAndTheSensorFromAbove) {
  WorldConfig c = OneRobot();
  c.physics.substeps = 100000000;
  EXPECT_EQ(ErrorOf(c), "physics.substeps: expected an integer in [1, 1000], got 100000000");
  c.physics.substeps = 1000;
  EXPECT_EQ(ErrorOf(c), "");

  c = OneRobot();
  c.physics.control_dt = 1e6;
  EXPECT_EQ(ErrorOf(c), "physics.control_dt: expected 0 < value <= 1 (s), got 1e+06");
  c.physics.control_dt = std::nan("");
  EXPECT_EQ(ErrorOf(c), "physics.control_dt: expected 0 < value <= 1 (s), got nan");
  c.physics.control_dt = 1.0;
  EXPECT_EQ(ErrorOf(c), "");

  c = OneRobot();
  c.sensor.max_rows = 100000000;
  EXPECT_EQ(ErrorOf(c), "sensor.max_rows: expected an integer in [1, 100], got 100000000");
  c.sensor.max_rows = 100;
  EXPECT_EQ(ErrorOf(c), "");
}

TEST(Validate, NamesTheFieldOfRobotsAndObstacles) {
  WorldConfig c = OneRobot();

  c = OneRobot();
  c.robots.clear();
  EXPECT_EQ(ErrorOf(c), "robots: expected at least one robot, got 0");

  c = OneRobot();
  c.obstacles.push_back(ObstacleConfig{});
  c.obstacles[0].radius = 0.0;
  EXPECT_EQ(ErrorOf(c), "obstacles[0].radius: expected a finite value > 0, got 0");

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
  c.robots[0].pose.theta = std::nan("");
  EXPECT_EQ(ErrorOf(c), "robots[0].pose[2]: expected a finite value, got nan");
}

}  // namespace
}  // namespace rlnav
