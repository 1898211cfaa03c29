// The edge-distance sensor that builds the encoder input (SPEC §4, Eq. 3.11).
#pragma once

#include <memory>
#include <span>

#include <Eigen/Core>

#include "rlnav/env/config.h"

namespace rlnav {

/// The instantaneous geometry of one obstacle as the sensor sees it.
struct ObstacleGeometry {
  ObstacleShape shape = ObstacleShape::kCircle;
  Eigen::Vector2d center{0.0, 0.0};  ///< m, world frame
  double radius = 0.5;               ///< m, circles
  Eigen::Vector2d size{1.0, 1.0};    ///< m, box width and height
  double yaw = 0.0;                  ///< rad, box orientation
};

/// Returns the geometry of `obstacle` placed at `center`.
ObstacleGeometry GeometryOf(const ObstacleConfig& obstacle, const Eigen::Vector2d& center);

/// (max_rows x 3) rows [dx, dy, d] in metres, sorted by d descending: the nearest obstacle is the
/// LAST row, padding rows [0, 0, pad_distance] come first. (dx, dy) is the vector from the robot
/// centre to the nearest point of the obstacle boundary in the robot frame, d its signed length
/// (negative when the robot centre lies inside the obstacle).
using EdgeMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// One sensor reading.
struct EdgeReading {
  EdgeMatrix rows;  ///< (max_rows x 3), see EdgeMatrix
  /// m, smallest d over all obstacles (not only the rows kept, and ignoring the range);
  /// +infinity when there are none.
  double d_min = 0.0;
  int num_present = 0;  ///< obstacle rows (the others are padding)
};

/// Edge distances between a robot disc and a set of obstacles, computed with FCL. Holds FCL shapes
/// built once per obstacle set, so that `Sense` does not allocate.
class EdgeSensor {
 public:
  /// `robot_radius` in metres (> 0).
  EdgeSensor(const SensorConfig& config, double robot_radius);
  ~EdgeSensor();
  EdgeSensor(EdgeSensor&&) noexcept;
  EdgeSensor& operator=(EdgeSensor&&) noexcept;

  /// Replaces the obstacle set (allocates; call at reset, not per step).
  void SetObstacles(std::span<const ObstacleGeometry> obstacles);
  /// Moves obstacle `i` to `center` (m, world frame). Does not allocate.
  void SetCenter(int i, const Eigen::Vector2d& center);
  int num_obstacles() const;
  const SensorConfig& config() const;

  /// Reads the sensor for a robot at `pose`. `out->rows` is resized on first use only.
  void Sense(const Pose2& pose, EdgeReading* out) const;
  /// Convenience: returns a fresh reading.
  EdgeReading Sense(const Pose2& pose) const;

  /// Signed centre-to-boundary distance d (m) and the world-frame vector to the nearest boundary
  /// point, for obstacle `i` and a robot centred at `position`.
  double EdgeDistance(int i, const Eigen::Vector2d& position, Eigen::Vector2d* to_boundary) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
