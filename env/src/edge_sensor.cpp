#include "rlnav/env/edge_sensor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>

namespace rlnav {
namespace {

// Obstacles are prisms extruded along z, far taller than any planar penetration, so the nearest
// boundary point of a robot centred at z = 0 always lies on a side face, never on a cap.
constexpr double kPrismHeight = 1000.0;

}  // namespace

ObstacleGeometry GeometryOf(const ObstacleConfig& o, const Eigen::Vector2d& center) {
  return ObstacleGeometry{o.shape, center, o.radius, o.size, o.yaw};
}

struct EdgeSensor::Impl {
  struct Entry {
    ObstacleShape shape;
    fcl::Cylinderd cylinder{1.0, kPrismHeight};
    fcl::Boxd box{1.0, 1.0, kPrismHeight};
    fcl::Transform3d tf = fcl::Transform3d::Identity();
  };

  SensorConfig config;
  // The robot is an FCL sphere of the disc's radius centred in the plane z = 0: its section by that
  // plane is the disc, and FCL has exact sphere-box and sphere-cylinder algorithms (distance and
  // penetration) where a cylinder-cylinder query would go through GJK/EPA.
  fcl::Sphered robot;
  fcl::detail::GJKSolver_libccd<double> solver;
  std::vector<Entry> entries;
  // Scratch, sized by SetObstacles so that Sense does not allocate.
  mutable std::vector<fcl::ContactPoint<double>> contacts;
  mutable std::vector<double> distance;
  mutable std::vector<Eigen::Vector2d> to_boundary;
  mutable std::vector<int> order;

  Impl(const SensorConfig& c, double radius) : config(c), robot(radius) { contacts.reserve(8); }

  template <typename Shape>
  double Query(const Shape& shape, const fcl::Transform3d& tf, const Eigen::Vector2d& position,
               Eigen::Vector2d* vec) const {
    fcl::Transform3d robot_tf = fcl::Transform3d::Identity();
    robot_tf.translation() << position.x(), position.y(), 0.0;
    double dist = 0.0;
    fcl::Vector3d p_robot;
    fcl::Vector3d p_obstacle;
    if (solver.shapeDistance(robot, robot_tf, shape, tf, &dist, &p_robot, &p_obstacle) &&
        dist > 0.0) {
      // Separated: the obstacle's nearest point is also the nearest to the robot centre.
      const double d = dist + robot.radius;
      const Eigen::Vector2d diff(p_obstacle.x() - position.x(), p_obstacle.y() - position.y());
      const double n = diff.norm();
      *vec = n > 0.0 ? Eigen::Vector2d(diff * (d / n)) : Eigen::Vector2d::Zero();
      return d;
    }
    // Touching or overlapping: d = r - penetration depth, along the contact normal (which points
    // from the robot into the obstacle).
    contacts.clear();
    if (!solver.shapeIntersect(robot, robot_tf, shape, tf, &contacts) || contacts.empty()) {
      // Exactly tangent: distance zero.
      const Eigen::Vector2d diff(p_obstacle.x() - position.x(), p_obstacle.y() - position.y());
      *vec = diff;
      return robot.radius;
    }
    const fcl::ContactPoint<double>& c = contacts.front();
    const double d = robot.radius - c.penetration_depth;
    Eigen::Vector2d normal(c.normal.x(), c.normal.y());
    const double n = normal.norm();
    if (n > 0.0) normal /= n;
    *vec = normal * d;
    return d;
  }

  double EdgeDistance(int i, const Eigen::Vector2d& position, Eigen::Vector2d* vec) const {
    const Entry& e = entries[static_cast<std::size_t>(i)];
    return e.shape == ObstacleShape::kCircle ? Query(e.cylinder, e.tf, position, vec)
                                             : Query(e.box, e.tf, position, vec);
  }
};

EdgeSensor::EdgeSensor(const SensorConfig& config, double robot_radius)
    : impl_(std::make_unique<Impl>(config, robot_radius)) {
  if (!(robot_radius > 0.0 && std::isfinite(robot_radius))) {
    throw std::invalid_argument("EdgeSensor: robot radius: expected a finite value > 0, got " +
                                std::to_string(robot_radius));
  }
  if (config.max_rows < 1) {
    throw std::invalid_argument("sensor.max_rows: expected an integer >= 1, got " +
                                std::to_string(config.max_rows));
  }
}

EdgeSensor::~EdgeSensor() = default;
EdgeSensor::EdgeSensor(EdgeSensor&&) noexcept = default;
EdgeSensor& EdgeSensor::operator=(EdgeSensor&&) noexcept = default;

void EdgeSensor::SetObstacles(std::span<const ObstacleGeometry> obstacles) {
  impl_->entries.clear();
  impl_->entries.reserve(obstacles.size());
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const ObstacleGeometry& g = obstacles[i];
    Impl::Entry e;
    e.shape = g.shape;
    if (g.shape == ObstacleShape::kCircle) {
      if (!(g.radius > 0.0)) {
        throw std::invalid_argument("obstacles[" + std::to_string(i) +
                                    "].radius: expected > 0, got " + std::to_string(g.radius));
      }
      e.cylinder = fcl::Cylinderd(g.radius, kPrismHeight);
    } else {
      if (!(g.size.x() > 0.0 && g.size.y() > 0.0)) {
        throw std::invalid_argument("obstacles[" + std::to_string(i) +
                                    "].size: expected both sides > 0");
      }
      e.box = fcl::Boxd(g.size.x(), g.size.y(), kPrismHeight);
      e.tf.linear() = Eigen::AngleAxisd(g.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    e.tf.translation() << g.center.x(), g.center.y(), 0.0;
    impl_->entries.push_back(e);
  }
  const std::size_t n = obstacles.size();
  impl_->distance.assign(n, 0.0);
  impl_->to_boundary.assign(n, Eigen::Vector2d::Zero());
  impl_->order.assign(n, 0);
}

void EdgeSensor::SetCenter(int i, const Eigen::Vector2d& center) {
  impl_->entries[static_cast<std::size_t>(i)].tf.translation() << center.x(), center.y(), 0.0;
}

int EdgeSensor::num_obstacles() const {
  return static_cast<int>(impl_->entries.size());
}
const SensorConfig& EdgeSensor::config() const {
  return impl_->config;
}

double EdgeSensor::EdgeDistance(int i, const Eigen::Vector2d& position,
                                Eigen::Vector2d* to_boundary) const {
  if (i < 0 || i >= num_obstacles()) {
    throw std::invalid_argument("EdgeSensor::EdgeDistance: obstacle index " + std::to_string(i) +
                                " out of range [0, " + std::to_string(num_obstacles()) + ")");
  }
  return impl_->EdgeDistance(i, position, to_boundary);
}

void EdgeSensor::Sense(const Pose2& pose, EdgeReading* out) const {
  const Impl& m = *impl_;
  const int rows = m.config.max_rows;
  if (out->rows.rows() != rows) out->rows.resize(rows, 3);
  const Eigen::Vector2d position(pose.x, pose.y);
  const int n = num_obstacles();
  double d_min = std::numeric_limits<double>::infinity();
  int present = 0;
  for (int i = 0; i < n; ++i) {
    const double d = m.EdgeDistance(i, position, &m.to_boundary[static_cast<std::size_t>(i)]);
    m.distance[static_cast<std::size_t>(i)] = d;
    d_min = std::min(d_min, d);
    if (d <= m.config.range) m.order[static_cast<std::size_t>(present++)] = i;
  }
  // Keep the `rows` nearest present obstacles, nearest first; ties broken by index.
  const int kept = std::min(present, rows);
  auto nearer = [&m](int a, int b) {
    const double da = m.distance[static_cast<std::size_t>(a)];
    const double db = m.distance[static_cast<std::size_t>(b)];
    return da < db || (da == db && a < b);
  };
  std::partial_sort(m.order.begin(), m.order.begin() + kept, m.order.begin() + present, nearer);

  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const int pad = rows - kept;
  for (int r = 0; r < pad; ++r)
    out->rows.row(r) << 0.0, 0.0, m.config.pad_distance;
  for (int j = 0; j < kept; ++j) {
    const int i = m.order[static_cast<std::size_t>(j)];
    const Eigen::Vector2d& w = m.to_boundary[static_cast<std::size_t>(i)];
    // R(theta)^T w: the world vector in the robot frame (Eq. 3.16's rotation).
    out->rows.row(rows - 1 - j) << c * w.x() + s * w.y(), -s * w.x() + c * w.y(),
        m.distance[static_cast<std::size_t>(i)];
  }
  out->d_min = d_min;
  out->num_present = kept;
}

EdgeReading EdgeSensor::Sense(const Pose2& pose) const {
  EdgeReading r;
  Sense(pose, &r);
  return r;
}

}  // namespace rlnav
