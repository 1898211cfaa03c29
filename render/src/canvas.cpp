#include "canvas.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace rlnav::render::internal {
namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV drawing
constexpr double kOne = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar Bgr(Color c) {
  return {double(c.b), double(c.g), double(c.r)};
}
cv::Point Fixed(const Eigen::Vector2d& p) {
  return {int(std::lround(p.x() * kOne)), int(std::lround(p.y() * kOne))};
}
int Thickness(double width) {
  return std::max(1, int(std::lround(width)));
}

// Cap height of the Hershey simplex font at fontScale 1, pixels.
double HersheyCap() {
  static const double cap = [] {
    int base = 0;
    return double(cv::getTextSize("H", kFont, 1.0, 1, &base).height);
  }();
  return cap;
}

// One piece of marked-up text: plain characters or one Greek letter, maybe as a subscript.
struct Run {
  std::string text;
  char greek = 0;  // 't' theta, 'w' omega
  bool sub = false;
};

std::vector<Run> Parse(std::string_view s) {
  std::vector<Run> runs;
  bool sub = false;
  auto plain = [&](char ch) {
    if (runs.empty() || runs.back().greek != 0 || runs.back().sub != sub)
      runs.push_back({{}, 0, sub});
    runs.back().text.push_back(ch);
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.substr(i, 6) == "\\theta") {
      runs.push_back({{}, 't', sub});
      i += 5;
    } else if (s.substr(i, 6) == "\\omega") {
      runs.push_back({{}, 'w', sub});
      i += 5;
    } else if (s.substr(i, 2) == "_{") {
      sub = true;
      ++i;
    } else if (sub && s[i] == '}') {
      sub = false;
    } else {
      plain(s[i]);
    }
  }
  return runs;
}

double RunSize(const Run& r, double size) {
  return r.sub ? 0.72 * size : size;
}
int TextThickness(double size, bool bold) {
  return std::max(1, int(std::lround(size / 14.0))) + (bold ? 1 : 0);
}
double GreekWidth(char g, double size) {
  return g == 't' ? 0.62 * size : 0.86 * size;
}

double RunWidth(const Run& r, double size, bool bold) {
  const double s = RunSize(r, size);
  if (r.greek != 0) return GreekWidth(r.greek, s) + 0.18 * s;
  int base = 0;
  return cv::getTextSize(r.text, kFont, s / HersheyCap(), TextThickness(s, bold), &base).width;
}

// Stroke outlines of the two Greek letters the axis labels need, drawn at baseline-left `o`.
void DrawGreek(cv::Mat& m, char g, Eigen::Vector2d o, double size, const cv::Scalar& c, int thick) {
  std::vector<cv::Point> pts;
  const double w = GreekWidth(g, size);
  o.x() += 0.09 * size;
  if (g == 't') {
    const Eigen::Vector2d centre = o + Eigen::Vector2d(w / 2, -size / 2);
    for (int i = 0; i <= 48; ++i) {
      const double a = 2 * std::numbers::pi * i / 48;
      pts.push_back(Fixed(centre + Eigen::Vector2d(w / 2 * std::cos(a), size / 2 * std::sin(a))));
    }
    cv::polylines(m, pts, false, c, thick, cv::LINE_AA, kShift);
    cv::line(m, Fixed(centre - Eigen::Vector2d(w / 2, 0)),
             Fixed(centre + Eigen::Vector2d(w / 2, 0)), c, thick, cv::LINE_AA, kShift);
  } else {
    // omega: two elliptic bowls, their outer tops curling inwards, meeting at a raised middle
    const double h = 0.72 * size;
    const double rx = w / 4, ry = h / 2;
    auto bowl = [&](double cx, double a0, double a1) {
      for (int i = 0; i <= 32; ++i) {
        const double a = (a0 + (a1 - a0) * i / 32) * std::numbers::pi / 180;
        pts.push_back(Fixed(o + Eigen::Vector2d(cx + rx * std::cos(a), -ry - ry * std::sin(a))));
      }
    };
    bowl(rx, 130, 375);
    bowl(3 * rx, 165, 410);
    cv::polylines(m, pts, false, c, thick, cv::LINE_AA, kShift);
  }
}

// Draws runs with the baseline-left corner at `o` onto any 8-bit Mat.
void DrawRuns(cv::Mat& m, const std::vector<Run>& runs, Eigen::Vector2d o, double size,
              const cv::Scalar& c, bool bold) {
  for (const Run& r : runs) {
    const double s = RunSize(r, size);
    const Eigen::Vector2d at = o + Eigen::Vector2d(0, r.sub ? 0.38 * size : 0.0);
    const int thick = TextThickness(s, bold);
    if (r.greek != 0) {
      DrawGreek(m, r.greek, at, s, c, thick);
    } else {
      cv::putText(m, r.text, cv::Point(int(std::lround(at.x())), int(std::lround(at.y()))), kFont,
                  s / HersheyCap(), c, thick, cv::LINE_AA);
    }
    o.x() += RunWidth(r, size, bold);
  }
}

}  // namespace

TextExtent MeasureText(std::string_view text, double size, bool bold) {
  TextExtent e;
  e.ascent = size;
  e.descent = 0.3 * size;
  for (const Run& r : Parse(text)) {
    e.width += RunWidth(r, size, bold);
    if (r.sub) e.descent = std::max(e.descent, 0.38 * size + 0.3 * RunSize(r, size));
  }
  return e;
}

Color Shade(Color c, double t) {
  const double target = t >= 0 ? 255.0 : 0.0;
  const double k = std::clamp(std::abs(t), 0.0, 1.0);
  auto mix = [&](std::uint8_t v) {
    return std::uint8_t(std::lround(double(v) + (target - double(v)) * k));
  };
  return {mix(c.r), mix(c.g), mix(c.b)};
}

std::vector<Eigen::Vector2d> CirclePoints(const Eigen::Vector2d& centre, double radius,
                                          int segments) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(std::size_t(segments));
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * std::numbers::pi * i / segments;
    pts.emplace_back(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return pts;
}

void RequireFinite(double value, const std::string& what) {
  if (!std::isfinite(value))
    throw std::invalid_argument(what + " must be finite, got " + std::to_string(value));
}

Canvas::Canvas(int width, int height, Color background)
    : mat_(height, width, CV_8UC3, Bgr(background)) {}

void Canvas::FillRect(double x, double y, double w, double h, Color c) {
  const int x0 = std::clamp(int(std::lround(x)), 0, width());
  const int y0 = std::clamp(int(std::lround(y)), 0, height());
  const int x1 = std::clamp(int(std::lround(x + w)), 0, width());
  const int y1 = std::clamp(int(std::lround(y + h)), 0, height());
  if (x1 > x0 && y1 > y0) mat_(cv::Rect(x0, y0, x1 - x0, y1 - y0)).setTo(Bgr(c));
}

void Canvas::Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Color c, double width) {
  cv::line(mat_, Fixed(a), Fixed(b), Bgr(c), Thickness(width), cv::LINE_AA, kShift);
}

void Canvas::Polyline(const std::vector<Eigen::Vector2d>& pts, Color c, double width,
                      const DashPattern& dashes, bool closed) {
  if (pts.size() < 2) return;
  if (dashes.empty()) {
    std::vector<cv::Point> fixed;
    fixed.reserve(pts.size());
    for (const auto& p : pts)
      fixed.push_back(Fixed(p));
    cv::polylines(mat_, fixed, closed, Bgr(c), Thickness(width), cv::LINE_AA, kShift);
    return;
  }
  std::size_t k = 0;           // index into the pattern
  double left = dashes[0];     // length left in the current pattern element
  std::vector<cv::Point> run;  // the dash being built
  auto flush = [&] {
    if (run.size() >= 2) {
      cv::polylines(mat_, run, false, Bgr(c), Thickness(width), cv::LINE_AA, kShift);
    }
    run.clear();
  };
  const std::size_t n = pts.size();
  const std::size_t segments = closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    Eigen::Vector2d a = pts[i];
    const Eigen::Vector2d b = pts[(i + 1) % n];
    double len = (b - a).norm();
    while (len > 0) {
      const bool on = k % 2 == 0;
      const double step = std::min(left, len);
      const Eigen::Vector2d next = a + (b - a) * (step / len);
      if (on) {
        if (run.empty()) run.push_back(Fixed(a));
        run.push_back(Fixed(next));
      }
      left -= step;
      len -= step;
      a = next;
      if (left <= 1e-9) {
        if (on) flush();
        k = (k + 1) % dashes.size();
        left = dashes[k];
      }
    }
  }
  flush();
}

void Canvas::DottedPolyline(const std::vector<Eigen::Vector2d>& pts, Color c, double width,
                            double spacing) {
  double to_next = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector2d a = pts[i];
    const Eigen::Vector2d d = pts[i + 1] - a;
    const double len = d.norm();
    double s = to_next;
    while (s <= len) {
      FilledCircle(a + d * (len > 0 ? s / len : 0.0), width / 2, c);
      s += spacing;
    }
    to_next = s - len;
  }
}

void Canvas::Circle(const Eigen::Vector2d& centre, double radius, Color c, double width) {
  cv::circle(mat_, Fixed(centre), int(std::lround(radius * kOne)), Bgr(c), Thickness(width),
             cv::LINE_AA, kShift);
}

void Canvas::FilledCircle(const Eigen::Vector2d& centre, double radius, Color c) {
  cv::circle(mat_, Fixed(centre), int(std::lround(radius * kOne)), Bgr(c), cv::FILLED, cv::LINE_AA,
             kShift);
}

void Canvas::FilledPolygon(const std::vector<Eigen::Vector2d>& pts, Color c) {
  std::vector<cv::Point> fixed;
  fixed.reserve(pts.size());
  for (const auto& p : pts)
    fixed.push_back(Fixed(p));
  cv::fillPoly(mat_, std::vector<std::vector<cv::Point>>{fixed}, Bgr(c), cv::LINE_AA, kShift);
}

void Canvas::ArrowHead(const Eigen::Vector2d& tip, double heading, double length, Color c) {
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d normal(-dir.y(), dir.x());
  const Eigen::Vector2d base = tip - dir * length;
  FilledPolygon({tip, base + normal * (0.42 * length), base - normal * (0.42 * length)}, c);
}

void Canvas::Cross(const Eigen::Vector2d& centre, double half, Color c, double width) {
  Line(centre + Eigen::Vector2d(-half, -half), centre + Eigen::Vector2d(half, half), c, width);
  Line(centre + Eigen::Vector2d(-half, half), centre + Eigen::Vector2d(half, -half), c, width);
}

TextExtent Canvas::Text(std::string_view text, const Eigen::Vector2d& pos, double size, Color c,
                        HAlign h, VAlign v, bool bold) {
  const TextExtent e = MeasureText(text, size, bold);
  Eigen::Vector2d o = pos;
  if (h == HAlign::kCenter) o.x() -= e.width / 2;
  if (h == HAlign::kRight) o.x() -= e.width;
  if (v == VAlign::kTop) o.y() += e.ascent;
  if (v == VAlign::kMiddle) o.y() += e.ascent / 2;
  DrawRuns(mat_, Parse(text), o, size, Bgr(c), bold);
  return e;
}

void Canvas::TextVertical(std::string_view text, const Eigen::Vector2d& centre, double size,
                          Color c) {
  // Draw into a mask, rotate it, and blend the colour through it, so any background works.
  const TextExtent e = MeasureText(text, size);
  const int pad = int(std::ceil(0.2 * size)) + 2;
  const int w = int(std::ceil(e.width)) + 2 * pad;
  const int hgt = int(std::ceil(e.ascent + e.descent)) + 2 * pad;
  cv::Mat mask(hgt, w, CV_8UC1, cv::Scalar(0));
  DrawRuns(mask, Parse(text), Eigen::Vector2d(pad, pad + e.ascent), size, cv::Scalar(255), false);
  cv::Mat rotated;
  cv::rotate(mask, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  // The rotated cap-height band is centred on `centre` (descenders hang to the right).
  const int x0 = int(std::lround(centre.x() - (pad + e.ascent / 2)));
  const int y0 = int(std::lround(centre.y() - rotated.rows / 2.0));
  const cv::Vec3b col(c.b, c.g, c.r);
  for (int y = 0; y < rotated.rows; ++y) {
    const int yy = y0 + y;
    if (yy < 0 || yy >= height()) continue;
    for (int x = 0; x < rotated.cols; ++x) {
      const int xx = x0 + x;
      const int a = rotated.at<std::uint8_t>(y, x);
      if (a == 0 || xx < 0 || xx >= width()) continue;
      cv::Vec3b& px = mat_.at<cv::Vec3b>(yy, xx);
      for (int k = 0; k < 3; ++k)
        px[k] = std::uint8_t((px[k] * (255 - a) + col[k] * a + 127) / 255);
    }
  }
}

Image Canvas::ToImage() const {
  Image img;
  img.width = mat_.cols;
  img.height = mat_.rows;
  img.rgb.resize(std::size_t(img.width) * std::size_t(img.height) * 3);
  cv::Mat out(img.height, img.width, CV_8UC3, img.rgb.data());
  cv::cvtColor(mat_, out, cv::COLOR_BGR2RGB);
  return img;
}

}  // namespace rlnav::render::internal
