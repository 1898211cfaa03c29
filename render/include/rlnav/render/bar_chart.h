#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace rlnav::render {

/// One bar: a label (an algorithm) and its value.
struct Bar {
  std::string label;   ///< Category label under the bar, e.g. "SAC".
  double value = 0.0;  ///< Bar height in the metric's unit; finite.
};

/// One metric compared across categories, drawn as one panel (Fig. 5.5 (a), (b)).
struct BarMetric {
  std::string name;       ///< Panel title, e.g. "Average settling time".
  std::string unit;       ///< Unit for the value axis, e.g. "s"; empty if dimensionless.
  std::vector<Bar> bars;  ///< At least one bar.
};

/// A bar chart of one or more metrics side by side.
struct BarChart {
  std::string title;               ///< Figure title; empty for none.
  std::vector<BarMetric> metrics;  ///< At least one metric.
};

/// Parses "label=value,label=value,..." (as the CLI passes it) into bars. Throws
/// std::invalid_argument naming the malformed item.
std::vector<Bar> ParseBars(std::string_view spec);

}  // namespace rlnav::render
