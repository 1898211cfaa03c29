#include "rlnav/render/scene.h"

#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "rlnav/render/plots.h"

namespace rlnav::render {
namespace {

TEST(Obstacle, CentreAtInterpolatesAndHoldsTheEnds) {
  Obstacle o;
  o.centre = {5, 5};
  EXPECT_EQ(o.CentreAt(3.0), Eigen::Vector2d(5, 5));  // static
  o.path_times = {0.0, 2.0, 4.0};
  o.path = {{0, 0}, {2, 0}, {2, 4}};
  EXPECT_TRUE(o.CentreAt(1.0).isApprox(Eigen::Vector2d(1, 0)));
  EXPECT_TRUE(o.CentreAt(3.0).isApprox(Eigen::Vector2d(2, 2)));
  EXPECT_EQ(o.CentreAt(-1.0), Eigen::Vector2d(0, 0));
  EXPECT_EQ(o.CentreAt(9.0), Eigen::Vector2d(2, 4));
}

RobotSeries Named(std::string name, std::string group) {
  RobotSeries r;
  r.name = std::move(name);
  r.group = std::move(group);
  return r;
}

TEST(SeriesColors, GroupsShareAHueFamilyAndGroupsDiffer) {
  const Style style;
  const std::vector<RobotSeries> robots{Named("L1", "a"), Named("F1", "a"), Named("L2", "b"),
                                        Named("F2", "b"), Named("F1b", "a")};
  const auto c = SeriesColors(robots, style);
  EXPECT_EQ(c[0], style.palette[0]);  // leader keeps the group hue
  EXPECT_EQ(c[2], style.palette[1]);
  // A follower is a lighter shade of its leader's hue: same channel order, higher values.
  EXPECT_GT(c[1].r, c[0].r);
  EXPECT_GT(c[1].b, c[0].b);
  EXPECT_GE(c[1].b - c[1].r, 0);  // still bluest channel
  EXPECT_NE(c[1], c[4]);          // two followers of one group differ
  EXPECT_LT(c[4].b, c[0].b);      // second follower darker
}

TEST(SeriesColors, UngroupedSeriesAreAllDistinctBeyondThePalette) {
  std::vector<RobotSeries> robots;
  for (int i = 0; i < 25; ++i)
    robots.push_back(Named("ep" + std::to_string(i), ""));
  const auto c = SeriesColors(robots, Style{});
  std::set<std::tuple<int, int, int>> seen;
  for (const Color& k : c)
    seen.insert({k.r, k.g, k.b});
  EXPECT_EQ(seen.size(), c.size());
}

}  // namespace
}  // namespace rlnav::render
