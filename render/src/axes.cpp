#include "axes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "rlnav/io/text.h"
#include "rlnav/render/image.h"

namespace rlnav::render {

AxisMap::AxisMap(double x_min, double x_max, double y_min, double y_max, PixelRect area)
    : x_min_(x_min), x_max_(x_max), y_min_(y_min), y_max_(y_max), area_(area) {
  for (double v : {x_min, x_max, y_min, y_max, area.x, area.y, area.width, area.height}) {
    internal::RequireFinite(v, "AxisMap limit");
  }
  if (!(x_max > x_min) || !(y_max > y_min)) {
    throw std::invalid_argument("AxisMap: data range must be non-empty, got x [" +
                                std::to_string(x_min) + ", " + std::to_string(x_max) + "], y [" +
                                std::to_string(y_min) + ", " + std::to_string(y_max) + "]");
  }
  if (!(area.width > 0) || !(area.height > 0)) {
    throw std::invalid_argument("AxisMap: pixel area must be positive, got " +
                                std::to_string(area.width) + "x" + std::to_string(area.height));
  }
  sx_ = area.width / (x_max - x_min);
  sy_ = area.height / (y_max - y_min);
}

Eigen::Vector2d AxisMap::ToPixel(const Eigen::Vector2d& p) const {
  return {area_.x + (p.x() - x_min_) * sx_, area_.y + (y_max_ - p.y()) * sy_};
}

Eigen::Vector2d AxisMap::ToData(const Eigen::Vector2d& q) const {
  return {x_min_ + (q.x() - area_.x) / sx_, y_max_ - (q.y() - area_.y) / sy_};
}

namespace internal {

Metrics::Metrics(const Style& s) {
  if (!(s.scale > 0) || !std::isfinite(s.scale)) {
    throw std::invalid_argument("Style.scale must be a positive finite number, got " +
                                std::to_string(s.scale));
  }
  if (s.width_px < 200 || s.height_px < 150) {
    throw std::invalid_argument("Style.width_px x height_px must be at least 200x150, got " +
                                std::to_string(s.width_px) + "x" + std::to_string(s.height_px));
  }
  if (s.palette.empty()) throw std::invalid_argument("Style.palette must not be empty");
  for (double v : {s.font_px, s.title_font_px, s.line_width_px, s.axis_width_px, s.dash_px,
                   s.gap_px, s.marker_px, s.heading_arrow_px}) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(
          "Style sizes (font_px, line_width_px, dash_px, ...) must be "
          "positive, got " +
          std::to_string(v));
    }
  }
  const double w = std::round(s.width_px * s.scale), h = std::round(s.height_px * s.scale);
  if (!(w <= kMaxImageSide && h <= kMaxImageSide && w * h <= double(kMaxImagePixels))) {
    throw std::invalid_argument("a figure of " + std::to_string(s.width_px) + "x" +
                                std::to_string(s.height_px) + " pixels at scale " +
                                FormatShortestDouble(s.scale) + ": expected at most " +
                                std::to_string(kMaxImageSide) + " a side and " +
                                std::to_string(kMaxImagePixels) + " pixels in all");
  }
  width = static_cast<int>(w);
  height = static_cast<int>(h);
  font = s.font_px * s.scale;
  small_font = 0.85 * font;
  title_font = s.title_font_px * s.scale;
  margin = s.margin_px * s.scale;
  line = s.line_width_px * s.scale;
  axis = s.axis_width_px * s.scale;
  grid = s.grid_width_px * s.scale;
  marker = s.marker_px * s.scale;
  arrow = s.heading_arrow_px * s.scale;
  dash = s.dash_px * s.scale;
  gap = s.gap_px * s.scale;
  tick = 5.0 * s.scale;
  pad = 6.0 * s.scale;
}

double NiceStep(double range, int max_ticks) {
  if (!(range > 0) || max_ticks < 2) return 1.0;
  const double raw = range / (max_ticks - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (f * mag >= raw * (1 - 1e-9)) return f * mag;
  }
  return 10.0 * mag;
}

std::vector<double> TicksIn(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + 1e-9 * step; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return ticks;
}

std::string FormatTick(double value, double step) {
  int decimals = 0;
  while (decimals < 6 && std::abs(step * std::pow(10.0, decimals) -
                                  std::round(step * std::pow(10.0, decimals))) > 1e-6) {
    ++decimals;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-') s.erase(0, 1);
  return s;
}

Range Padded(double lo, double hi, double fraction) {
  if (!(hi > lo)) return {lo - 0.5, hi + 0.5};
  const double d = (hi - lo) * fraction;
  return {lo - d, hi + d};
}

double TickLabelWidth(const AxisSpec& axis, const Metrics& m) {
  double w = 0.0;
  if (!axis.labels) return w;
  for (double t : axis.ticks)
    w = std::max(w, MeasureText(FormatTick(t, axis.step), m.small_font).width);
  return w;
}

void DrawPanelBackground(Canvas& canvas, const AxisMap& map, const AxisSpec& x, const AxisSpec& y,
                         const Style& style, const Metrics& m, bool grid) {
  const PixelRect& a = map.area();
  canvas.FillRect(a.x, a.y, a.width + 1, a.height + 1, style.plot_background);
  if (!grid) return;
  for (double gx : x.grid.empty() ? x.ticks : x.grid) {
    const double px = map.ToPixel({gx, map.y_min()}).x();
    canvas.Line({px, a.y}, {px, a.y + a.height}, style.grid, m.grid);
  }
  for (double gy : y.grid.empty() ? y.ticks : y.grid) {
    const double py = map.ToPixel({map.x_min(), gy}).y();
    canvas.Line({a.x, py}, {a.x + a.width, py}, style.grid, m.grid);
  }
}

void DrawFrame(Canvas& canvas, const AxisMap& map, const AxisSpec& x, const AxisSpec& y,
               const Style& style, const Metrics& m) {
  const PixelRect& a = map.area();
  const Eigen::Vector2d tl(a.x, a.y), br(a.x + a.width, a.y + a.height);
  canvas.Polyline({tl, {br.x(), tl.y()}, br, {tl.x(), br.y()}}, style.axis, m.axis, {}, true);
  for (double t : x.ticks) {
    const double px = map.ToPixel({t, map.y_min()}).x();
    canvas.Line({px, br.y()}, {px, br.y() + m.tick}, style.axis, m.axis);
    if (x.labels) {
      canvas.Text(FormatTick(t, x.step), {px, br.y() + m.tick + m.pad}, m.small_font, style.text,
                  HAlign::kCenter, VAlign::kTop);
    }
  }
  for (double t : y.ticks) {
    const double py = map.ToPixel({map.x_min(), t}).y();
    canvas.Line({tl.x() - m.tick, py}, {tl.x(), py}, style.axis, m.axis);
    if (y.labels) {
      canvas.Text(FormatTick(t, y.step), {tl.x() - m.tick - m.pad, py}, m.small_font, style.text,
                  HAlign::kRight, VAlign::kMiddle);
    }
  }
  if (!x.title.empty() && x.labels) {
    const double ty = br.y() + m.tick + 2 * m.pad + 1.3 * m.small_font;
    canvas.Text(x.title, {a.x + a.width / 2, ty}, m.font, style.text, HAlign::kCenter,
                VAlign::kTop);
  }
  if (!y.title.empty()) {
    const double tx = tl.x() - m.tick - 2 * m.pad - TickLabelWidth(y, m) - 0.6 * m.font;
    canvas.TextVertical(y.title, {tx, a.y + a.height / 2}, m.font, style.text);
  }
}

double TitleBand(const std::string& title, const Metrics& m) {
  return title.empty() ? 0.0 : 2.2 * m.title_font;
}

std::string FitTitle(const std::string& title, double max_width, double* size) {
  // A title wider than the image first shrinks, down to 70 % of its size, then loses its middle
  // to "..." (a path in a title keeps its start and its file name).
  const double full = MeasureText(title, *size, true).width;
  if (full <= max_width) return title;
  const double smallest = 0.7 * *size;
  // Text extents are whole pixels: scale, then step down until it fits.
  *size = std::max(smallest, *size * max_width / full);
  while (MeasureText(title, *size, true).width > max_width && *size > smallest)
    *size = std::max(smallest, 0.98 * *size);
  if (MeasureText(title, *size, true).width <= max_width) return title;
  std::size_t keep = title.size();
  std::string elided;
  do {
    --keep;
    const std::size_t head = (keep + 1) / 2;
    elided = title.substr(0, head) + "..." + title.substr(title.size() - (keep - head));
  } while (keep > 0 && MeasureText(elided, *size, true).width > max_width);
  return elided;
}

void DrawTitle(Canvas& canvas, const std::string& title, const Style& style, const Metrics& m) {
  if (title.empty()) return;
  double size = m.title_font;
  const std::string fitted = FitTitle(title, canvas.width() - 2.0 * m.margin, &size);
  canvas.Text(fitted, {canvas.width() / 2.0, m.margin + 0.2 * m.title_font}, size, style.text,
              HAlign::kCenter, VAlign::kTop, true);
}

namespace {
double RowHeight(const Metrics& m) {
  return 1.75 * m.font;
}
double SwatchWidth(const Metrics& m) {
  return 3.2 * m.font;
}
}  // namespace

LegendSize MeasureLegend(const std::vector<LegendItem>& items, const Metrics& m,
                         double max_height) {
  LegendSize s;
  if (items.empty()) return s;
  double text_w = 0.0;
  for (const auto& it : items)
    text_w = std::max(text_w, MeasureText(it.label, m.font).width);
  const double row = RowHeight(m);
  const int fit = std::max(1, int((max_height - 2 * m.pad) / row));
  s.columns = (int(items.size()) + fit - 1) / fit;
  s.rows = (int(items.size()) + s.columns - 1) / s.columns;
  s.column_width = SwatchWidth(m) + 2 * m.pad + text_w + 2 * m.pad;
  s.width = s.columns * s.column_width + m.pad;
  s.height = s.rows * row + 2 * m.pad;
  return s;
}

LegendSize MeasureLegendStrip(const std::vector<LegendItem>& items, const Metrics& m,
                              double max_width) {
  LegendSize s = MeasureLegend(items, m, 1e9);
  if (items.empty()) return s;
  const int n = int(items.size());
  s.columns = std::clamp(int((max_width - m.pad) / s.column_width), 1, n);
  s.rows = (n + s.columns - 1) / s.columns;
  s.columns = (n + s.rows - 1) / s.rows;  // balance the rows
  s.width = s.columns * s.column_width + m.pad;
  s.height = s.rows * RowHeight(m) + 2 * m.pad;
  s.row_major = true;
  return s;
}

DashPattern Dashes(const Metrics& m) {
  return {m.dash, m.gap};
}
DashPattern DashDot(const Metrics& m) {
  return {m.dash, m.gap * 0.8, m.line * 0.6, m.gap * 0.8};
}

void DrawPatterned(Canvas& canvas, const std::vector<Eigen::Vector2d>& pts, Color c, double width,
                   LinePattern pattern, const Metrics& m) {
  switch (pattern) {
    case LinePattern::kSolid:
      canvas.Polyline(pts, c, width);
      break;
    case LinePattern::kDashed:
      canvas.Polyline(pts, c, width, {1.4 * m.dash, m.gap});
      break;
    case LinePattern::kDotted:
      canvas.DottedPolyline(pts, c, width * 1.3, width * 2.6);
      break;
  }
}

void DrawSwatch(Canvas& canvas, const LegendItem& it, const PixelRect& r, const Metrics& m) {
  const double cy = r.y + r.height / 2;
  const Eigen::Vector2d a(r.x, cy), b(r.x + r.width, cy), c(r.x + r.width / 2, cy);
  switch (it.kind) {
    case SwatchKind::kLine:
      canvas.Line(a, b, it.color, m.line * 1.25);
      break;
    case SwatchKind::kDashed:
      canvas.Polyline({a, b}, it.color, m.line * 1.25, {1.4 * m.dash * 0.6, m.gap * 0.8});
      break;
    case SwatchKind::kDotted:
      canvas.DottedPolyline({a, b}, it.color, m.line * 1.6, m.line * 3.2);
      break;
    case SwatchKind::kDashDot:
      canvas.Polyline({a, b}, it.color, m.line * 0.8, DashDot(m));
      break;
    case SwatchKind::kMarker:
      canvas.FilledCircle(c, m.marker, it.fill);
      canvas.Circle(c, m.marker, it.color, m.line * 0.75);
      break;
    case SwatchKind::kCross:
      canvas.Cross(c, m.marker * 1.2, it.color, m.line * 1.2);
      break;
    case SwatchKind::kDashedCircle: {
      const double rad = 0.42 * r.height + 0.5 * m.pad;
      canvas.FilledCircle(c, rad, it.fill);
      canvas.Polyline(CirclePoints(c, rad, 32), it.color, m.line * 0.75,
                      {0.45 * m.dash, 0.5 * m.gap}, true);
      break;
    }
    case SwatchKind::kDisc:
      canvas.FilledCircle(c, m.marker * 1.3, it.fill);
      canvas.Circle(c, m.marker * 1.3, it.color, m.line * 0.75);
      break;
    case SwatchKind::kRamp: {
      const std::size_t n = std::max<std::size_t>(1, it.ramp.size());
      const double h = std::max(2.0, 2.2 * m.line);
      for (std::size_t k = 0; k < n; ++k) {
        const double x0 = r.x + r.width * double(k) / double(n);
        const double x1 = r.x + r.width * double(k + 1) / double(n);
        canvas.FillRect(x0, cy - h / 2, x1 - x0, h, it.ramp.empty() ? it.color : it.ramp[k]);
      }
      break;
    }
  }
}

SwatchKind LineSwatch(LinePattern pattern) {
  switch (pattern) {
    case LinePattern::kDashed:
      return SwatchKind::kDashed;
    case LinePattern::kDotted:
      return SwatchKind::kDotted;
    case LinePattern::kSolid:
      break;
  }
  return SwatchKind::kLine;
}

std::vector<LegendItem> RobotLegend(const std::vector<RobotSeries>& robots,
                                    const std::vector<Color>& colors, const SeriesLegend& legend,
                                    bool discs, const std::vector<bool>& shown) {
  const auto is_shown = [&](std::size_t i) { return shown.empty() || shown[i]; };
  std::vector<LegendItem> items;
  if (legend.mode == LegendMode::kSeries) {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (!is_shown(i)) continue;
      std::string label = robots[i].name;
      if (label.empty()) {
        label = "robot ";
        label += std::to_string(i + 1);
      }
      if (discs) {
        items.push_back({label, colors[i], SwatchKind::kDisc, Shade(colors[i], 0.6)});
      } else {
        items.push_back({label, colors[i], LineSwatch(robots[i].pattern)});
      }
    }
    return items;
  }
  // One entry per group: its members' colours in member order, at most ten of them evenly
  // picked (the first and the last always), as the swatch.
  // A series without a group is a group of its own (as in SeriesColors), named by the series.
  struct Group {
    std::size_t first;  // its first series
    std::vector<Color> colors;
  };
  std::vector<Group> groups;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!is_shown(i)) continue;
    const auto same = [&](const Group& g) {
      return !robots[i].group.empty() && robots[g.first].group == robots[i].group;
    };
    auto it = std::find_if(groups.begin(), groups.end(), same);
    if (it == groups.end()) it = groups.insert(groups.end(), Group{i, {}});
    it->colors.push_back(colors[i]);
  }
  for (const Group& g : groups) {
    const std::size_t n = std::min<std::size_t>(g.colors.size(), 10);
    std::vector<Color> ramp;
    for (std::size_t j = 0; j < n; ++j)
      ramp.push_back(g.colors[n == 1 ? 0 : j * (g.colors.size() - 1) / (n - 1)]);
    const RobotSeries& r = robots[g.first];
    std::string label = r.group.empty() ? r.name : r.group;
    if (label.empty()) {
      label = "robot ";
      label += std::to_string(g.first + 1);
    }
    items.push_back({label, g.colors.front(), SwatchKind::kRamp, Color{255, 255, 255}, ramp});
  }
  // The key to the shades, in grey.
  const Color grey{120, 120, 120};
  if (!legend.darkest.empty()) {
    std::string label = legend.darkest;
    label += " (dark)";
    items.push_back({label, Shade(grey, kDarkestShade), SwatchKind::kLine});
  }
  if (!legend.lightest.empty()) {
    std::string label = legend.lightest;
    label += " (light)";
    items.push_back({label, Shade(grey, kLightestShade), SwatchKind::kLine});
  }
  return items;
}

std::vector<LegendEntry> DrawLegend(Canvas& canvas, const std::vector<LegendItem>& items,
                                    const LegendSize& size, double x, double y, const Style& style,
                                    const Metrics& m) {
  std::vector<LegendEntry> out;
  if (items.empty()) return out;
  canvas.FillRect(x, y, size.width, size.height, style.background);
  const Eigen::Vector2d tl(x, y), br(x + size.width, y + size.height);
  canvas.Polyline({tl, {br.x(), tl.y()}, br, {tl.x(), br.y()}}, style.grid, m.grid * 1.5, {}, true);
  const double row = RowHeight(m);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const int col = size.row_major ? int(i) % size.columns : int(i) / size.rows;
    const int r = size.row_major ? int(i) / size.columns : int(i) % size.rows;
    const double cx = x + m.pad + col * size.column_width;
    const double cy = y + m.pad + r * row;
    const PixelRect sw{cx + m.pad, cy + 0.25 * row, SwatchWidth(m) - m.pad, 0.5 * row};
    DrawSwatch(canvas, items[i], sw, m);
    canvas.Text(items[i].label, {cx + SwatchWidth(m) + 2 * m.pad, cy + row / 2}, m.font, style.text,
                HAlign::kLeft, VAlign::kMiddle);
    out.push_back({items[i].label, items[i].color, sw});
  }
  return out;
}

}  // namespace internal
}  // namespace rlnav::render
