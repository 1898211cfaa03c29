#include "axes.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/render/axis_map.h"

namespace rlnav::render {
namespace {

TEST(AxisMap, KnownPointsLandOnKnownPixels) {
  // 20 m over 400 px: 20 px per metre; y up in data, down in pixels.
  const AxisMap map(-10, 10, -10, 10, {100, 50, 400, 400});
  EXPECT_DOUBLE_EQ(map.x_scale(), 20.0);
  const Eigen::Vector2d origin = map.ToPixel({0, 0});
  EXPECT_DOUBLE_EQ(origin.x(), 300.0);
  EXPECT_DOUBLE_EQ(origin.y(), 250.0);
  const Eigen::Vector2d corner = map.ToPixel({-10, 10});  // top-left
  EXPECT_DOUBLE_EQ(corner.x(), 100.0);
  EXPECT_DOUBLE_EQ(corner.y(), 50.0);
  const Eigen::Vector2d p = map.ToPixel({2.5, -1.0});
  EXPECT_DOUBLE_EQ(p.x(), 350.0);
  EXPECT_DOUBLE_EQ(p.y(), 270.0);
  const Eigen::Vector2d back = map.ToData(p);
  EXPECT_DOUBLE_EQ(back.x(), 2.5);
  EXPECT_DOUBLE_EQ(back.y(), -1.0);
}

TEST(AxisMap, AnisotropicRange) {
  const AxisMap map(0, 500, -100, 600, {0, 0, 1000, 350});
  EXPECT_DOUBLE_EQ(map.ToPixel({250, 250}).x(), 500.0);
  EXPECT_DOUBLE_EQ(map.ToPixel({250, 250}).y(), 175.0);
}

TEST(AxisMap, RejectsEmptyRangeOrArea) {
  EXPECT_THROW(AxisMap(1, 1, 0, 1, {0, 0, 10, 10}), std::invalid_argument);
  EXPECT_THROW(AxisMap(0, 1, 0, 1, {0, 0, 0, 10}), std::invalid_argument);
  EXPECT_THROW(AxisMap(0, std::nan(""), 0, 1, {0, 0, 10, 10}), std::invalid_argument);
}

TEST(Ticks, NiceStepsAndLabels) {
  EXPECT_DOUBLE_EQ(internal::NiceStep(20.0, 11), 2.0);
  EXPECT_DOUBLE_EQ(internal::NiceStep(1.0, 5), 0.25);
  EXPECT_DOUBLE_EQ(internal::NiceStep(900.0, 8), 200.0);
  const auto ticks = internal::TicksIn(-0.95, 1.01, 0.5);
  ASSERT_EQ(ticks.size(), 4u);
  EXPECT_DOUBLE_EQ(ticks.front(), -0.5);
  EXPECT_DOUBLE_EQ(ticks.back(), 1.0);
  EXPECT_EQ(internal::FormatTick(-0.0, 1.0), "0");
  EXPECT_EQ(internal::FormatTick(2.5, 0.5), "2.5");
  EXPECT_EQ(internal::FormatTick(-4, 2), "-4");
  EXPECT_EQ(internal::FormatTick(0.75, 0.25), "0.75");
}

TEST(Title, FitsTheWidthByShrinkingThenEliding) {
  const double width = internal::MeasureText("short title", 20.0, true).width;
  double size = 20.0;
  EXPECT_EQ(internal::FitTitle("short title", width + 1.0, &size), "short title");
  EXPECT_EQ(size, 20.0);  // fits: unchanged

  // 20 % too wide: drawn whole at a size that fits.
  size = 20.0;
  EXPECT_EQ(internal::FitTitle("short title", width / 1.2, &size), "short title");
  EXPECT_LT(size, 20.0);
  EXPECT_GE(size, 14.0);
  EXPECT_LE(internal::MeasureText("short title", size, true).width, width / 1.2 + 1e-9);

  // Far too wide: 70 % of the size, the middle elided, the start and end kept.
  const std::string path =
      "navigation: experiments/table_5_1/runs/sac_thesis_quiet/navigation.policy";
  const double max_width = 0.4 * internal::MeasureText(path, 20.0, true).width;
  size = 20.0;
  const std::string fitted = internal::FitTitle(path, max_width, &size);
  EXPECT_DOUBLE_EQ(size, 14.0);
  EXPECT_LE(internal::MeasureText(fitted, size, true).width, max_width);
  ASSERT_NE(fitted.find("..."), std::string::npos) << fitted;
  EXPECT_EQ(fitted.substr(0, 5), "navig");
  EXPECT_EQ(fitted.substr(fitted.size() - 6), "policy");
  EXPECT_LT(fitted.size(), path.size());
}

TEST(Metrics, ScaleMultipliesSizesAndBadStyleIsRejected) {
  Style s;
  s.scale = 2.0;
  const internal::Metrics m(s);
  EXPECT_EQ(m.width, 2 * s.width_px);
  EXPECT_DOUBLE_EQ(m.line, 2 * s.line_width_px);
  s.scale = 0.0;
  EXPECT_THROW(internal::Metrics{s}, std::invalid_argument);
  Style p;
  p.palette.clear();
  EXPECT_THROW(internal::Metrics{p}, std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::render
