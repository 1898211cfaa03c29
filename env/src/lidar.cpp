#include "rlnav/env/lidar.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "rlnav/env/schema.h"
#include "rlnav/env/world.h"

namespace rlnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

void ValidateLidar(const LidarConfig& config) {
  ValidateConfig(config, "lidar.");
}

namespace {

// The ray from the origin along unit `d` against a circle of radius r whose centre is at -m from
// the origin (m = origin - centre, |m| = norm), in forms that do not cancel: the squared distance
// of the centre from the ray's line is |m_perp|^2, so the half chord is sqrt(r^2 - |m_perp|^2),
// and the nearer root is c0 / (-b + half chord) with c0 = (|m| - r)(|m| + r).
double CircleHit(const Eigen::Vector2d& m, double norm, double r, const Eigen::Vector2d& d) {
  if (norm <= r) return 0.0;  // the ray starts inside (or on) the circle
  const double b = m.dot(d);
  if (b >= 0.0) return kInf;  // pointing away from a circle it is outside of
  const Eigen::Vector2d perpendicular = m - b * d;
  const double disc = r * r - perpendicular.squaredNorm();
  if (disc < 0.0) return kInf;
  return (norm - r) * (norm + r) / (-b + std::sqrt(disc));
}

// The slab test in a box's frame: origin `o` and direction `d` in that frame, half extents `h`.
double BoxHit(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Eigen::Vector2d& h) {
  double enter = -kInf, leave = kInf;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return kInf;  // parallel to the slab and outside it
      continue;
    }
    double t0 = (-h[k] - o[k]) / d[k], t1 = (h[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
  }
  if (leave < enter || leave < 0.0) return kInf;
  return std::max(enter, 0.0);  // 0 from inside
}

// One shape of a scan, with what does not change from ray to ray.
struct Shape {
  bool circle = true;
  Eigen::Vector2d m{0.0, 0.0};  ///< circle: origin - centre; box: the origin in the box frame
  double norm = 0.0;            ///< circle: |m|
  double r = 0.0;               ///< circle radius
  double c = 1.0, s = 0.0;      ///< box: cos and sin of its yaw
  Eigen::Vector2d h{0.0, 0.0};  ///< box half extents
};

Shape CircleShape(const Eigen::Vector2d& origin, const Eigen::Vector2d& center, double radius) {
  Shape shape;
  shape.m = origin - center;
  shape.norm = shape.m.norm();
  shape.r = radius;
  return shape;
}

Shape BoxShape(const Eigen::Vector2d& origin, const Eigen::Vector2d& center,
               const Eigen::Vector2d& size, double yaw) {
  Shape shape;
  shape.circle = false;
  shape.c = std::cos(yaw);
  shape.s = std::sin(yaw);
  const Eigen::Vector2d rel = origin - center;
  shape.m = {shape.c * rel.x() + shape.s * rel.y(), -shape.s * rel.x() + shape.c * rel.y()};
  shape.h = 0.5 * size;
  return shape;
}

double Hit(const Shape& shape, const Eigen::Vector2d& d) {
  if (shape.circle) return CircleHit(shape.m, shape.norm, shape.r, d);
  return BoxHit(shape.m, {shape.c * d.x() + shape.s * d.y(), -shape.s * d.x() + shape.c * d.y()},
                shape.h);
}

}  // namespace

double RayCircle(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                 const Eigen::Vector2d& center, double radius) {
  return Hit(CircleShape(origin, center, radius), direction);
}

double RayBox(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
              const Eigen::Vector2d& center, const Eigen::Vector2d& size, double yaw) {
  return Hit(BoxShape(origin, center, size, yaw), direction);
}

void CastLidar(const World& world, int robot, const LidarConfig& config, LidarScan* out) {
  if (robot < 0 || robot >= world.num_robots()) {
    throw std::invalid_argument("CastLidar: robot " + std::to_string(robot) +
                                " outside the world's " + std::to_string(world.num_robots()) +
                                " robots");
  }
  const WorldConfig& wc = world.config();
  const RobotState self = world.robot_state(robot);
  const Eigen::Vector2d origin(self.x, self.y);
  // The shapes at this step, once per scan: each obstacle at its current centre, the other
  // robots' discs. At most kMaxWorldObstacles + kMaxWorldRobots of them: on the stack.
  std::array<Shape, kMaxWorldObstacles + kMaxWorldRobots> shapes;
  std::size_t count = 0;
  for (int j = 0; j < world.num_obstacles() && count < shapes.size(); ++j) {
    const ObstacleConfig& o = wc.obstacles[static_cast<std::size_t>(j)];
    const Eigen::Vector2d center = world.obstacle_state(j).center;
    shapes[count++] = o.shape == ObstacleShape::kCircle ? CircleShape(origin, center, o.radius)
                                                        : BoxShape(origin, center, o.size, o.yaw);
  }
  for (int k = 0; k < world.num_robots() && count < shapes.size(); ++k) {
    if (k == robot) continue;
    const RobotState other = world.robot_state(k);
    shapes[count++] =
        CircleShape(origin, {other.x, other.y}, wc.robots[static_cast<std::size_t>(k)].radius);
  }
  out->ranges.resize(static_cast<std::size_t>(config.rays));
  const double increment = config.increment();
  for (int i = 0; i < config.rays; ++i) {
    const double angle = self.theta + config.angle_min + i * increment;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    double nearest = kInf;
    for (std::size_t j = 0; j < count; ++j)
      nearest = std::min(nearest, Hit(shapes[j], direction));
    out->ranges[static_cast<std::size_t>(i)] =
        std::clamp(nearest, config.range_min, config.range_max);
  }
}

void CastLidar(const World& world, int robot, const LidarConfig& config, std::mt19937_64& rng,
               LidarScan* out) {
  CastLidar(world, robot, config, out);
  std::bernoulli_distribution drop(config.dropout);
  std::normal_distribution<double> noise(0.0, config.noise_std);
  for (double& r : out->ranges) {
    // Both draws for every ray, whatever the outcome, so that a scan's draws do not depend on the
    // ranges (the same seed gives the same noise in another world).
    const bool dropped = config.dropout > 0.0 && drop(rng);
    const double e = config.noise_std > 0.0 ? noise(rng) : 0.0;
    if (dropped) {
      r = config.range_max;
      continue;
    }
    r = std::clamp(r + e, config.range_min, config.range_max);
    if (config.quantization > 0.0) {
      r = std::clamp(std::round(r / config.quantization) * config.quantization, config.range_min,
                     config.range_max);
    }
  }
}

}  // namespace rlnav
