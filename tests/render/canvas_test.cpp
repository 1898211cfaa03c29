#include "canvas.h"

#include <gtest/gtest.h>

#include "pixels.h"

namespace rlnav::render {
namespace {

using testing::CountNear;

constexpr Color kWhite{255, 255, 255};
constexpr Color kRed{200, 0, 0};

TEST(Canvas, SolidLineCoversItsPixelsOnly) {
  internal::Canvas c(100, 40, kWhite);
  c.Line({10, 20}, {90, 20}, kRed, 3);
  const Image img = c.ToImage();
  EXPECT_EQ(img.At(50, 20), kRed);
  EXPECT_EQ(CountNear(img, kRed, 0, 0, 100, 15), 0);  // nothing above the line
  EXPECT_EQ(CountNear(img, kRed, 0, 25, 100, 40), 0);
}

TEST(Canvas, DashedPolylineHasGapsAtThePatternPositions) {
  internal::Canvas c(120, 20, kWhite);
  // 10 px on, 10 px off, starting at x = 0: on over [0,10], off over [10,20], ...
  c.Polyline({{0, 10}, {60, 10}, {119, 10}}, kRed, 2, {10, 10});
  const Image img = c.ToImage();
  EXPECT_TRUE(testing::Near(img.At(5, 10), kRed, 60));
  EXPECT_EQ(img.At(15, 10), kWhite);
  EXPECT_TRUE(testing::Near(img.At(25, 10), kRed, 60));
  // The phase carries across the vertex at x = 60: [60,70] is on, [70,80] off.
  EXPECT_TRUE(testing::Near(img.At(65, 10), kRed, 60));
  EXPECT_EQ(img.At(75, 10), kWhite);
}

TEST(Canvas, ShadeMixesTowardsWhiteOrBlack) {
  EXPECT_EQ(internal::Shade({100, 0, 200}, 0.5), (Color{178, 128, 228}));
  EXPECT_EQ(internal::Shade({100, 0, 200}, -0.5), (Color{50, 0, 100}));
  EXPECT_EQ(internal::Shade({100, 0, 200}, 0.0), (Color{100, 0, 200}));
}

TEST(Text, MarkupMeasuresAsItsGlyphsAndDraws) {
  const double plain = internal::MeasureText("x [m]", 15).width;
  EXPECT_GT(internal::MeasureText("x [m] and more", 15).width, plain);
  // A subscript is narrower than the same letters at full size.
  EXPECT_LT(internal::MeasureText("x_{rel}", 15).width, internal::MeasureText("xrel", 15).width);
  // Greek letters have a width and are drawn.
  EXPECT_GT(internal::MeasureText("\\theta", 15).width, 5.0);
  internal::Canvas c(60, 40, kWhite);
  c.Text("\\omega", {10, 30}, 20, kRed);
  EXPECT_GT(CountNear(c.ToImage(), kRed, 0, 0, 60, 40, 80), 10);
  internal::Canvas v(60, 80, kWhite);
  v.TextVertical("y [m]", {30, 40}, 15, kRed);
  const Image vi = v.ToImage();
  // Vertical text is a narrow column around x = 30: nothing far left or right of it.
  EXPECT_GT(CountNear(vi, kRed, 0, 0, 60, 80, 120), 10);
  EXPECT_EQ(CountNear(vi, kRed, 0, 0, 12, 80, 120), 0);
  EXPECT_EQ(CountNear(vi, kRed, 48, 0, 60, 80, 120), 0);
}

}  // namespace
}  // namespace rlnav::render
