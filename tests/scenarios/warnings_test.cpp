// ScenarioWarnings (scenarios/src/warnings.cpp): which scenarios are warned about and in what
// words, that the loader prints each warning once per load, and that what the warning says about
// the navigation env is so.
#include <algorithm>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/scenarios/build.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

// The navigation scenario with obstacles on the x axis between x = 0.5 and 1.1 (the first a circle
// of radius 0.3 at (0.8, 0)), as a scenario file's text.
std::string NavigationWithObstacles(int count) {
  std::string text = "base: ";
  text += RLNAV_SOURCE_DIR;
  text += "/scenarios/navigation.yaml\nconfig:\n  world:\n    obstacles:\n";
  for (int i = 0; i < count; ++i) {
    text += "      - {shape: circle, center: [0.8, ";
    text += std::to_string(1.0 * i);
    text += "], radius: 0.3}\n";
  }
  return text;
}

constexpr const char* kWhy =
    "the navigation env's agent does not observe obstacles (Eq. 3.5) and they are not collisions "
    "(d_min is inf, collision_rate 0, min_clearance null); they only block the robot. Use env: "
    "leader for obstacle avoidance";

TEST(ScenarioWarnings, NoBuiltInScenarioHasOne) {
  for (const std::string& name : BuiltinScenarioNames()) {
    testing::internal::CaptureStderr();
    const Scenario s = BuiltinScenario(name);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << name;
    EXPECT_TRUE(ScenarioWarnings(s).empty()) << name;
  }
}

TEST(ScenarioWarnings, ANavigationWorldWithObstaclesIsNamedWithItsFileAndCount) {
  testing::internal::CaptureStderr();
  const Scenario one = ParseScenario(NavigationWithObstacles(1), "one.yaml");
  const Scenario three = ParseScenario(NavigationWithObstacles(3), "three.yaml");
  testing::internal::GetCapturedStderr();
  std::string expected = "one.yaml: 1 obstacle: ";
  expected += kWhy;
  EXPECT_EQ(ScenarioWarnings(one), std::vector<std::string>{expected});
  expected = "three.yaml: 3 obstacles: ";
  expected += kWhy;
  EXPECT_EQ(ScenarioWarnings(three), std::vector<std::string>{expected});

  // A scenario made in code is named by its name; obstacles in any other env are what it is for.
  Scenario code;
  code.name = "in_code";
  std::get<NavigationConfig>(code.config).world.obstacles.emplace_back();
  ASSERT_EQ(ScenarioWarnings(code).size(), 1u);
  EXPECT_EQ(ScenarioWarnings(code)[0].rfind("scenario 'in_code': 1 obstacle: ", 0), 0u);
  code.config = LeaderConfig{};
  ASSERT_FALSE(code.world().obstacles.empty());
  EXPECT_TRUE(ScenarioWarnings(code).empty());
}

class ScenarioWarningsFileTest : public test::ScratchDirTest {};

// Every door goes through the loader (the `rlnav` commands, the Python binding): it prints each
// warning once to stderr, for the scenario as loaded (a `base:` chain is one scenario), naming the
// file as given.
TEST_F(ScenarioWarningsFileTest, TheLoaderPrintsEachWarningOncePerLoad) {
  Write("obstacles.yaml", NavigationWithObstacles(2));
  Write("derived.yaml", "base: obstacles.yaml\nname: derived\n");
  const fs::path derived = dir_ / "derived.yaml";

  testing::internal::CaptureStderr();
  const Scenario loaded = LoadScenario(derived);
  const std::string printed = testing::internal::GetCapturedStderr();
  ASSERT_EQ(ScenarioWarnings(loaded).size(), 1u);
  std::string line = "warning: ";
  line += ScenarioWarnings(loaded)[0];
  line += '\n';
  EXPECT_EQ(printed, line);
  std::string named = derived.string();
  named += ": 2 obstacles: ";
  EXPECT_EQ(printed.find(named), std::string("warning: ").size()) << printed;

  testing::internal::CaptureStderr();
  LoadScenarioByName(derived.string());
  EXPECT_EQ(testing::internal::GetCapturedStderr(), printed);

  testing::internal::CaptureStderr();
  ParseScenario(NavigationWithObstacles(2), "text.yaml");
  std::string parsed = "warning: text.yaml: 2 obstacles: ";
  parsed += kWhy;
  parsed += '\n';
  EXPECT_EQ(testing::internal::GetCapturedStderr(), parsed);

  // Building, emitting and validating print nothing more.
  testing::internal::CaptureStderr();
  Build(loaded);
  EmitScenario(loaded);
  Validate(loaded);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

// What the warning says, checked on the env: an observation of Eq. 3.5 only (6 values), d_min
// +inf and no collision while the robot drives into the obstacle, which stops it.
TEST(ScenarioWarnings, TheNavigationEnvDoesNotSeeOrCountItsObstacles) {
  testing::internal::CaptureStderr();
  const Scenario s = ParseScenario(NavigationWithObstacles(1), "one.yaml");
  testing::internal::GetCapturedStderr();
  std::unique_ptr<Env> env = Build(s).TakeSingleAgentEnv();
  EXPECT_EQ(env->observation_space().size(), 6);
  const Pose2 start{1.7, 0.0, std::numbers::pi};  // facing the goal, the obstacle in between
  env->SetNextStart({&start, 1});
  env->Reset(1);
  const Eigen::Vector2d full_ahead(1.0, 0.0);
  double closest_x = start.x;
  for (int k = 0; k < 100; ++k) {
    const StepResult r = env->Step(full_ahead);
    EXPECT_EQ(r.info.d_min, std::numeric_limits<double>::infinity()) << "step " << k;
    EXPECT_NE(r.info.reason, TerminationReason::kCollision) << "step " << k;
    EXPECT_FALSE(r.terminated) << "step " << k;
    closest_x = std::min(closest_x, env->world()->robot_state(0).x);
  }
  // The robot (radius 0.1) stops at the obstacle's edge (x = 1.1), 1.2 m short of the goal.
  EXPECT_GT(closest_x, 1.1);
  EXPECT_LT(closest_x, 1.3);
}

}  // namespace
}  // namespace rlnav
