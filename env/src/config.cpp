#include "rlnav/env/config.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "rlnav/env/schema.h"
#include "rlnav/io/text.h"

namespace rlnav {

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
  ValidateConfig(config);
}

Eigen::Vector2d BoundingHalfExtent(const ObstacleConfig& o) {
  if (o.shape == ObstacleShape::kCircle) return {o.radius, o.radius};
  const double c = std::abs(std::cos(o.yaw));
  const double s = std::abs(std::sin(o.yaw));
  return {0.5 * (c * o.size.x() + s * o.size.y()), 0.5 * (s * o.size.x() + c * o.size.y())};
}

std::string QuotedName(const std::string& name) {
  return QuoteExcerpt(name);
}

}  // namespace rlnav
