#include "rlnav/env/lidar.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/env/config.h"
#include "rlnav/env/world.h"

namespace rlnav {
namespace {

constexpr double kPi = std::numbers::pi;
const double kInf = std::numeric_limits<double>::infinity();

// Rays against circles in closed form: the nearer intersection of a line and a circle.
TEST(Lidar, RayCircleIsTheNearerIntersection) {
  const Eigen::Vector2d o(0.0, 0.0), x(1.0, 0.0);
  EXPECT_NEAR(RayCircle(o, x, {3.0, 0.5}, 1.0), 3.0 - std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(RayCircle(o, x, {3.0, 1.0}, 1.0), 3.0, 1e-7);  // tangent
  EXPECT_EQ(RayCircle(o, x, {3.0, 1.01}, 1.0), kInf);        // passes by
  EXPECT_EQ(RayCircle(o, x, {-3.0, 0.0}, 1.0), kInf);        // behind
  EXPECT_EQ(RayCircle(o, x, {0.5, 0.0}, 1.0), 0.0);          // starts inside
  const Eigen::Vector2d diagonal = Eigen::Vector2d(1.0, 1.0).normalized();
  EXPECT_NEAR(RayCircle(o, diagonal, {2.0, 2.0}, 0.5), std::sqrt(8.0) - 0.5, 1e-12);
  // A far circle: the stable form keeps the digits.
  EXPECT_NEAR(RayCircle(o, x, {900.0, 0.0}, 0.001), 900.0 - 0.001, 1e-9);
}

// Rays against rotated boxes: slab test in the box's frame.
TEST(Lidar, RayBoxHitsTheNearestFaceOrCornerOfARotatedBox) {
  const Eigen::Vector2d o(0.0, 0.0), x(1.0, 0.0), y(0.0, 1.0);
  EXPECT_NEAR(RayBox(o, x, {2.0, 0.0}, {1.0, 2.0}, 0.0), 1.5, 1e-12);
  EXPECT_NEAR(RayBox(o, y, {0.0, 3.0}, {2.0, 1.0}, 0.0), 2.5, 1e-12);
  // A unit square turned 45 degrees: the ray along its diagonal meets the corner.
  EXPECT_NEAR(RayBox(o, x, {3.0, 0.0}, {1.0, 1.0}, kPi / 4), 3.0 - std::sqrt(0.5), 1e-12);
  // A 2 x 0.5 bar turned 90 degrees is 0.5 wide along x.
  EXPECT_NEAR(RayBox(o, x, {4.0, 0.0}, {2.0, 0.5}, kPi / 2), 3.75, 1e-12);
  EXPECT_EQ(RayBox(o, x, {4.0, 1.2}, {2.0, 0.5}, 0.0), kInf);   // passes above it
  EXPECT_EQ(RayBox(o, x, {-4.0, 0.0}, {2.0, 0.5}, 0.0), kInf);  // behind
  EXPECT_EQ(RayBox(o, x, {0.2, 0.0}, {2.0, 0.5}, 0.3), 0.0);    // starts inside
  // Parallel to a face, inside the slab: hits the far face's end.
  EXPECT_NEAR(RayBox({0.0, 0.25}, x, {2.0, 0.0}, {1.0, 0.5}, 0.0), 1.5, 1e-12);
}

WorldConfig TestWorld(double heading) {
  WorldConfig w;
  w.workspace.half_extent = {10.0, 10.0};
  RobotConfig a;
  a.name = "a";
  a.pose = {0.0, 0.0, heading};
  RobotConfig b;
  b.name = "b";
  b.pose = {-1.5, 0.0, 0.0};
  b.radius = 0.1;
  w.robots = {a, b};
  ObstacleConfig circle;
  circle.shape = ObstacleShape::kCircle;
  circle.center = {2.0, 0.0};
  circle.radius = 0.5;
  ObstacleConfig box;
  box.shape = ObstacleShape::kBox;
  box.center = {0.0, 3.0};
  box.size = {2.0, 1.0};
  w.obstacles = {circle, box};
  return w;
}

// Four rays at 0, 90, 180 and 270 degrees from the heading: the circle, the box, the other robot
// and nothing, in closed form; turning the robot turns the scan.
TEST(Lidar, AScanSeesObstaclesAndOtherRobotsAtTheirPoses) {
  LidarConfig config;
  config.rays = 4;
  config.angle_min = 0.0;
  config.angle_max = 1.5 * kPi;
  config.range_max = 8.0;
  ValidateLidar(config);
  EXPECT_NEAR(config.increment(), kPi / 2, 1e-15);
  World world(TestWorld(0.0));
  LidarScan scan;
  CastLidar(world, 0, config, &scan);
  ASSERT_EQ(scan.ranges.size(), 4u);
  EXPECT_NEAR(scan.ranges[0], 1.5, 1e-9);  // circle at (2, 0), r 0.5
  EXPECT_NEAR(scan.ranges[1], 2.5, 1e-9);  // box face at y = 2.5
  EXPECT_NEAR(scan.ranges[2], 1.4, 1e-9);  // robot b's disc at (-1.5, 0), r 0.1
  EXPECT_EQ(scan.ranges[3], 8.0);          // nothing: range_max
  World turned(TestWorld(kPi / 2));
  CastLidar(turned, 0, config, &scan);
  EXPECT_NEAR(scan.ranges[0], 2.5, 1e-9);
  EXPECT_NEAR(scan.ranges[1], 1.4, 1e-9);
  EXPECT_EQ(scan.ranges[2], 8.0);
  EXPECT_NEAR(scan.ranges[3], 1.5, 1e-9);
  // Robot b sees robot a's disc (r 0.1) 1.4 m ahead, and range_min clamps.
  config.range_min = 1.45;
  CastLidar(world, 1, config, &scan);
  EXPECT_EQ(scan.ranges[0], 1.45);
  EXPECT_THROW(CastLidar(world, 2, config, &scan), std::invalid_argument);
}

// Moving obstacles are seen where they are at the current step.
TEST(Lidar, AMovingObstacleIsSeenAtItsCurrentPosition) {
  WorldConfig w = TestWorld(0.0);
  w.obstacles[0].motion = ObstacleMotion::kLinear;
  w.obstacles[0].velocity = {1.0, 0.0};
  World world(w);
  LidarConfig config;
  config.rays = 1;
  config.angle_min = config.angle_max = 0.0;
  LidarScan scan;
  CastLidar(world, 0, config, &scan);
  EXPECT_NEAR(scan.ranges[0], 1.5, 1e-9);
  for (int k = 0; k < 5; ++k)
    world.Step();
  const double moved = world.obstacle_state(0).center.x() - 0.5;
  CastLidar(world, 0, config, &scan);
  EXPECT_NEAR(scan.ranges[0], moved - world.robot_state(0).x, 1e-9);
  EXPECT_GT(scan.ranges[0], 1.9);  // 0.5 s at 1 m/s
}

TEST(Lidar, NoiseDropoutAndQuantisationAreSeededAndBounded) {
  World world(TestWorld(0.0));
  LidarConfig config;
  config.rays = 360;
  config.angle_min = -kPi;
  config.angle_max = kPi - 2 * kPi / 360;
  config.range_max = 6.0;
  LidarScan exact, a, b;
  CastLidar(world, 0, config, &exact);
  config.noise_std = 0.02;
  config.dropout = 0.1;
  std::mt19937_64 r1(7), r2(7), r3(8);
  CastLidar(world, 0, config, r1, &a);
  CastLidar(world, 0, config, r2, &b);
  EXPECT_EQ(a.ranges, b.ranges);  // the same seed, the same scan
  CastLidar(world, 0, config, r3, &b);
  EXPECT_NE(a.ranges, b.ranges);
  int dropped = 0;
  double sum = 0.0, sum2 = 0.0;
  int noisy = 0;
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    EXPECT_GE(a.ranges[i], 0.0);
    EXPECT_LE(a.ranges[i], 6.0);
    if (exact.ranges[i] < 5.5) {
      if (a.ranges[i] == 6.0) {
        ++dropped;
      } else {
        const double e = a.ranges[i] - exact.ranges[i];
        sum += e;
        sum2 += e * e;
        ++noisy;
      }
    }
  }
  EXPECT_GT(dropped, 0);
  ASSERT_GT(noisy, 50);
  EXPECT_NEAR(std::sqrt(sum2 / noisy), 0.02, 0.006);
  config.noise_std = 0.0;
  config.dropout = 1.0;
  CastLidar(world, 0, config, r1, &a);
  EXPECT_EQ(a.ranges, std::vector<double>(360, 6.0));
  config.dropout = 0.0;
  config.quantization = 0.25;
  CastLidar(world, 0, config, r1, &a);
  for (std::size_t i = 0; i < a.ranges.size(); ++i) {
    EXPECT_NEAR(a.ranges[i] / 0.25, std::round(a.ranges[i] / 0.25), 1e-9);
    EXPECT_LE(std::abs(a.ranges[i] - exact.ranges[i]), 0.125 + 1e-12);
  }
}

TEST(Lidar, BadSettingsAreRefusedByName) {
  const auto message = [](LidarConfig c) {
    try {
      ValidateLidar(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  LidarConfig c;
  EXPECT_EQ(message(c), "no error");
  c.rays = 0;
  EXPECT_NE(message(c).find("lidar.rays"), std::string::npos) << message(c);
  c = {};
  c.angle_min = -kPi;
  c.angle_max = 1.5 * kPi;  // 450 degrees
  EXPECT_NE(message(c).find("lidar.angle_max: expected a field of view of at most 2 pi"),
            std::string::npos)
      << message(c);
  c = {};
  c.angle_max = c.angle_min;
  EXPECT_NE(message(c).find("lidar.angle_max: expected a value > angle_min"), std::string::npos)
      << message(c);
  c = {};
  c.noise_std = std::nan("");
  EXPECT_NE(message(c).find("lidar.noise_std"), std::string::npos) << message(c);
  c = {};
  c.dropout = 1.5;
  EXPECT_NE(message(c).find("lidar.dropout"), std::string::npos) << message(c);
  c = {};
  c.range_max = 0.0;
  EXPECT_NE(message(c).find("lidar.range_max"), std::string::npos) << message(c);
  c = {};
  c.rays = 1;
  c.angle_max = c.angle_min = 0.5;
  EXPECT_EQ(message(c), "no error");
}

}  // namespace
}  // namespace rlnav
