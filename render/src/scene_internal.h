#pragma once

// Internal checks and interpolation over the plain input types of scene.h.

#include <string>

#include <Eigen/Core>

#include "rlnav/render/scene.h"

namespace rlnav::render::internal {

/// Throws std::invalid_argument naming `where` and the field if `r` is malformed: no samples,
/// mismatched optional lengths, decreasing times, non-finite values.
void ValidateSeries(const RobotSeries& r, const std::string& where);
/// Pose of `r` at time `t` (linear interpolation, heading along the shorter arc; held at the ends).
Eigen::Vector3d PoseAt(const RobotSeries& r, double t);
/// Earliest and latest time stamp over all robots.
Eigen::Vector2d TimeSpan(const Scene& scene);

}  // namespace rlnav::render::internal
