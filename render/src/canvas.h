#pragma once

// Internal drawing layer over cv::Mat: anti-aliased sub-pixel lines, dash patterns, markers and a
// small text renderer with Greek letters and subscripts. Not part of the public surface.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rlnav/render/image.h"
#include "rlnav/render/scene.h"
#include "rlnav/render/style.h"

namespace rlnav::render::internal {

/// A dash pattern: alternating on/off lengths in pixels; empty means solid.
using DashPattern = std::vector<double>;

/// Horizontal text anchor.
enum class HAlign { kLeft, kCenter, kRight };
/// Vertical text anchor: the top of capitals, the middle of capitals, or the baseline.
enum class VAlign { kTop, kMiddle, kBaseline };

/// Width, cap height and descent of a text at a given size, pixels.
struct TextExtent {
  double width = 0.0;
  double ascent = 0.0;
  double descent = 0.0;
};

class Canvas {
 public:
  Canvas(int width, int height, Color background);
  explicit Canvas(cv::Mat mat) : mat_(std::move(mat)) {}

  int width() const { return mat_.cols; }
  int height() const { return mat_.rows; }
  cv::Mat& mat() { return mat_; }
  const cv::Mat& mat() const { return mat_; }

  void FillRect(double x, double y, double w, double h, Color c);
  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Color c, double width);
  /// A polyline with a dash pattern that continues across vertices (the phase is carried along).
  void Polyline(const std::vector<Eigen::Vector2d>& pts, Color c, double width,
                const DashPattern& dashes = {}, bool closed = false);
  /// Dots of diameter `width` every `spacing` pixels of arc length.
  void DottedPolyline(const std::vector<Eigen::Vector2d>& pts, Color c, double width,
                      double spacing);
  void Circle(const Eigen::Vector2d& centre, double radius, Color c, double width);
  void FilledCircle(const Eigen::Vector2d& centre, double radius, Color c);
  void FilledPolygon(const std::vector<Eigen::Vector2d>& pts, Color c);
  /// A filled triangle arrow head pointing along `heading` (pixel frame, radians, y down) with its
  /// tip at `tip`.
  void ArrowHead(const Eigen::Vector2d& tip, double heading, double length, Color c);
  /// An "x" cross of half-size `half` pixels.
  void Cross(const Eigen::Vector2d& centre, double half, Color c, double width);

  /// Draws `text` (markup: `\theta`, `\omega`, `_{sub}`) anchored at `pos`; returns its extent.
  TextExtent Text(std::string_view text, const Eigen::Vector2d& pos, double size, Color c,
                  HAlign h = HAlign::kLeft, VAlign v = VAlign::kBaseline, bool bold = false);
  /// Same, rotated 90 degrees counter-clockwise (reads bottom to top); `pos` is the centre.
  void TextVertical(std::string_view text, const Eigen::Vector2d& centre, double size, Color c);

  /// Copies the pixels into an RGB image.
  Image ToImage() const;

 private:
  cv::Mat mat_;  // CV_8UC3, BGR
};

/// Extent of `text` (same markup as Canvas::Text) at cap height `size` pixels.
TextExtent MeasureText(std::string_view text, double size, bool bold = false);

/// `c` mixed with white by `t` in [0, 1] (t = 1: white), or with black for negative t.
Color Shade(Color c, double t);

/// Polyline approximating a circle, `segments` vertices.
std::vector<Eigen::Vector2d> CirclePoints(const Eigen::Vector2d& centre, double radius,
                                          int segments);

/// Checks that every element of a vector is finite; throws std::invalid_argument naming `what`.
void RequireFinite(double value, const std::string& what);

}  // namespace rlnav::render::internal
