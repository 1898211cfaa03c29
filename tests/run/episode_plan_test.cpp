// The evaluation plan (run/src/episode_plan.cpp): the seed and start of episode i for every door.
#include "rlnav/run/episode_plan.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

PlanRequest Request(int episodes, bool drawn_starts = false,
                    std::optional<std::uint64_t> first_seed = std::nullopt) {
  PlanRequest r;
  r.episodes = episodes;
  r.drawn_starts = drawn_starts;
  r.first_seed = first_seed;
  return r;
}

std::string Error(const Scenario& s, const PlanRequest& r) {
  try {
    MakeEpisodePlan(s, r);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

Scenario WithSeed40() {
  Scenario s = BuiltinScenario("navigation");
  s.evaluation.seed = 40;
  s.evaluation.seeds.clear();
  s.evaluation.starts.clear();
  return s;
}

TEST(EpisodePlanTest, TheScenariosSeedsAndStarts) {
  Scenario s = WithSeed40();
  EpisodePlan plan = MakeEpisodePlan(s);
  ASSERT_EQ(plan.size(), static_cast<std::size_t>(s.evaluation.episodes));
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_EQ(plan.seeds[i], 40 + i);
    EXPECT_TRUE(plan.starts[i].empty());
  }
  // A given count overrides evaluation.episodes; listed seeds and starts come first.
  s.evaluation.seeds = {7, 3};
  s.evaluation.starts = {Pose2{1.0, 2.0, 0.5}};
  plan = MakeEpisodePlan(s, Request(3));
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{7, 3, 42}));
  ASSERT_EQ(plan.starts.size(), 3u);
  ASSERT_EQ(plan.starts[0].size(), 1u);
  EXPECT_EQ(plan.starts[0][0].x, 1.0);
  EXPECT_EQ(plan.starts[0][0].theta, 0.5);
  EXPECT_TRUE(plan.starts[1].empty());
  EXPECT_TRUE(plan.starts[2].empty());
  // `rlnav eval --episodes N`: the scenario's seeds, every start drawn.
  plan = MakeEpisodePlan(s, Request(3, true));
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{7, 3, 42}));
  for (const auto& start : plan.starts)
    EXPECT_TRUE(start.empty());
}

TEST(EpisodePlanTest, GivenStartsSeedsOrAFirstSeed) {
  const Scenario s = WithSeed40();
  PlanRequest starts;
  starts.starts = {{Pose2{1, 0, 0}}, {Pose2{0, 1, 0}}};
  EpisodePlan plan = MakeEpisodePlan(s, starts);
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{40, 41}));
  EXPECT_EQ(plan.starts[1][0].y, 1.0);

  PlanRequest seeds;
  seeds.seeds = {9, 2, 2};
  plan = MakeEpisodePlan(s, seeds);
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{9, 2, 2}));
  EXPECT_TRUE(plan.starts[0].empty());

  const PlanRequest first = Request(2, false, 100);
  EXPECT_EQ(MakeEpisodePlan(s, first).seeds, (std::vector<std::uint64_t>{100, 101}));
}

TEST(EpisodePlanTest, BadRequestsNameTheField) {
  const Scenario s = WithSeed40();
  EXPECT_EQ(Error(s, Request(0, true)), "(accepted)");
  EXPECT_EQ(Error(s, Request(-1)), "episodes: expected 1 to 10000, got -1");
  EXPECT_EQ(Error(s, Request(10001)), "episodes: expected 1 to 10000, got 10001");
  PlanRequest mismatch = Request(3);
  mismatch.seeds = {1, 2};
  EXPECT_EQ(Error(s, mismatch), "episodes: 3 given with 2 seeds");
  PlanRequest both;
  both.seeds = {1};
  both.first_seed = 5;
  EXPECT_EQ(Error(s, both), "episodes: give at most one of starts, seeds and a first seed, got 2");
  EXPECT_EQ(Error(s, Request(0, false, 1)), "seeds: a first seed needs a number of episodes");
  // A first seed whose episodes would wrap past 2^64 (seed + i silently wrapped before).
  const std::uint64_t top = std::numeric_limits<std::uint64_t>::max();
  EXPECT_EQ(Error(s, Request(2, false, top)),
            "seeds: the first seed 18446744073709551615 + 1 passes 2^64 - 1");
  EXPECT_EQ(Error(s, Request(1, false, top)), "(accepted)");
  PlanRequest many;
  many.seeds.assign(10001, 1);
  EXPECT_EQ(Error(s, many), "seeds: expected 1 to 10000, got 10001");
}

}  // namespace
}  // namespace rlnav
