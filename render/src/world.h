#pragma once

// Internal pieces of the world view shared by the trajectory plot and the episode video.

#include <limits>
#include <vector>

#include "axes.h"
#include "canvas.h"
#include "rlnav/render/scene.h"

namespace rlnav::render::internal {

/// Where the workspace, its axes and the legend go in a figure of the metrics' size.
struct WorldLayout {
  AxisMap map;        // workspace -> full-canvas pixels
  AxisSpec x, y;      // ticks, grid and titles
  LegendSize legend;  // legend size
  double legend_x = 0.0, legend_y = 0.0;
};

/// Lays out an equal-aspect workspace view with a legend to its right below `top` pixels.
WorldLayout LayoutWorld(const Scene& scene, const std::vector<LegendItem>& legend, int width,
                        int height, double top, const Metrics& m);

/// A canvas restricted to the plot area (drawing is clipped to it) and the map into it.
struct ClippedView {
  Canvas canvas;
  AxisMap map;
};
ClippedView ClipTo(Canvas& canvas, const AxisMap& map);

/// Outline (and fill, unless `fill` is null) of `o` with its centre moved to `centre`.
void DrawObstacle(Canvas& canvas, const AxisMap& map, const Obstacle& o,
                  const Eigen::Vector2d& centre, Color outline, const Color* fill, double width,
                  const DashPattern& dashes);

/// Pixel polyline of the positions of `r` with time <= `t_end` and >= `t_begin`.
std::vector<Eigen::Vector2d> PathPixels(const AxisMap& map, const RobotSeries& r,
                                        double t_begin = -std::numeric_limits<double>::infinity(),
                                        double t_end = std::numeric_limits<double>::infinity());

/// Dash-dotted paths of the moving obstacles.
void DrawObstaclePaths(Canvas& canvas, const AxisMap& map, const Scene& scene, const Style& style,
                       const Metrics& m);

/// Goal crosses.
void DrawGoals(Canvas& canvas, const AxisMap& map, const Scene& scene, const Style& style,
               const Metrics& m);

/// A robot disc of the scene's radius (at least a few pixels) with a heading line.
void DrawRobot(Canvas& canvas, const AxisMap& map, const Eigen::Vector3d& pose, double radius,
               Color color, Color fill, const Metrics& m);

}  // namespace rlnav::render::internal
