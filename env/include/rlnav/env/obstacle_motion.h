// Closed-form obstacle motion laws (SPEC §3). A World evaluates these at every substep, so an
// obstacle's position never drifts and tests can compare against the same formulas.
#pragma once

#include <Eigen/Core>

#include "rlnav/env/config.h"

namespace rlnav {

/// Position and velocity of an obstacle centre at one instant.
struct ObstacleKinematics {
  Eigen::Vector2d center{0.0, 0.0};    ///< m, world frame
  Eigen::Vector2d velocity{0.0, 0.0};  ///< m/s, world frame
};

/// Half-extent (m) of the obstacle's axis-aligned bounding box along x and y: what `bounce` keeps
/// inside the workspace.
Eigen::Vector2d ObstacleHalfExtent(const ObstacleConfig& obstacle);

/// Centre and velocity of `obstacle` at time `t` (s) since the start of the episode.
/// `bounce` reflects the AABB of the shape at the workspace bounds `workspace.half_extent`;
/// `waypoints` runs the closed polygon centre -> waypoints[0] -> ... -> waypoints[n-1] -> centre at
/// `speed`, and stays at the centre when the polygon has zero length or the speed is zero.
ObstacleKinematics ObstacleAt(const ObstacleConfig& obstacle, const WorkspaceConfig& workspace,
                              double t);

}  // namespace rlnav
