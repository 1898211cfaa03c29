#include "rlnav/env/edge_sensor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

// Independent closed form: signed distance from a point to a circle or a rotated rectangle, and
// the world vector to the nearest boundary point.
double Analytic(const ObstacleGeometry& g, const Eigen::Vector2d& p, Eigen::Vector2d* vec) {
  if (g.shape == ObstacleShape::kCircle) {
    const Eigen::Vector2d rel = p - g.center;
    const double r = rel.norm();
    const double d = r - g.radius;
    *vec = -rel / r * d;  // towards the centre when outside, away from it when inside
    return d;
  }
  const double c = std::cos(g.yaw), s = std::sin(g.yaw);
  const Eigen::Vector2d rel = p - g.center;
  const Eigen::Vector2d q(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
  const double a = 0.5 * g.size.x(), b = 0.5 * g.size.y();
  Eigen::Vector2d nearest;
  double d;
  if (std::abs(q.x()) <= a && std::abs(q.y()) <= b) {
    const double mx = a - std::abs(q.x()), my = b - std::abs(q.y());
    nearest = q;
    if (mx < my) {
      nearest.x() = std::copysign(a, q.x());
      d = -mx;
    } else {
      nearest.y() = std::copysign(b, q.y());
      d = -my;
    }
  } else {
    nearest << std::clamp(q.x(), -a, a), std::clamp(q.y(), -b, b);
    d = (q - nearest).norm();
  }
  const Eigen::Vector2d local = nearest - q;
  *vec << c * local.x() - s * local.y(), s * local.x() + c * local.y();
  return d;
}

Eigen::Vector2d ToLocal(const Eigen::Vector2d& w, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * w.x() + s * w.y(), -s * w.x() + c * w.y()};
}

TEST(EdgeSensor, MatchesClosedFormOnTenThousandRandomConfigurations) {
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), rad(0.1, 1.2), ang(-3.14159, 3.14159),
      side(0.2, 2.0);
  std::uniform_int_distribution<int> count(1, 14), shape(0, 1);
  const double robot_radius = 0.1;
  EdgeSensor sensor(SensorConfig{}, robot_radius);
  EdgeReading reading;
  double worst = 0.0;
  int overlaps = 0, inside = 0, boxes = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    std::vector<ObstacleGeometry> obstacles(static_cast<std::size_t>(count(rng)));
    for (ObstacleGeometry& g : obstacles) {
      g.shape = shape(rng) ? ObstacleShape::kBox : ObstacleShape::kCircle;
      g.center = {pos(rng), pos(rng)};
      g.radius = rad(rng);
      g.size = {side(rng), side(rng)};
      g.yaw = ang(rng);
      boxes += g.shape == ObstacleShape::kBox;
    }
    sensor.SetObstacles(obstacles);
    const Pose2 pose{pos(rng), pos(rng), ang(rng)};
    const Eigen::Vector2d p(pose.x, pose.y);
    std::vector<std::pair<double, Eigen::Vector2d>> expected;
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      Eigen::Vector2d vec;
      const double d = Analytic(obstacles[i], p, &vec);
      overlaps += d < robot_radius;
      inside += d < 0.0;
      Eigen::Vector2d got_vec;
      const double got = sensor.EdgeDistance(static_cast<int>(i), p, &got_vec);
      worst = std::max(worst, std::abs(got - d));
      ASSERT_NEAR(got, d, 1e-6) << "trial " << trial << " obstacle " << i;
      ASSERT_LT((got_vec - vec).norm(), 1e-6) << "trial " << trial << " obstacle " << i;
      expected.emplace_back(d, ToLocal(vec, pose.theta));
    }
    sensor.Sense(pose, &reading);
    std::sort(expected.begin(), expected.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    ASSERT_NEAR(reading.d_min, expected.front().first, 1e-6);
    const int kept = std::min<int>(10, static_cast<int>(expected.size()));
    ASSERT_EQ(reading.num_present, kept);
    for (int j = 0; j < kept; ++j) {  // nearest last
      const auto& e = expected[static_cast<std::size_t>(j)];
      ASSERT_NEAR(reading.rows(9 - j, 2), e.first, 1e-6);
      ASSERT_NEAR(reading.rows(9 - j, 0), e.second.x(), 1e-6);
      ASSERT_NEAR(reading.rows(9 - j, 1), e.second.y(), 1e-6);
    }
    for (int r = 0; r < 10 - kept; ++r) {
      ASSERT_EQ(reading.rows(r, 0), 0.0);
      ASSERT_EQ(reading.rows(r, 1), 0.0);
      ASSERT_EQ(reading.rows(r, 2), 10.0);
    }
  }
  // The random set must really exercise overlaps, centres inside shapes, and boxes.
  EXPECT_GT(overlaps, 1000);
  EXPECT_GT(inside, 500);
  EXPECT_GT(boxes, 30000);
  RecordProperty("worst_abs_error", std::to_string(worst));
}

TEST(EdgeSensor, HeadOnCircleInLocalFrame) {
  // Robot at the origin facing +y; circle of radius 0.5 centred 2 m ahead.
  EdgeSensor sensor(SensorConfig{}, 0.1);
  const std::vector<ObstacleGeometry> obstacles{{ObstacleShape::kCircle, {0.0, 2.0}, 0.5}};
  sensor.SetObstacles(obstacles);
  const EdgeReading r = sensor.Sense(Pose2{0.0, 0.0, std::numbers::pi / 2.0});
  ASSERT_EQ(r.rows.rows(), 10);
  EXPECT_NEAR(r.rows(9, 0), 1.5, 1e-9);  // straight ahead is local +x
  EXPECT_NEAR(r.rows(9, 1), 0.0, 1e-9);
  EXPECT_NEAR(r.rows(9, 2), 1.5, 1e-9);
  EXPECT_NEAR(r.d_min, 1.5, 1e-9);
  EXPECT_EQ(r.num_present, 1);
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(r.rows(i, 2), 10.0);
}

TEST(EdgeSensor, OverlapGivesRadiusMinusPenetration) {
  EdgeSensor sensor(SensorConfig{}, 0.1);
  // Circle of radius 1 at (1.05, 0): boundary 0.05 m from the robot centre, penetration 0.05.
  std::vector<ObstacleGeometry> obstacles{{ObstacleShape::kCircle, {1.05, 0.0}, 1.0}};
  sensor.SetObstacles(obstacles);
  EdgeReading r = sensor.Sense(Pose2{0.0, 0.0, 0.0});
  EXPECT_NEAR(r.rows(9, 2), 0.05, 1e-9);
  EXPECT_NEAR(r.rows(9, 0), 0.05, 1e-9);
  // Centre 0.3 m inside the circle: d = -0.3; the nearest boundary point is (-0.3, 0), behind.
  obstacles[0].center = {0.7, 0.0};
  sensor.SetObstacles(obstacles);
  r = sensor.Sense(Pose2{0.0, 0.0, 0.0});
  EXPECT_NEAR(r.rows(9, 2), -0.3, 1e-9);
  EXPECT_NEAR(r.rows(9, 0), -0.3, 1e-9);
  EXPECT_NEAR(r.rows(9, 1), 0.0, 1e-9);
}

TEST(EdgeSensor, TruncatesToNearestAndHonoursRangeAndRows) {
  SensorConfig config;
  config.max_rows = 4;
  config.range = 3.0;
  config.pad_distance = 7.5;
  EdgeSensor sensor(config, 0.1);
  std::vector<ObstacleGeometry> obstacles;
  for (int i = 0; i < 6; ++i) {  // centres 1..6 m along +x, radius 0.25: d = i + 1 - 0.25
    obstacles.push_back({ObstacleShape::kCircle, {i + 1.0, 0.0}, 0.25});
  }
  sensor.SetObstacles(obstacles);
  const EdgeReading r = sensor.Sense(Pose2{0.0, 0.0, 0.0});
  ASSERT_EQ(r.rows.rows(), 4);
  // In range (d <= 3): 0.75, 1.75, 2.75 -> three rows, nearest last, one padding row first.
  EXPECT_EQ(r.num_present, 3);
  EXPECT_EQ(r.rows(0, 2), 7.5);
  EXPECT_NEAR(r.rows(1, 2), 2.75, 1e-9);
  EXPECT_NEAR(r.rows(2, 2), 1.75, 1e-9);
  EXPECT_NEAR(r.rows(3, 2), 0.75, 1e-9);
  EXPECT_NEAR(r.d_min, 0.75, 1e-9);

  // Unlimited range, 4 rows: the 4 nearest of 6 are kept.
  config.range = std::numeric_limits<double>::infinity();
  EdgeSensor all(config, 0.1);
  all.SetObstacles(obstacles);
  const EdgeReading a = all.Sense(Pose2{0.0, 0.0, 0.0});
  EXPECT_EQ(a.num_present, 4);
  EXPECT_NEAR(a.rows(0, 2), 3.75, 1e-9);
  EXPECT_NEAR(a.rows(3, 2), 0.75, 1e-9);
}

TEST(EdgeSensor, NoObstaclesIsAllPaddingAndInfiniteDmin) {
  EdgeSensor sensor(SensorConfig{}, 0.1);
  const EdgeReading r = sensor.Sense(Pose2{1.0, 2.0, 0.3});
  EXPECT_TRUE(std::isinf(r.d_min));
  EXPECT_EQ(r.num_present, 0);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(r.rows(i, 0), 0.0);
    EXPECT_EQ(r.rows(i, 2), 10.0);
  }
}

TEST(EdgeSensor, DminCountsObstaclesBeyondRange) {
  SensorConfig config;
  config.range = 0.5;
  EdgeSensor sensor(config, 0.1);
  const std::vector<ObstacleGeometry> obstacles{{ObstacleShape::kCircle, {2.0, 0.0}, 0.5}};
  sensor.SetObstacles(obstacles);
  const EdgeReading r = sensor.Sense(Pose2{});
  EXPECT_EQ(r.num_present, 0);
  EXPECT_NEAR(r.d_min, 1.5, 1e-9);
}

}  // namespace
}  // namespace rlnav
