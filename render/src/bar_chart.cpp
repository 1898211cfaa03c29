#include "rlnav/render/bar_chart.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "axes.h"
#include "canvas.h"
#include "rlnav/io/text.h"
#include "rlnav/render/plots.h"
#include "world.h"

namespace rlnav::render {
namespace {

// Value label with three significant figures, e.g. 6.32, 14.99 -> "15.0", 217.4 -> "217".
std::string ValueLabel(double v) {
  const double a = std::abs(v);
  const int decimals = a >= 100 ? 0 : a >= 10 ? 1 : a >= 1 ? 2 : 3;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

std::vector<Bar> ParseBars(std::string_view spec) {
  std::vector<Bar> bars;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', start), spec.size());
    const std::string_view item = Trim(spec.substr(start, end - start));
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) {
      throw std::invalid_argument("bars: item '" + std::string(item) +
                                  "' is not of the form label=value");
    }
    const std::string_view label = Trim(item.substr(0, eq));
    const std::string_view num = Trim(item.substr(eq + 1));
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(num.data(), num.data() + num.size(), value);
    if (label.empty() || ec != std::errc() || ptr != num.data() + num.size() ||
        !std::isfinite(value)) {
      throw std::invalid_argument("bars: item '" + std::string(item) +
                                  "' needs a non-empty label and a finite number");
    }
    bars.push_back({std::string(label), value});
    start = end + 1;
  }
  return bars;
}

Figure DrawBarChart(const BarChart& chart, const Style& style) {
  const internal::Metrics m(style);
  if (chart.metrics.empty()) throw std::invalid_argument("BarChart.metrics is empty");
  // Colour per label, consistent across panels (first-seen order).
  std::map<std::string, Color> color_of;
  for (std::size_t k = 0; k < chart.metrics.size(); ++k) {
    const BarMetric& metric = chart.metrics[k];
    if (metric.bars.empty()) {
      throw std::invalid_argument("BarChart.metrics[" + std::to_string(k) + "] ('" + metric.name +
                                  "') has no bars");
    }
    for (std::size_t i = 0; i < metric.bars.size(); ++i) {
      internal::RequireFinite(metric.bars[i].value, "BarChart.metrics[" + std::to_string(k) +
                                                        "].bars[" + std::to_string(i) + "].value");
      if (!color_of.contains(metric.bars[i].label)) {
        const std::size_t n = color_of.size();
        color_of[metric.bars[i].label] = style.palette[n % style.palette.size()];
      }
    }
  }

  internal::Canvas canvas(m.width, m.height, style.background);
  Figure fig;
  const std::size_t n = chart.metrics.size();
  const double top = internal::TitleBand(chart.title, m) + m.margin + 2.2 * m.font;
  const double bottom = m.height - m.margin - (m.tick + 2 * m.pad + 1.4 * m.font);
  const double cell = (m.width - 2 * m.margin) / double(n);
  for (std::size_t k = 0; k < n; ++k) {
    const BarMetric& metric = chart.metrics[k];
    double lo = 0.0, hi = 0.0;
    for (const Bar& b : metric.bars) {
      lo = std::min(lo, b.value);
      hi = std::max(hi, b.value);
    }
    if (hi == lo) hi = lo + 1.0;
    // Headroom for the value labels above the bars.
    const double span = hi - lo;
    const internal::Range r{lo < 0 ? lo - 0.12 * span : 0.0, hi > 0 ? hi + 0.14 * span : 0.0};
    internal::AxisSpec x, y;
    x.labels = false;
    y.title = metric.unit.empty() ? std::string() : "[" + metric.unit + "]";
    y.step = internal::NiceStep(r.hi - r.lo, 7);
    y.ticks = internal::TicksIn(r.lo, r.hi, y.step);
    const double left =
        m.margin + k * cell + m.tick + 2 * m.pad + internal::TickLabelWidth(y, m) + 1.8 * m.font;
    const double right = m.margin + (k + 1) * cell - m.margin;
    if (right - left < 60 || bottom - top < 60) {
      throw std::invalid_argument("Style.width_px x height_px too small for " + std::to_string(n) +
                                  " bar panels");
    }
    const double nb = double(metric.bars.size());
    const AxisMap map(
        0.0, nb, r.lo, r.hi,
        {std::round(left), std::round(top), std::round(right - left), std::round(bottom - top)});
    internal::DrawPanelBackground(canvas, map, x, y, style, m, false);
    for (double t : y.ticks) {  // horizontal grid only
      const double py = map.ToPixel({0.0, t}).y();
      canvas.Line({map.area().x, py}, {map.area().x + map.area().width, py}, style.grid, m.grid);
    }
    const double zero = map.ToPixel({0.0, 0.0}).y();
    for (std::size_t i = 0; i < metric.bars.size(); ++i) {
      const Bar& b = metric.bars[i];
      const Eigen::Vector2d p0 = map.ToPixel({double(i) + 0.18, 0.0});
      const Eigen::Vector2d p1 = map.ToPixel({double(i) + 0.82, b.value});
      const Color c = color_of[b.label];
      canvas.FillRect(p0.x(), std::min(zero, p1.y()), p1.x() - p0.x(), std::abs(p1.y() - zero), c);
      const double cx = (p0.x() + p1.x()) / 2;
      const double ly = b.value >= 0 ? p1.y() - m.pad : p1.y() + m.pad;
      canvas.Text(ValueLabel(b.value), {cx, ly}, m.small_font, style.text,
                  internal::HAlign::kCenter,
                  b.value >= 0 ? internal::VAlign::kBaseline : internal::VAlign::kTop);
      canvas.Text(b.label, {cx, map.area().y + map.area().height + m.tick + m.pad}, m.font,
                  style.text, internal::HAlign::kCenter, internal::VAlign::kTop);
    }
    canvas.Line({map.area().x, zero}, {map.area().x + map.area().width, zero}, style.axis, m.axis);
    internal::DrawFrame(canvas, map, x, y, style, m);
    std::string heading = metric.name;
    if (n > 1) heading.insert(0, {'(', char('a' + int(k % 26)), ')', ' '});
    canvas.Text(heading, {map.area().x + map.area().width / 2, map.area().y - 0.9 * m.font}, m.font,
                style.text, internal::HAlign::kCenter, internal::VAlign::kBaseline, true);
    fig.panels.push_back(map);
  }
  internal::DrawTitle(canvas, chart.title, style, m);
  fig.image = canvas.ToImage();
  return fig;
}

}  // namespace rlnav::render
