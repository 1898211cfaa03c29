// rlnav::scenario_files alone: loading, validating and writing a scenario link neither the agents
// nor the encoder nor the networks (this test links only that library, so a loader that needed
// them would not link), and every built-in scenario loads, validates and reads back as written.
#include <string>

#include <gtest/gtest.h>

#include "rlnav/scenarios/scenario.h"

namespace rlnav {
namespace {

TEST(ScenarioFilesTest, EveryBuiltinScenarioLoadsValidatesAndReadsBackWithoutTheAgents) {
  const std::vector<std::string> names = BuiltinScenarioNames();
  ASSERT_GE(names.size(), 10u);
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Scenario s = BuiltinScenario(name);
    EXPECT_NO_THROW(Validate(s));
    const std::string text = EmitScenario(s);
    EXPECT_EQ(EmitScenario(ParseScenario(text, name + ".yaml")), text);
    EXPECT_EQ(TrainingScenarioText(s, "sac"), TrainingScenarioText(ParseScenario(text), "sac"));
  }
  // The training defaults are the header-only schema's (no trainer linked).
  const Scenario leader = BuiltinScenario("leader_train");
  EXPECT_EQ(TrainerConfigFor(leader, "sac").stop_score, 1600.0);
  EXPECT_EQ(TrainerConfigFor(BuiltinScenario("navigation"), "td3").average_window, 50);
}

TEST(ScenarioFilesTest, ABadValueIsRefusedAtItsKey) {
  try {
    ParseScenario("env: leader\nagent: {sac: {tau: 2}}\n", "s.yaml");
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), "s.yaml:2:20: agent.sac.tau: expected 0 < value <= 1, got 2");
  }
}

}  // namespace
}  // namespace rlnav
