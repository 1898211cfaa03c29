#pragma once

#include <cstdint>
#include <vector>

namespace rlnav::render {

/// An 8-bit sRGB colour.
struct Color {
  std::uint8_t r = 0;  ///< Red, 0..255.
  std::uint8_t g = 0;  ///< Green, 0..255.
  std::uint8_t b = 0;  ///< Blue, 0..255.
  friend bool operator==(const Color&, const Color&) = default;
};

/// Ten distinguishable hues (blue, red, green, purple, orange, cyan, brown, pink, olive, grey).
std::vector<Color> DefaultPalette();

/// Look of every figure. All sizes are in pixels at `scale` = 1; the renderer multiplies each of
/// them by `scale`, so `scale` = 2 gives the same figure at twice the resolution (a DPI-like knob).
struct Style {
  int width_px = 1200;          ///< Figure width in pixels (before `scale`).
  int height_px = 900;          ///< Figure height in pixels (before `scale`).
  double scale = 1.0;           ///< DPI-like multiplier on every size below, > 0.
  double font_px = 15.0;        ///< Height of an upper-case letter in body text, pixels.
  double title_font_px = 19.0;  ///< Height of an upper-case letter in titles, pixels.
  double margin_px = 18.0;      ///< Empty border around the figure, pixels.
  double line_width_px = 2.0;   ///< Width of data lines (trajectories, curves), pixels.
  double axis_width_px = 1.5;   ///< Width of the plot frame, pixels.
  double grid_width_px = 1.0;   ///< Width of grid lines, pixels.
  double marker_px = 5.0;       ///< Radius of start and evaluation markers, pixels.
  double heading_interval_s =
      2.0;  ///< Time between heading arrows on a trajectory, seconds (0: none).
  double heading_arrow_px = 11.0;  ///< Length of a heading arrow, pixels.
  double dash_px = 9.0;            ///< Length of one dash in dashed outlines, pixels.
  double gap_px = 5.0;             ///< Gap between dashes, pixels.

  Color background{255, 255, 255};       ///< Figure background.
  Color plot_background{255, 255, 255};  ///< Background inside the plot frame.
  Color axis{40, 40, 40};                ///< Plot frame and tick marks.
  Color grid{226, 226, 226};             ///< Grid lines.
  Color text{30, 30, 30};                ///< Titles, labels and legend text.
  Color obstacle{90, 90, 90};            ///< Obstacle outlines.
  Color obstacle_fill{236, 236, 236};    ///< Obstacle interior at its start position.
  Color obstacle_path{120, 120, 120};    ///< Dash-dotted paths of moving obstacles.
  Color goal{0, 0, 0};                   ///< Goal cross.
  Color threshold{60, 60, 60};           ///< Dashed training threshold line.
  Color reward_raw{158, 202, 235};       ///< Raw episode reward (light blue, Fig. 5.1).
  Color running_average{16, 72, 150};    ///< Running average of the reward (dark blue).
  Color eval_score{214, 39, 40};         ///< Evaluation score markers (red).
  Color q0{230, 171, 2};                 ///< Critic estimate Q0 (yellow).

  /// Base hues of the series groups, used in order and repeated when exhausted. The members of one
  /// group (a leader and its followers) get lighter and darker shades of their group's hue.
  std::vector<Color> palette = DefaultPalette();
};

}  // namespace rlnav::render
