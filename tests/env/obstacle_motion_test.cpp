#include "rlnav/env/obstacle_motion.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

TEST(ObstacleAt, StaticNeverMoves) {
  ObstacleConfig o;
  o.center = {1.5, -2.0};
  const ObstacleKinematics k = ObstacleAt(o, WorkspaceConfig{}, 123.4);
  EXPECT_EQ(k.center, Eigen::Vector2d(1.5, -2.0));
  EXPECT_EQ(k.velocity, Eigen::Vector2d(0.0, 0.0));
}

TEST(ObstacleAt, LinearIsCentrePlusVelocityTimesTime) {
  ObstacleConfig o;  // Table 4.7, obstacle 1
  o.center = {-4.0, 2.0};
  o.radius = 0.75;
  o.motion = ObstacleMotion::kLinear;
  o.velocity = {0.5, 0.0};
  const ObstacleKinematics k = ObstacleAt(o, WorkspaceConfig{}, 30.0);
  EXPECT_DOUBLE_EQ(k.center.x(), 11.0);  // linear motion ignores the bounds
  EXPECT_DOUBLE_EQ(k.center.y(), 2.0);
  EXPECT_EQ(k.velocity, Eigen::Vector2d(0.5, 0.0));
}

TEST(ObstacleAt, BounceReflectsAtTheBounds) {
  // Workspace +-10, radius 1: the centre lives in [-9, 9]. Start at 8 moving +2 m/s.
  ObstacleConfig o;
  o.center = {8.0, 0.0};
  o.radius = 1.0;
  o.motion = ObstacleMotion::kBounce;
  o.velocity = {2.0, -1.0};
  const WorkspaceConfig w;
  ObstacleKinematics k = ObstacleAt(o, w, 0.25);  // before the wall
  EXPECT_DOUBLE_EQ(k.center.x(), 8.5);
  EXPECT_DOUBLE_EQ(k.velocity.x(), 2.0);
  k = ObstacleAt(o, w, 1.0);  // hit x = 9 at t = 0.5, back 1 m
  EXPECT_DOUBLE_EQ(k.center.x(), 8.0);
  EXPECT_DOUBLE_EQ(k.velocity.x(), -2.0);
  k = ObstacleAt(o, w, 9.5);  // 9 -> -9 takes 9 s: at t = 9.5 it is at the far wall
  EXPECT_NEAR(k.center.x(), -9.0, 1e-12);
  k = ObstacleAt(o, w, 10.0);
  EXPECT_NEAR(k.center.x(), -8.0, 1e-12);
  EXPECT_DOUBLE_EQ(k.velocity.x(), 2.0);
  // y: from 0 at -1 m/s reaches -9 at t = 9 and is back at -8 at t = 10.
  EXPECT_NEAR(k.center.y(), -8.0, 1e-12);
  EXPECT_DOUBLE_EQ(k.velocity.y(), 1.0);
}

TEST(ObstacleAt, BounceUsesTheRotatedBoxExtent) {
  ObstacleConfig o;
  o.shape = ObstacleShape::kBox;
  o.size = {2.0, 1.0};
  o.yaw = std::numbers::pi / 2.0;  // AABB half-extents (0.5, 1.0)
  const Eigen::Vector2d e = ObstacleHalfExtent(o);
  EXPECT_NEAR(e.x(), 0.5, 1e-15);
  EXPECT_NEAR(e.y(), 1.0, 1e-15);
  o.motion = ObstacleMotion::kBounce;
  o.velocity = {1.0, 0.0};
  o.center = {9.0, 0.0};
  // Wall for the centre at 10 - 0.5 = 9.5: reached at t = 0.5, back at 9.0 at t = 1.
  EXPECT_NEAR(ObstacleAt(o, WorkspaceConfig{}, 1.0).center.x(), 9.0, 1e-12);
  EXPECT_NEAR(ObstacleAt(o, WorkspaceConfig{}, 0.5).center.x(), 9.5, 1e-12);
}

TEST(ObstacleAt, WaypointsPatrolTheClosedPolygon) {
  // Square 0 -> (2, 0) -> (2, 2) -> (0, 2) -> 0 at 1 m/s, perimeter 8 m.
  ObstacleConfig o;
  o.motion = ObstacleMotion::kWaypoints;
  o.waypoints = {{2.0, 0.0}, {2.0, 2.0}, {0.0, 2.0}};
  o.speed = 1.0;
  const WorkspaceConfig w;
  auto at = [&](double t) { return ObstacleAt(o, w, t); };
  EXPECT_TRUE(at(1.0).center.isApprox(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_TRUE(at(1.0).velocity.isApprox(Eigen::Vector2d(1.0, 0.0)));
  EXPECT_TRUE(at(3.0).center.isApprox(Eigen::Vector2d(2.0, 1.0)));
  EXPECT_TRUE(at(3.0).velocity.isApprox(Eigen::Vector2d(0.0, 1.0)));
  EXPECT_TRUE(at(5.5).center.isApprox(Eigen::Vector2d(0.5, 2.0)));
  EXPECT_TRUE(at(7.0).center.isApprox(Eigen::Vector2d(0.0, 1.0)));
  EXPECT_TRUE(at(7.0).velocity.isApprox(Eigen::Vector2d(0.0, -1.0)));
  EXPECT_LT((at(8.0 + 3.0).center - at(3.0).center).norm(), 1e-12);  // periodic
}

}  // namespace
}  // namespace rlnav
