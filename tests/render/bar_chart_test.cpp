#include "rlnav/render/bar_chart.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "pixels.h"
#include "rlnav/render/plots.h"

namespace rlnav::render {
namespace {

TEST(ParseBars, ReadsLabelValuePairs) {
  const auto bars = ParseBars("DDPG=12.71, TD3 = 14.99,SAC=6.32");
  ASSERT_EQ(bars.size(), 3u);
  EXPECT_EQ(bars[1].label, "TD3");
  EXPECT_DOUBLE_EQ(bars[1].value, 14.99);
  EXPECT_DOUBLE_EQ(bars[2].value, 6.32);
}

TEST(ParseBars, MalformedItemsAreNamed) {
  for (const char* bad : {"", "SAC", "SAC=", "=3", "SAC=3x", "SAC=1,", "SAC=inf"}) {
    try {
      ParseBars(bad);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("bars:"), std::string::npos);
    }
  }
}

TEST(BarChart, BarsHaveTheirHeightAndAConsistentColourPerLabel) {
  BarChart chart;
  chart.metrics.push_back({"settling time", "s", ParseBars("A=10,B=5")});
  chart.metrics.push_back({"reward std", "", ParseBars("B=200,A=20")});
  const Style st;
  const Figure f = DrawBarChart(chart, st);
  ASSERT_EQ(f.panels.size(), 2u);
  const AxisMap& m0 = f.panels[0];
  // Bar A spans x in [0.18, 0.82] of slot 0 up to 10.
  EXPECT_EQ(f.image.At(int(m0.ToPixel({0.5, 9.0}).x()), int(m0.ToPixel({0.5, 9.0}).y())),
            st.palette[0]);
  // Bar B only reaches 5: above it is background, not bar colour.
  EXPECT_EQ(testing::CountNearAround(f.image, st.palette[1], m0.ToPixel({1.5, 8.0}), 3), 0);
  EXPECT_GT(testing::CountNearAround(f.image, st.palette[1], m0.ToPixel({1.5, 4.0}), 3), 0);
  // Label colours stay with the label in the second panel (B first there).
  const AxisMap& m1 = f.panels[1];
  EXPECT_EQ(f.image.At(int(m1.ToPixel({0.5, 100}).x()), int(m1.ToPixel({0.5, 100}).y())),
            st.palette[1]);
}

TEST(BarChart, EmptyInputIsAnError) {
  EXPECT_THROW(DrawBarChart(BarChart{}), std::invalid_argument);
  BarChart c;
  c.metrics.push_back({"empty", "", {}});
  EXPECT_THROW(DrawBarChart(c), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::render
