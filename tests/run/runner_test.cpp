// The run layer's runner (run/src/runner.cpp): a scenario's env, its agents' policies inside the
// deployment layers, and the recorded episodes of a plan.
#include "rlnav/run/runner.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/agents/controllers.h"

namespace rlnav {
namespace {

std::vector<double> Xs(const EpisodeRecord& r, std::size_t robot) {
  std::vector<double> xs;
  for (const RobotSample& s : r.robots.at(robot).samples)
    xs.push_back(s.x);
  return xs;
}

TEST(ScenarioRunnerTest, RunsThePlanAsRunEpisodeDoesByHand) {
  const std::vector<PolicySource> go = {{"go-to-goal", {}}};
  ScenarioRunner runner(BuiltinScenario("navigation"), go);
  EXPECT_EQ(runner.label(), "go-to-goal");
  EXPECT_TRUE(runner.shields().empty());
  const EpisodePlan plan = MakeEpisodePlan(runner.scenario());
  ASSERT_EQ(plan.size(), 10u);

  std::unique_ptr<EnvBase> env = Build(BuiltinScenario("navigation")).TakeEnv();
  agents::GoToGoalController controller;
  EpisodeRecorder recorder;
  for (std::size_t i : {0u, 7u}) {
    const EpisodeRecord by_hand =
        RunEpisode(*env, controller, plan.seeds[i], plan.starts[i], recorder);
    const EpisodeRecord run = runner.Run(plan, i);
    EXPECT_EQ(run.seed, by_hand.seed);
    EXPECT_EQ(run.reason, by_hand.reason);
    EXPECT_EQ(Xs(run, 0), Xs(by_hand, 0));
    // From the plan's start: the first sample is the scenario's start i.
    EXPECT_EQ(run.robots[0].samples.front().x, runner.scenario().evaluation.starts[i].x);
  }
  EXPECT_THROW(runner.Run(plan, 10), std::invalid_argument);
}

TEST(ScenarioRunnerTest, TheShieldAsTheScenarioSaysOffOrRequired) {
  ScenarioRunner shielded(BuiltinScenario("follower_deploy"), std::vector<PolicySource>{});
  EXPECT_EQ(shielded.label(), "follower_sac.policy + shield");
  ASSERT_EQ(shielded.shields().size(), 1u);
  // Trial 2 (index 1) of follower_deploy is the one the policy alone fails and the shield saves
  // (tools_eval_command_test TheFollowerShieldTurnsTrialTwoIntoASuccess).
  const EpisodePlan plan = MakeEpisodePlan(shielded.scenario());
  const EpisodeRecord with = shielded.Run(plan, 1);
  ASSERT_GT(shielded.interventions(), 0);

  ScenarioRunner alone(BuiltinScenario("follower_deploy"), std::vector<PolicySource>{},
                       ShieldChoice::kOff);
  EXPECT_EQ(alone.label(), "follower_sac.policy");
  EXPECT_TRUE(alone.shields().empty());
  EXPECT_FALSE(alone.scenario().follower_shield.enabled);  // what ran, as scenario.yaml says
  EXPECT_EQ(alone.interventions(), 0);
  const EpisodeRecord without = alone.Run(plan, 1);
  EXPECT_NE(Xs(with, 1), Xs(without, 1));
  EXPECT_TRUE(with.success);
  EXPECT_FALSE(without.success);

  try {
    ScenarioRunner(BuiltinScenario("navigation"), std::vector<PolicySource>{},
                   ShieldChoice::kRequired);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "shield: scenario 'navigation' has no follower_shield");
  }
}

TEST(ScenarioRunnerTest, PoliciesMadeByTheCallerOnePerAgent) {
  std::vector<NamedPolicy> policies;
  policies.push_back({std::make_unique<agents::FollowerController>(), "mine"});
  ScenarioRunner runner(BuiltinScenario("follower_deploy"), std::move(policies));
  EXPECT_EQ(runner.label(), "mine + shield");
  EXPECT_EQ(runner.policy_label(0), "mine + shield");
  EXPECT_THROW(ScenarioRunner(BuiltinScenario("navigation"), std::vector<NamedPolicy>{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rlnav
