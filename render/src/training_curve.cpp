#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "axes.h"
#include "canvas.h"
#include "rlnav/render/plots.h"
#include "world.h"

namespace rlnav::render {
namespace {
// The decimal step a value needs when printed (505 -> 1, 4.25 -> 0.01), at most 3 decimals.
double NumberStep(double v) {
  double step = 1.0;
  for (int k = 0; k < 3 && std::abs(v / step - std::round(v / step)) > 1e-9; ++k)
    step /= 10;
  return step;
}
}  // namespace

Figure DrawTrainingCurve(const TrainingLog& log, const Style& style) {
  const internal::Metrics m(style);
  if (log.episodes.empty()) throw std::invalid_argument("TrainingLog.episodes is empty");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool has_avg = false, has_eval = false, has_q0 = false;
  for (std::size_t i = 0; i < log.episodes.size(); ++i) {
    const TrainingLogRow& e = log.episodes[i];
    const std::string w = "TrainingLog.episodes[" + std::to_string(i) + "]";
    internal::RequireFinite(e.reward, w + ".reward");
    if (i > 0 && !(e.episode > log.episodes[i - 1].episode)) {
      throw std::invalid_argument(w + ".episode must increase, got " + std::to_string(e.episode) +
                                  " after " + std::to_string(log.episodes[i - 1].episode));
    }
    for (double v : {e.running_average, e.eval_score, e.q0}) {
      if (std::isinf(v)) throw std::invalid_argument(w + " holds an infinite value");
    }
    for (double v : {e.reward, e.running_average, e.eval_score, e.q0}) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    has_avg |= std::isfinite(e.running_average);
    has_eval |= std::isfinite(e.eval_score);
    has_q0 |= std::isfinite(e.q0);
  }
  if (std::isinf(log.threshold)) throw std::invalid_argument("TrainingLog.threshold is infinite");
  const bool has_threshold = std::isfinite(log.threshold);
  if (has_threshold) {
    lo = std::min(lo, log.threshold);
    hi = std::max(hi, log.threshold);
  }

  std::vector<internal::LegendItem> items{{"episode reward", style.reward_raw}};
  if (has_avg) {
    items.push_back({"running average (" + std::to_string(log.running_average_window) + " ep.)",
                     style.running_average});
  }
  if (has_eval) {
    items.push_back(
        {"evaluation score", style.eval_score, internal::SwatchKind::kMarker, style.eval_score});
  }
  if (has_q0) items.push_back({"Q_{0} estimate", style.q0});
  if (has_threshold) {
    items.push_back({"threshold " + internal::FormatTick(log.threshold, NumberStep(log.threshold)),
                     style.threshold, internal::SwatchKind::kDashed});
  }

  // Start the axis at 0 for logs starting at episode 0 or 1; 2 % room right of the last marker.
  const double first = log.episodes.front().episode;
  const double e0 = first >= 0 && first <= 1 ? 0.0 : first;
  const double last = log.episodes.size() > 1 ? log.episodes.back().episode : e0 + 1.0;
  const double e1 = last + 0.02 * (last - e0);
  internal::AxisSpec x, y;
  x.title = "episode";
  x.step = internal::NiceStep(e1 - e0, 9);
  x.ticks = internal::TicksIn(e0, e1, x.step);
  const internal::Range yr = internal::Padded(lo, hi, 0.05);
  y.title = "reward";
  y.step = internal::NiceStep(yr.hi - yr.lo, 8);
  y.ticks = internal::TicksIn(yr.lo, yr.hi, y.step);

  // Legend as a strip between the title and the plot, so the plot keeps the full width.
  const internal::LegendSize legend =
      internal::MeasureLegendStrip(items, m, m.width - 2 * m.margin);
  const double legend_y = internal::TitleBand(log.title, m) + m.margin;
  const double top = legend_y + legend.height + m.margin;
  const double left = m.margin + m.tick + 2 * m.pad + internal::TickLabelWidth(y, m) + 1.6 * m.font;
  const double right = m.width - m.margin - m.pad;
  const double bottom =
      m.height - m.margin - (m.tick + 2 * m.pad + 1.3 * m.small_font + 1.8 * m.font);
  if (right - left < 80 || bottom - top < 60) {
    throw std::invalid_argument("Style.width_px x height_px too small for the training curve");
  }
  const AxisMap map(
      e0, e1, yr.lo, yr.hi,
      {std::round(left), std::round(top), std::round(right - left), std::round(bottom - top)});

  internal::Canvas canvas(m.width, m.height, style.background);
  internal::DrawPanelBackground(canvas, map, x, y, style, m, true);
  {
    internal::ClippedView view = internal::ClipTo(canvas, map);
    auto series = [&](auto field) {
      std::vector<std::vector<Eigen::Vector2d>> parts(1);  // NaN breaks the line
      for (const TrainingLogRow& e : log.episodes) {
        const double v = field(e);
        if (!std::isfinite(v)) {
          if (!parts.back().empty()) parts.emplace_back();
          continue;
        }
        parts.back().push_back(view.map.ToPixel({e.episode, v}));
      }
      return parts;
    };
    for (auto& part : series([](const TrainingLogRow& e) { return e.reward; })) {
      view.canvas.Polyline(part, style.reward_raw, std::max(1.0, 0.6 * m.line));
    }
    if (has_threshold) {
      view.canvas.Polyline(
          {view.map.ToPixel({e0, log.threshold}), view.map.ToPixel({e1, log.threshold})},
          style.threshold, std::max(1.0, 0.75 * m.line), internal::Dashes(m));
    }
    if (has_q0) {
      for (auto& part : series([](const TrainingLogRow& e) { return e.q0; })) {
        view.canvas.Polyline(part, style.q0, m.line);
      }
    }
    if (has_avg) {
      for (auto& part : series([](const TrainingLogRow& e) { return e.running_average; })) {
        view.canvas.Polyline(part, style.running_average, 1.25 * m.line);
      }
    }
    for (const TrainingLogRow& e : log.episodes) {
      if (!std::isfinite(e.eval_score)) continue;
      const Eigen::Vector2d p = view.map.ToPixel({e.episode, e.eval_score});
      view.canvas.FilledCircle(p, m.marker, style.eval_score);
      view.canvas.Circle(p, m.marker, internal::Shade(style.eval_score, -0.35),
                         std::max(1.0, 0.5 * m.line));
    }
  }
  internal::DrawFrame(canvas, map, x, y, style, m);
  internal::DrawTitle(canvas, log.title, style, m);
  Figure fig;
  const double lx = std::round((m.width - legend.width) / 2);
  fig.legend = internal::DrawLegend(canvas, items, legend, lx, std::round(legend_y), style, m);
  fig.legend_box = {lx, std::round(legend_y), legend.width, legend.height};
  fig.panels.push_back(map);
  fig.image = canvas.ToImage();
  return fig;
}

}  // namespace rlnav::render
