#include "rlnav/env/schema.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/formation_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"

namespace rlnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::nan("");

TEST(RangeTest, ContainsHonoursOpenAndClosedBoundsAndRefusesNanAndInfinity) {
  const Range positive = Range::Positive();
  EXPECT_FALSE(positive.Contains(0.0));
  EXPECT_TRUE(positive.Contains(1e-300));
  EXPECT_FALSE(positive.Contains(kInf));
  EXPECT_FALSE(positive.Contains(kNan));
  const Range non_negative = Range::NonNegative();
  EXPECT_TRUE(non_negative.Contains(0.0));
  EXPECT_FALSE(non_negative.Contains(-1e-300));
  EXPECT_TRUE(Range::Finite().Contains(-1e300));
  EXPECT_FALSE(Range::Finite().Contains(-kInf));
  const Range unit = Range::LeftOpen(0.0, 1.0);
  EXPECT_FALSE(unit.Contains(0.0));
  EXPECT_TRUE(unit.Contains(1.0));
  const Range open = Range::Open(0.0, 2.5);
  EXPECT_FALSE(open.Contains(2.5));
  EXPECT_TRUE(open.Contains(2.4999));
  const Range closed = Range::Closed(0.0, 10.0);
  EXPECT_TRUE(closed.Contains(10.0));
  EXPECT_FALSE(closed.Contains(10.000001));
  EXPECT_FALSE(closed.Contains(kNan));
}

TEST(RangeTest, MessagesAndDocsSpellTheBounds) {
  EXPECT_EQ(Range::Positive().Expected(), "a finite value > 0");
  EXPECT_EQ(Range::NonNegative().Expected(), "a finite value >= 0");
  EXPECT_EQ(Range::Finite().Expected(), "a finite value");
  EXPECT_EQ(Range::LeftOpen(0.0, 1.0).Expected(), "0 < value <= 1");
  EXPECT_EQ(Range::Closed(0.0, 10.0, "the smaller workspace.half_extent").Expected(),
            "0 <= value <= 10 (the smaller workspace.half_extent)");
  EXPECT_EQ(Range::Positive().Doc(), "finite > 0");
  EXPECT_EQ(Range::NonNegative().Doc(), "finite ≥ 0");
  EXPECT_EQ(Range::Finite().Doc(), "finite");
  EXPECT_EQ(Range::Open(0.0, 2.5, "why", "the smaller `half_extent`").Doc(),
            "0 < value < the smaller `half_extent`");
  EXPECT_EQ(Range::Closed(-1.0, 1.0).Doc(), "-1 ≤ value ≤ 1");
  const IntRange steps = IntRange::Between(1, kMaxEpisodeSteps);
  EXPECT_EQ(steps.Expected(0), ">= 1");
  EXPECT_EQ(steps.Expected(kMaxEpisodeSteps + 1), "<= 100000");
  EXPECT_EQ(steps.Doc(), "1 … 100,000");
  EXPECT_EQ(IntRange::AtLeast(1000000).Doc(), "≥ 1,000,000");
  EXPECT_EQ(IntRange::AtLeast(-5).Doc(), "≥ -5");
}

std::string ValidationError(auto config) {
  try {
    ValidateConfig(config, "config.");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ValidateConfigTest, TheDefaultsAreValid) {
  EXPECT_NO_THROW(ValidateConfig(NavigationConfig{}));
  EXPECT_NO_THROW(ValidateConfig(LeaderConfig{}));
  EXPECT_NO_THROW(ValidateConfig(FollowerConfig{}));
  EXPECT_NO_THROW(ValidateConfig(FormationConfig{}));
}

TEST(ValidateConfigTest, NamesTheFirstFieldOutOfRangeWithItsPath) {
  NavigationConfig nav;
  nav.reward.goal_tolerance = -0.1;
  EXPECT_EQ(ValidationError(nav),
            "config.reward.goal_tolerance: expected a finite value > 0, got -0.1");
  nav = {};
  nav.max_steps = 0;
  EXPECT_EQ(ValidationError(nav), "config.max_steps: expected >= 1, got 0");
  nav = {};
  nav.start_radius = 2.5;  // the disc must lie inside the +-2.5 m workspace
  EXPECT_EQ(ValidationError(nav),
            "config.start_radius: expected 0 < value < 2.5 (the smaller workspace.half_extent: "
            "starts are drawn in this disc), got 2.5");
  nav = {};
  nav.start_radius = 0.5;  // inside the workspace, but no start is far enough from the goal
  EXPECT_EQ(ValidationError(nav),
            "config.start_radius: expected > start_min_goal_distance, got 0.5");
  nav = {};
  nav.world.robots.push_back(nav.world.robots[0]);
  nav.world.robots[1].name = "second";
  EXPECT_EQ(ValidationError(nav), "config.world.robots: expected exactly 1 robot, got 2");

  FollowerConfig follower;
  follower.leader.world.robots[0].mass = -1.0;  // the world's own check, under the part's path
  EXPECT_EQ(ValidationError(follower),
            "config.leader.world.robots[0].mass: expected 1e-06 <= value <= 1000000 (kg), got -1");
  follower = {};
  follower.follower.inertia = 0.0;  // the body, as the only robot of a world
  EXPECT_EQ(ValidationError(follower),
            "config.follower.inertia: expected 1e-12 <= value <= 1000000000 (kg m^2), got 0");
  follower = {};
  follower.follower_name.clear();
  EXPECT_EQ(ValidationError(follower), "config.follower.name: expected a non-empty name");
  follower = {};
  follower.leader.reward.collision_distance = kNan;
  EXPECT_EQ(ValidationError(follower),
            "config.leader.reward.collision_distance: expected a finite value >= 0, got nan");

  FormationConfig formation;
  formation.slots.clear();
  EXPECT_EQ(ValidationError(formation), "config.slots: expected at least one slot, got 0");
  // Issue 29: 1,000 slots passed and ran for minutes; the followers are capped as the obstacles.
  formation.slots.assign(kMaxFormationFollowers, Eigen::Vector2d(-1.0, 0.0));
  EXPECT_EQ(ValidationError(formation), "(no error)");
  formation.slots.emplace_back(-2.0, 0.0);
  EXPECT_EQ(ValidationError(formation),
            "config.slots: expected at most 16 slots (one follower each), got 17");
  formation = {};
  formation.slots[1].y() = kInf;
  EXPECT_EQ(ValidationError(formation), "config.slots[1][1]: expected a finite value, got inf");
  formation = {};
  formation.follower.spawn_heading_spread = 4.0;
  EXPECT_EQ(ValidationError(formation),
            "config.follower.spawn_heading_spread: expected 0 <= value <= 3.141592654 (pi), got 4");

  LeaderConfig leader;
  for (int i = 0; i <= kMaxWorldObstacles; ++i)
    leader.world.obstacles.push_back(leader.world.obstacles[0]);
  EXPECT_EQ(ValidationError(leader),
            "config.world.obstacles: expected at most 100 obstacles, got " +
                std::to_string(5 + kMaxWorldObstacles + 1));
}

TEST(ValidateConfigTest, TheEnvConstructorsCheckTheSameSchema) {
  try {
    NavigationEnv nav([] {
      NavigationConfig c;
      c.reward.success = kNan;
      return c;
    }());
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "navigation: reward.success: expected a finite value, got nan");
  }
  FollowerConfig follower;
  follower.max_steps = kMaxEpisodeSteps + 1;
  try {
    FollowerEnv env(follower, nullptr, nullptr);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "follower: max_steps: expected <= 100000, got 100001");
  }
}

}  // namespace
}  // namespace rlnav
