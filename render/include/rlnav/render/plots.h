#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "rlnav/render/axis_map.h"
#include "rlnav/render/bar_chart.h"
#include "rlnav/render/image.h"
#include "rlnav/render/scene.h"
#include "rlnav/render/style.h"
#include "rlnav/render/training_log.h"

namespace rlnav::render {

/// A legend entry as drawn: its label, its colour and where its colour swatch lies.
struct LegendEntry {
  std::string label;  ///< Text shown.
  Color color;        ///< Colour of the swatch (the series colour).
  PixelRect swatch;   ///< Pixel rectangle of the swatch line.
};

/// A drawn figure with the geometry needed to find things in it.
struct Figure {
  Image image;                      ///< The pixels.
  std::vector<AxisMap> panels;      ///< Data-to-pixel map of every plot panel, in drawing order.
  std::vector<LegendEntry> legend;  ///< Legend entries, top to bottom (empty if no legend).
  PixelRect legend_box;             ///< Legend frame; outside every panel.
};

/// Colour of every series of `robots` in order: one palette hue per distinct group (first-seen
/// order), members of a group spread over lighter and darker shades of it.
std::vector<Color> SeriesColors(const std::vector<RobotSeries>& robots, const Style& style);

/// Draws a trajectory plot (Fig. 5.4, 5.8, 5.12, 5.16): workspace bounds, a metre grid, obstacles
/// at their start (dashed) and the dash-dotted paths of moving ones, each robot's trajectory with
/// start marker and heading arrows, the goal cross, snapshots, a title and a legend right of the
/// plot. Throws std::invalid_argument naming the offending field for bad input.
Figure DrawTrajectoryPlot(const Scene& scene, const Style& style = {});

/// Draws stacked time-series panels sharing one time axis. Throws std::invalid_argument for bad
/// input, including a panel no series has data for.
Figure DrawTimeSeries(const TimeSeriesPlot& plot, const Style& style = {});

/// Draws a training curve: raw reward (light), running average (dark), evaluation scores (markers),
/// Q0 and the dashed threshold, with a legend. Throws std::invalid_argument for bad input.
Figure DrawTrainingCurve(const TrainingLog& log, const Style& style = {});

/// Draws one bar panel per metric, side by side, with value labels. Throws std::invalid_argument
/// for bad input.
Figure DrawBarChart(const BarChart& chart, const Style& style = {});

}  // namespace rlnav::render
