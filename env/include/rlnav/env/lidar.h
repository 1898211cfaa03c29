// A 2-D range sensor (lidar) in ROS `sensor_msgs/LaserScan` terms, cast in closed form against the
// world's own shapes: circles, rotated boxes and the other robots' discs, at the poses of the
// current step (docs/sensors.md). Noise, dropout and quantisation are drawn from a generator the
// caller seeds (the episode seed), so a scan is reproducible.
#pragma once

#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/range.h"

namespace rlnav {

class World;

/// The most rays a scan may have.
inline constexpr int kMaxLidarRays = 4096;
/// The farthest a ray may reach, m (ten times the largest workspace side of the built-in worlds).
inline constexpr double kMaxLidarRange = 1000.0;

struct LidarConfig {
  int rays = 64;
  /// rad, relative to the robot's heading; ray i points at heading + angle_min + i * increment(),
  /// both ends included (LaserScan's angle_min, angle_max). The default is the full circle.
  double angle_min = -std::numbers::pi;
  double angle_max = std::numbers::pi - 2.0 * std::numbers::pi / 64.0;
  double range_min = 0.0;     ///< m, a nearer hit reads range_min
  double range_max = 10.0;    ///< m, a ray that hits nothing within it reads range_max
  double noise_std = 0.0;     ///< m, Gaussian noise on each ray (clamped to [range_min, range_max])
  double dropout = 0.0;       ///< probability that a ray reads range_max (no return)
  double quantization = 0.0;  ///< m, ranges rounded to multiples of this (0: none)

  /// rad between neighbouring rays (0 for one ray).
  double increment() const { return rays > 1 ? (angle_max - angle_min) / (rays - 1) : 0.0; }

  template <class Archive>
  void Serialize(Archive* a) {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    a->Visit("rays", &rays, IntRange::Between(1, kMaxLidarRays));
    a->Visit("angle_min", &angle_min, Range::Closed(-kTwoPi, kTwoPi, "rad"));
    a->Visit("angle_max", &angle_max, Range::Closed(-kTwoPi, kTwoPi, "rad"));
    a->Visit("range_min", &range_min, Range::Closed(0.0, kMaxLidarRange, "m"));
    a->Visit("range_max", &range_max, Range{0.0, kMaxLidarRange, true, false, true, "m", {}});
    a->Visit("noise_std", &noise_std, Range::Closed(0.0, kMaxLidarRange, "m"));
    a->Visit("dropout", &dropout, Range::Closed(0.0, 1.0));
    a->Visit("quantization", &quantization, Range::Closed(0.0, kMaxLidarRange, "m"));
    a->Rule("angle_max", rays == 1 ? angle_max == angle_min : angle_max > angle_min,
            rays == 1 ? "angle_min for a single ray" : "a value > angle_min", angle_max);
    a->Rule("angle_max", angle_max - angle_min <= kTwoPi, "a field of view of at most 2 pi",
            angle_max - angle_min);
    a->Rule("range_max", range_max > range_min, "a value > range_min", range_max);
  }
};

/// Checks `config` (the rules of LidarConfig::Serialize) and throws std::invalid_argument naming
/// the first setting that breaks one ("lidar.rays: expected 1 to 4096, got 0").
void ValidateLidar(const LidarConfig& config);

/// One scan: `ranges[i]` along ray i, m.
struct LidarScan {
  std::vector<double> ranges;
};

/// The exact distance (no noise) from the centre of robot `robot` of `world` along each ray of
/// `config` to the first circle, box or other robot's disc it meets, at the world's current poses,
/// clamped to [range_min, range_max]; range_max where it meets nothing. A ray that starts inside
/// a shape reads range_min. Writes into `out` (sized config.rays; no allocation once it is).
void CastLidar(const World& world, int robot, const LidarConfig& config, LidarScan* out);

/// CastLidar with the config's noise: each ray drops out (reads range_max) with probability
/// `dropout`, else gets N(0, noise_std^2) added, is clamped and quantised. `rng` is the caller's
/// (seeded from the episode seed for reproducible scans).
void CastLidar(const World& world, int robot, const LidarConfig& config, std::mt19937_64& rng,
               LidarScan* out);

/// The first hit along the ray from `origin` in direction `direction` (unit) with a circle of
/// `radius` at `center`: its distance, +inf if none (0 from inside). For tests and CastLidar.
double RayCircle(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
                 const Eigen::Vector2d& center, double radius);
/// The same with a box of `size` (width along its local x, height along its local y) rotated by
/// `yaw` about `center`.
double RayBox(const Eigen::Vector2d& origin, const Eigen::Vector2d& direction,
              const Eigen::Vector2d& center, const Eigen::Vector2d& size, double yaw);

}  // namespace rlnav
