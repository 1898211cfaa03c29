#pragma once

#include <Eigen/Core>

namespace rlnav::render {

/// An axis-aligned pixel rectangle; x right, y down.
struct PixelRect {
  double x = 0.0;       ///< Left edge, pixels.
  double y = 0.0;       ///< Top edge, pixels.
  double width = 0.0;   ///< Width, pixels.
  double height = 0.0;  ///< Height, pixels.
};

/// Affine map from data coordinates (x right, y up; e.g. metres) to pixel coordinates (x right,
/// y down). Pixel coordinates are continuous with integer values at pixel centres, so the data
/// point mapped to (i, j) is drawn on column i, row j.
class AxisMap {
 public:
  AxisMap() = default;
  /// Maps [x_min, x_max] x [y_min, y_max] onto `area`: x_min to the left edge, y_max to the top
  /// edge. Throws std::invalid_argument for an empty or non-finite range or area.
  AxisMap(double x_min, double x_max, double y_min, double y_max, PixelRect area);

  /// Pixel position of data point `p`.
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& p) const;
  /// Data point at pixel position `q` (inverse of ToPixel).
  Eigen::Vector2d ToData(const Eigen::Vector2d& q) const;
  /// Pixels per data unit along x.
  double x_scale() const { return sx_; }
  /// Pixels per data unit along y.
  double y_scale() const { return sy_; }
  double x_min() const { return x_min_; }  ///< Left data limit.
  double x_max() const { return x_max_; }  ///< Right data limit.
  double y_min() const { return y_min_; }  ///< Bottom data limit.
  double y_max() const { return y_max_; }  ///< Top data limit.
  /// The pixel area the data range maps onto.
  const PixelRect& area() const { return area_; }

 private:
  double x_min_ = 0.0;
  double x_max_ = 1.0;
  double y_min_ = 0.0;
  double y_max_ = 1.0;
  PixelRect area_{0.0, 0.0, 1.0, 1.0};
  double sx_ = 1.0;
  double sy_ = 1.0;
};

}  // namespace rlnav::render
