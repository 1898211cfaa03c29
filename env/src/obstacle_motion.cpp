#include "rlnav/env/obstacle_motion.h"

#include <cmath>

namespace rlnav {
namespace {

// Triangle wave: a point moving at `v` from `p0` inside [lo, hi], reflected at both ends.
void Reflect(double p0, double v, double lo, double hi, double t, double* p, double* vel) {
  const double span = hi - lo;
  if (span <= 0.0) {
    *p = 0.5 * (lo + hi);
    *vel = 0.0;
    return;
  }
  const double period = 2.0 * span;
  const double u = (p0 - lo) + v * t;
  const double m = u - period * std::floor(u / period);  // [0, period)
  if (m <= span) {
    *p = lo + m;
    *vel = v;
  } else {
    *p = lo + (period - m);
    *vel = -v;
  }
}

}  // namespace

Eigen::Vector2d ObstacleHalfExtent(const ObstacleConfig& o) {
  if (o.shape == ObstacleShape::kCircle) return {o.radius, o.radius};
  const double c = std::abs(std::cos(o.yaw));
  const double s = std::abs(std::sin(o.yaw));
  return {0.5 * (c * o.size.x() + s * o.size.y()), 0.5 * (s * o.size.x() + c * o.size.y())};
}

ObstacleKinematics ObstacleAt(const ObstacleConfig& o, const WorkspaceConfig& workspace, double t) {
  ObstacleKinematics k;
  switch (o.motion) {
    case ObstacleMotion::kStatic:
      k.center = o.center;
      break;
    case ObstacleMotion::kLinear:
      k.center = o.center + o.velocity * t;
      k.velocity = o.velocity;
      break;
    case ObstacleMotion::kBounce: {
      const Eigen::Vector2d e = ObstacleHalfExtent(o);
      const Eigen::Vector2d h = workspace.half_extent;
      Reflect(o.center.x(), o.velocity.x(), -h.x() + e.x(), h.x() - e.x(), t, &k.center.x(),
              &k.velocity.x());
      Reflect(o.center.y(), o.velocity.y(), -h.y() + e.y(), h.y() - e.y(), t, &k.center.y(),
              &k.velocity.y());
      break;
    }
    case ObstacleMotion::kWaypoints: {
      // Closed polygon: centre, waypoints..., back to the centre.
      const std::size_t n = o.waypoints.size() + 1;
      auto vertex = [&](std::size_t i) -> const Eigen::Vector2d& {
        return i % n == 0 ? o.center : o.waypoints[i % n - 1];
      };
      double perimeter = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        perimeter += (vertex(i + 1) - vertex(i)).norm();
      if (perimeter <= 0.0 || o.speed <= 0.0) {
        k.center = o.center;
        break;
      }
      const double travelled = o.speed * t;
      double s = travelled - perimeter * std::floor(travelled / perimeter);
      for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d seg = vertex(i + 1) - vertex(i);
        const double len = seg.norm();
        if (s <= len || i + 1 == n) {
          if (len > 0.0) {
            const double f = std::min(s / len, 1.0);
            k.center = vertex(i) + f * seg;
            k.velocity = seg * (o.speed / len);
          } else {
            k.center = vertex(i);
          }
          break;
        }
        s -= len;
      }
      break;
    }
  }
  return k;
}

}  // namespace rlnav
