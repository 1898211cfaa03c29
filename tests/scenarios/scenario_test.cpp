#include "rlnav/scenarios/scenario.h"

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/env/check_env.h"
#include "rlnav/io/file_io.h"
#include "rlnav/scenarios/world_yaml.h"

namespace rlnav {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(RLNAV_SOURCE_DIR) / "scenarios";

std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("rlnav_scenario_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void Write(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text);
}

std::string LoadError(const std::filesystem::path& path) {
  try {
    LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string ParseError(const std::string& text) {
  try {
    ParseScenario(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// --- every shipped scenario ---

TEST(ScenarioFilesTest, EveryFileLoadsBuildsItsEnvAndPassesCheckEnv) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().stem().string());
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, BuiltinScenarioNames());
  ASSERT_GE(files.size(), 9u);
  for (const std::string& name : files) {
    SCOPED_TRACE(name);
    const Scenario s = BuiltinScenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.description.empty());
    if (s.kind == EnvKind::kFormation) {
      std::unique_ptr<FormationEnv> env = MakeFormationEnv(s);
      const MultiResetResult r = env->Reset(1);
      ASSERT_EQ(static_cast<int>(r.observations.size()), env->num_agents());
      const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2, env->num_agents());
      const MultiStepResult step = env->Step(zero);
      EXPECT_EQ(step.rewards.size(), r.observations.size());
      EXPECT_TRUE(std::isfinite(step.rewards[0]));
      continue;
    }
    std::unique_ptr<Env> env = MakeEnv(s);
    EXPECT_EQ(env->name(), ToString(s.kind));
    const ResetResult r = env->Reset(s.evaluation.SeedOf(0));
    EXPECT_TRUE(env->observation_space().Contains(r.observation));
    const StepResult step = env->Step(Eigen::Vector2d(0.5, 0.1));
    EXPECT_TRUE(std::isfinite(step.reward));
    EXPECT_TRUE(env->observation_space().Contains(step.observation));
    CheckEnvOptions options;
    options.random_steps = 600;
    options.trajectory_steps = 100;
    const CheckEnvReport report = CheckEnv(*env, options);
    EXPECT_TRUE(report.passed()) << report.Summary();
  }
}

TEST(ScenarioFilesTest, ThesisValuesOfTheBuiltins) {
  const Scenario nav = BuiltinScenario("navigation");
  EXPECT_EQ(nav.kind, EnvKind::kNavigation);
  EXPECT_EQ(nav.navigation.world.workspace.half_extent, Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(nav.navigation.max_steps, 300);
  EXPECT_EQ(nav.navigation.reward.success, 500.0);
  ASSERT_EQ(nav.evaluation.starts.size(), 10u);  // Table 5.1: 10 trials
  EXPECT_EQ(nav.evaluation.starts[2].y, 1.8);

  const Scenario leader = BuiltinScenario("leader_train");
  ASSERT_EQ(leader.leader.world.obstacles.size(), 5u);  // Table 4.7
  EXPECT_EQ(leader.leader.world.obstacles[0].velocity, Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(leader.leader.world.obstacles[4].radius, 0.8);
  EXPECT_EQ(leader.leader.obstacle_jitter, 1.0);
  EXPECT_EQ(leader.leader.reward.park, 2000.0);

  const Scenario thesis = BuiltinScenario("triangle_thesis");
  EXPECT_EQ(thesis.kind, EnvKind::kFormation);
  EXPECT_EQ(thesis.formation.spawn, FormationSpawn::kThesis);
  ASSERT_EQ(thesis.formation.slots.size(), 2u);
  EXPECT_EQ(thesis.formation.slots[0], Eigen::Vector2d(-1.0, 0.75));
  EXPECT_EQ(thesis.formation.slots[1], Eigen::Vector2d(-1.0, -0.75));
  EXPECT_EQ(BuiltinScenario("triangle_near_slots").formation.spawn, FormationSpawn::kNearSlots);

  const Scenario dense = BuiltinScenario("dense_moving");
  int moving = 0;
  for (const ObstacleConfig& o : dense.leader.world.obstacles)
    moving += o.motion != ObstacleMotion::kStatic;
  EXPECT_GE(moving, 10);
  EXPECT_GT(static_cast<int>(dense.leader.world.obstacles.size()),
            dense.leader.world.sensor.max_rows);
  int boxes = 0;
  for (const ObstacleConfig& o : BuiltinScenario("corridor_boxes").leader.world.obstacles)
    boxes += o.shape == ObstacleShape::kBox;
  EXPECT_EQ(boxes, 5);
}

// Two leader configs, compared through their emitted text (which writes every key).
std::string ConfigText(Scenario s) {
  s.name = "x";
  s.description.clear();
  s.evaluation = {};
  return EmitScenario(s);
}

TEST(ScenarioFilesTest, LeaderDeployDiffersFromTrainExactlyAsSpec5) {
  const Scenario train = BuiltinScenario("leader_train");
  Scenario deploy = BuiltinScenario("leader_deploy");
  EXPECT_EQ(deploy.kind, EnvKind::kLeader);
  EXPECT_EQ(deploy.evaluation.episodes, 20);  // Table 5.2
  std::vector<ObstacleConfig>& obstacles = deploy.leader.world.obstacles;
  ASSERT_EQ(obstacles.size(), 4u);
  // Obstacle 1 at 0.75 m/s (was 0.50), obstacle 3 removed.
  EXPECT_EQ(obstacles[0].velocity, Eigen::Vector2d(0.75, 0.0));
  EXPECT_EQ(obstacles[2].center, Eigen::Vector2d(-4.0, -2.0));
  // Undo exactly those two changes: what is left must equal the training scenario.
  obstacles[0].velocity = {0.5, 0.0};
  obstacles.insert(obstacles.begin() + 2, train.leader.world.obstacles[2]);
  EXPECT_EQ(ConfigText(deploy), ConfigText(train));
}

TEST(ScenarioFilesTest, FollowerDeployDiffersFromTrainExactlyAsSpec5) {
  const Scenario train = BuiltinScenario("follower_train");
  Scenario deploy = BuiltinScenario("follower_deploy");
  EXPECT_EQ(deploy.evaluation.episodes, 20);  // Table 5.3
  std::vector<ObstacleConfig>& obstacles = deploy.follower.leader.world.obstacles;
  ASSERT_EQ(obstacles.size(), 5u);
  // Obstacle 2 at 0.40 m/s (was 0.25), obstacle 5 radius 0.60 (was 0.80).
  EXPECT_EQ(obstacles[1].velocity, Eigen::Vector2d(0.0, 0.40));
  EXPECT_EQ(obstacles[4].radius, 0.60);
  obstacles[1].velocity = {0.0, 0.25};
  obstacles[4].radius = 0.80;
  EXPECT_EQ(ConfigText(deploy), ConfigText(train));
  // The follower's own settings are inherited from the train file.
  EXPECT_EQ(deploy.follower.max_steps, 600);
  EXPECT_EQ(deploy.follower.slot, Eigen::Vector2d(-1.0, 0.0));
}

TEST(ScenarioFilesTest, NamesAndPaths) {
  EXPECT_EQ(ScenarioPath("navigation"), ScenarioDirectory() / "navigation.yaml");
  EXPECT_EQ(LoadScenarioByName("leader_deploy").leader.world.obstacles.size(), 4u);
  EXPECT_EQ(LoadScenarioByName((kScenarios / "leader_deploy.yaml").string()).name, "leader_deploy");
  try {
    ScenarioPath("no_such_scenario");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario 'no_such_scenario' (built-in: "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("leader_train"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakeEnv(BuiltinScenario("triangle_thesis")), std::invalid_argument);
  EXPECT_THROW(MakeFormationEnv(BuiltinScenario("navigation")), std::invalid_argument);
}

// --- defaults and inheritance ---

TEST(ScenarioTest, KeysLeftOutKeepTheStructDefaults) {
  const Scenario s = ParseScenario("env: leader\n", "dir/minimal.yaml");
  EXPECT_EQ(s.name, "minimal");  // the file's stem
  const LeaderConfig defaults;
  EXPECT_EQ(ConfigText(s), [&] {
    Scenario d;
    d.kind = EnvKind::kLeader;
    d.leader = defaults;
    return ConfigText(d);
  }());
  EXPECT_EQ(s.leader.world.obstacles.size(), 5u);  // LeaderConfig's default world: Table 4.7
  EXPECT_EQ(s.encoder.rows, 5);
  EXPECT_EQ(s.evaluation.episodes, 10);
  EXPECT_EQ(s.evaluation.SeedOf(3), 4u);  // seed 1 + 3

  // A partial world overrides the default world key by key: the robot and obstacles stay.
  const Scenario n = ParseScenario("env: navigation\nconfig: {world: {sensor: {range: 3}}}\n");
  EXPECT_EQ(n.navigation.world.workspace.half_extent, Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(n.navigation.world.robots.size(), 1u);
  EXPECT_EQ(n.navigation.world.sensor.range, 3.0);
}

TEST(ScenarioTest, BaseOverridesNestedKeysAndReplacesLists) {
  const std::filesystem::path dir = TempDir("inherit");
  std::filesystem::create_directories(dir / "sub");
  Write(dir / "base.yaml",
        "env: leader\n"
        "description: the base\n"
        "config:\n"
        "  max_steps: 123\n"
        "  reward: {park: 1.0, step: -2.0}\n"
        "  world:\n"
        "    sensor: {range: 4.0}\n"
        "    obstacles:\n"
        "      - {center: [1, 1], radius: 0.3}\n"
        "      - {center: [2, 2], radius: 0.4}\n"
        "encoder: {rows: 3}\n"
        "evaluation: {episodes: 2, seeds: [7, 8]}\n");
  Write(dir / "sub/derived.yaml",
        "base: ../base.yaml\n"
        "config:\n"
        "  reward: {step: -3.0}\n"
        "  world:\n"
        "    obstacles:\n"
        "      - {center: [5, 5], radius: 0.6}\n");
  const Scenario s = LoadScenario(dir / "sub/derived.yaml");
  EXPECT_EQ(s.kind, EnvKind::kLeader);             // inherited
  EXPECT_EQ(s.name, "derived");                    // not inherited
  EXPECT_EQ(s.description, "");                    // not inherited
  EXPECT_EQ(s.leader.max_steps, 123);              // inherited scalar
  EXPECT_EQ(s.leader.reward.park, 1.0);            // sibling of an overridden key, kept
  EXPECT_EQ(s.leader.reward.step, -3.0);           // nested key overridden
  EXPECT_EQ(s.leader.reward.progress, 40.0);       // default
  EXPECT_EQ(s.leader.world.sensor.range, 4.0);     // nested map merged
  ASSERT_EQ(s.leader.world.obstacles.size(), 1u);  // list replaced, not appended
  EXPECT_EQ(s.leader.world.obstacles[0].radius, 0.6);
  EXPECT_EQ(s.encoder.rows, 3);
  EXPECT_EQ(s.evaluation.SeedOf(1), 8u);
}

TEST(ScenarioTest, ErrorsNameTheFileThatHasTheValue) {
  const std::filesystem::path dir = TempDir("layers");
  Write(dir / "base.yaml",
        "env: leader\n"
        "config:\n"
        "  world:\n"
        "    obstacles:\n"
        "      - {center: [1, 1], radius: -0.3}\n");
  Write(dir / "derived.yaml", "base: base.yaml\nconfig: {max_steps: 50}\n");
  // The bad radius is only in the base file: reported there, at its line.
  EXPECT_NE(LoadError(dir / "derived.yaml")
                .find("base.yaml:5:34: config.world.obstacles[0].radius: expected"),
            std::string::npos)
      << LoadError(dir / "derived.yaml");

  // The derived file replaces the list with a bad one: reported in the derived file.
  Write(dir / "derived2.yaml",
        "base: base.yaml\n"
        "config:\n"
        "  world:\n"
        "    obstacles: [{center: [1, 1], radius: -2}]\n");
  EXPECT_NE(LoadError(dir / "derived2.yaml")
                .find("derived2.yaml:4:42: config.world.obstacles[0].radius: expected"),
            std::string::npos)
      << LoadError(dir / "derived2.yaml");

  // A bad value set by the derived file over a good base value.
  Write(dir / "good.yaml", "env: navigation\nconfig: {max_steps: 10}\n");
  Write(dir / "derived3.yaml", "base: good.yaml\nconfig:\n  max_steps: 0\n");
  EXPECT_NE(LoadError(dir / "derived3.yaml").find("derived3.yaml:3:14: config.max_steps: expected"),
            std::string::npos)
      << LoadError(dir / "derived3.yaml");

  // A syntax error inside the base is reported in the base.
  Write(dir / "broken.yaml", "env: leader\nconfig: [\n");
  Write(dir / "derived4.yaml", "base: broken.yaml\n");
  EXPECT_NE(LoadError(dir / "derived4.yaml").find("broken.yaml:3:1: YAML syntax error"),
            std::string::npos)
      << LoadError(dir / "derived4.yaml");
}

// --- malformed files ---

struct BadScenario {
  const char* name;
  std::string text;
  std::string message;  // expected substring, with file:line:column
};

class MalformedScenarioTest : public ::testing::TestWithParam<BadScenario> {};

TEST_P(MalformedScenarioTest, GivesItsSpecificMessage) {
  EXPECT_NE(ParseError(GetParam().text).find(GetParam().message), std::string::npos)
      << "got: " << ParseError(GetParam().text);
}

std::string ManyObstacles(int n) {
  std::string text = "env: leader\nconfig:\n  world:\n    obstacles:\n";
  for (int i = 0; i < n; ++i) {
    text += "      - {center: [" + std::to_string(-9.0 + 0.18 * i) + ", 5], radius: 0.05}\n";
  }
  return text;
}

INSTANTIATE_TEST_SUITE_P(
    Table, MalformedScenarioTest,
    ::testing::Values(
        BadScenario{"UnknownTopLevelKey", "env: leader\nagent: sac\n",
                    "s.yaml:2:1: agent: unknown key (expected one of: name, description, base, "
                    "env, config, encoder, leader_policy, evaluation)"},
        BadScenario{"UnknownNestedKey", "env: leader\nconfig:\n  reward: {parking: 1}\n",
                    "s.yaml:3:12: config.reward.parking: unknown key (expected one of: park,"},
        BadScenario{"UnknownEnv", "env: racing\n",
                    "s.yaml:1:6: env: expected one of: navigation, leader, follower, formation, "
                    "got 'racing'"},
        BadScenario{"MissingEnv", "name: x\n", "s.yaml:1:1: env: missing required key"},
        BadScenario{"WrongType", "env: leader\nconfig: {max_steps: many}\n",
                    "s.yaml:2:21: config.max_steps: expected an integer, got 'many'"},
        BadScenario{"QuotedNumber", "env: navigation\nconfig: {start_radius: \"2\"}\n",
                    "s.yaml:2:24: config.start_radius: expected a number, got a quoted string '2'"},
        BadScenario{
            "NegativeRadius",
            "env: leader\nconfig:\n  world:\n    obstacles:\n"
            "      - {center: [1, 1], radius: -0.5}\n",
            "s.yaml:5:34: config.world.obstacles[0].radius: expected a finite value > 0, got -0.5"},
        BadScenario{"TooManyObstacles", ManyObstacles(kMaxScenarioObstacles + 1),
                    "s.yaml:4:5: config.world.obstacles: expected at most 100 obstacles, got "
                    "101"},
        BadScenario{"MissingRobot", "env: navigation\nconfig:\n  world: {robots: []}\n",
                    "s.yaml:3:11: config.world.robots: expected at least one robot, got 0"},
        BadScenario{"RobotWithoutPose",
                    "env: navigation\nconfig:\n  world:\n    robots:\n"
                    "      - {name: r}\n",
                    "s.yaml:5:9: config.world.robots[0].pose: missing required key"},
        BadScenario{"EnvRangeCheck", "env: leader\nconfig:\n  obstacle_jitter: -1\n",
                    "s.yaml:3:20: config.obstacle_jitter: expected >= 0"},
        BadScenario{"StartRadius", "env: navigation\nconfig: {start_radius: 0.5}\n",
                    "s.yaml:2:24: config.start_radius: expected > start_min_goal_distance"},
        BadScenario{"FollowerBody",
                    "env: follower\nleader_policy: {kind: constant, action: [0, "
                    "0]}\nconfig:\n  follower: {mass: -1}\n",
                    "s.yaml:4:20: config.follower.mass: expected a finite value > 0, got -1"},
        BadScenario{"FollowerLeaderPart", "env: follower\nconfig:\n  leader: {max_steps: 0}\n",
                    "s.yaml:3:23: config.leader.max_steps: expected >= 1"},
        BadScenario{"FormationSlotKey", "env: formation\nconfig:\n  follower: {slot: [1, 2]}\n",
                    "s.yaml:3:14: config.follower.slot: key does not apply to env 'formation'"},
        BadScenario{"FormationNoSlots", "env: formation\nconfig: {slots: []}\n",
                    "s.yaml:2:10: config.slots: expected at least one"},
        BadScenario{"FormationSpawn", "env: formation\nconfig: {spawn: far}\n",
                    "s.yaml:2:17: config.spawn: expected one of: near_slots, thesis, got 'far'"},
        BadScenario{"EncoderRows", "env: leader\nencoder: {rows: 11}\n",
                    "s.yaml:2:17: encoder.rows: expected 1 <= rows <= input_rows"},
        BadScenario{"EncoderOnNavigation", "env: navigation\nencoder: {rows: 2}\n",
                    "s.yaml:2:1: encoder: key does not apply to env 'navigation'"},
        BadScenario{"LeaderPolicyOnLeader",
                    "env: leader\nleader_policy: {kind: constant, action: [0, 0]}\n",
                    "s.yaml:2:1: leader_policy: key does not apply to env 'leader'"},
        BadScenario{"LeaderPolicyAction",
                    "env: follower\nleader_policy: {kind: constant, action: [2, 0]}\n",
                    "s.yaml:2:33: leader_policy.action: expected [a_F, a_T] each in [-1, 1], got "
                    "[2, 0]"},
        BadScenario{"NegativeSeed", "env: leader\nevaluation: {seed: -4}\n",
                    "s.yaml:2:20: evaluation.seed: expected an integer >= 0, got '-4'"},
        BadScenario{"SeedsPerEpisode", "env: leader\nevaluation: {episodes: 3, seeds: [1, 2]}\n",
                    "s.yaml:2:27: evaluation.seeds: expected one seed per episode (episodes: 3), "
                    "got 2"},
        BadScenario{"StartOutside",
                    "env: navigation\nevaluation:\n  episodes: 1\n  starts: [[3, 0, 0]]\n",
                    "s.yaml:4:12: evaluation.starts[0]: expected a finite pose inside the "
                    "workspace (|x| < 2.5, |y| < 2.5), got [3, 0, 0]"},
        BadScenario{"StartsOnFollower",
                    "env: follower\nevaluation:\n  episodes: 1\n  starts: [[0, 0, 0]]\n",
                    "s.yaml:4:3: evaluation.starts: key does not apply to env 'follower'"},
        BadScenario{"TopLevelList", "- env: leader\n",
                    "s.yaml:1:1: expected a map (a scenario file), got a list of 1 item"},
        BadScenario{"BaseNotAString", "base: [a]\nenv: leader\n",
                    "s.yaml:1:1: base: expected a string, got a list of 1 item"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) { return std::string(info.param.name); });

TEST(MalformedScenarioFilesTest, UnreadableFileBadBaseAndCycles) {
  const std::filesystem::path dir = TempDir("bad_files");
  EXPECT_NE(LoadError(dir / "missing.yaml").find("missing.yaml: cannot read file"),
            std::string::npos)
      << LoadError(dir / "missing.yaml");

  Write(dir / "bad_base.yaml", "env: leader\nbase: nowhere.yaml\n");
  EXPECT_NE(LoadError(dir / "bad_base.yaml")
                .find("bad_base.yaml:2:7: base: cannot read base scenario: cannot read file"),
            std::string::npos)
      << LoadError(dir / "bad_base.yaml");

  Write(dir / "a.yaml", "base: b.yaml\nenv: leader\n");
  Write(dir / "b.yaml", "base: a.yaml\n");
  EXPECT_NE(LoadError(dir / "a.yaml")
                .find("b.yaml:1:7: base: base cycle: a.yaml -> b.yaml -> "
                      "a.yaml"),
            std::string::npos)
      << LoadError(dir / "a.yaml");

  Write(dir / "self.yaml", "base: self.yaml\nenv: leader\n");
  EXPECT_NE(LoadError(dir / "self.yaml")
                .find("self.yaml:1:7: base: base cycle: self.yaml -> "
                      "self.yaml"),
            std::string::npos)
      << LoadError(dir / "self.yaml");

  Write(dir / "kind_base.yaml", "env: leader\n");
  Write(dir / "kind.yaml", "base: kind_base.yaml\nenv: navigation\n");
  EXPECT_NE(LoadError(dir / "kind.yaml")
                .find("kind.yaml:2:6: env: expected 'leader' (the env of "
                      "the base"),
            std::string::npos)
      << LoadError(dir / "kind.yaml");
}

// --- round trip ---

TEST(ScenarioRoundTripTest, EveryBuiltinSavesAndLoadsBack) {
  const std::filesystem::path dir = TempDir("round_trip");
  for (const std::string& name : BuiltinScenarioNames()) {
    SCOPED_TRACE(name);
    const Scenario s = BuiltinScenario(name);
    const std::string text = EmitScenario(s);
    SaveScenario(s, dir / (name + ".yaml"));
    const Scenario back = LoadScenario(dir / (name + ".yaml"));
    EXPECT_EQ(EmitScenario(back), text);
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.description, s.description);
    EXPECT_EQ(back.kind, s.kind);
    EXPECT_EQ(EmitWorldYaml(back.world()), EmitWorldYaml(s.world()));
  }
}

// Each field of each config struct, changed on its own, must survive save -> load; a field the
// emitter forgot would come back as its default and one the reader forgot would too.
struct Perturbation {
  const char* field;
  EnvKind kind;
  std::function<void(Scenario&)> apply;
};

std::vector<Perturbation> Perturbations() {
  using K = EnvKind;
  auto nav = [](auto f) { return [f](Scenario& s) { f(s.navigation); }; };
  auto lead = [](auto f) { return [f](Scenario& s) { f(s.leader); }; };
  auto fol = [](auto f) { return [f](Scenario& s) { f(s.follower); }; };
  auto form = [](auto f) { return [f](Scenario& s) { f(s.formation); }; };
  std::vector<Perturbation> p = {
      {"navigation.max_steps", K::kNavigation, nav([](NavigationConfig& c) { c.max_steps = 77; })},
      {"navigation.start_radius", K::kNavigation,
       nav([](NavigationConfig& c) { c.start_radius = 1.75; })},
      {"navigation.start_min_goal_distance", K::kNavigation,
       nav([](NavigationConfig& c) { c.start_min_goal_distance = 0.3; })},
      {"navigation.world", K::kNavigation,
       nav([](NavigationConfig& c) { c.world.physics.obstacle_substep_sync = true; })},
      {"leader.max_steps", K::kLeader, lead([](LeaderConfig& c) { c.max_steps = 301; })},
      {"leader.start_radius", K::kLeader, lead([](LeaderConfig& c) { c.start_radius = 8.5; })},
      {"leader.start_min_goal_distance", K::kLeader,
       lead([](LeaderConfig& c) { c.start_min_goal_distance = 1.5; })},
      {"leader.start_min_clearance", K::kLeader,
       lead([](LeaderConfig& c) { c.start_min_clearance = 0.25; })},
      {"leader.obstacle_jitter", K::kLeader,
       lead([](LeaderConfig& c) { c.obstacle_jitter = 0.1; })},
      {"leader.world", K::kLeader, lead([](LeaderConfig& c) { c.world.obstacles.pop_back(); })},
      {"follower.slot", K::kFollower, fol([](FollowerConfig& c) {
         c.slot = {-1.5, 0.25};
       })},
      {"follower.max_steps", K::kFollower, fol([](FollowerConfig& c) { c.max_steps = 601; })},
      {"follower.spawn_radius", K::kFollower, fol([](FollowerConfig& c) { c.spawn_radius = 1.5; })},
      {"follower.spawn_heading_spread", K::kFollower,
       fol([](FollowerConfig& c) { c.spawn_heading_spread = 0.5; })},
      {"follower.spawn_min_clearance", K::kFollower,
       fol([](FollowerConfig& c) { c.spawn_min_clearance = 0.4; })},
      {"follower.follower", K::kFollower, fol([](FollowerConfig& c) { c.follower.mass = 1.25; })},
      {"follower.leader", K::kFollower, fol([](FollowerConfig& c) { c.leader.max_steps = 250; })},
      {"formation.slots", K::kFormation, form([](FormationConfig& c) {
         c.slots.push_back({-2.0, 0.0});
       })},
      {"formation.spawn", K::kFormation,
       form([](FormationConfig& c) { c.spawn = FormationSpawn::kThesis; })},
      {"formation.thesis_spawn_distance", K::kFormation,
       form([](FormationConfig& c) { c.thesis_spawn_distance = 5.0; })},
      {"formation.thesis_spawn_spacing", K::kFormation,
       form([](FormationConfig& c) { c.thesis_spawn_spacing = 0.8; })},
      {"formation.max_steps", K::kFormation, form([](FormationConfig& c) { c.max_steps = 500; })},
      {"formation.follower", K::kFormation,
       form([](FormationConfig& c) { c.follower.spawn_radius = 1.0; })},
      {"encoder.rows", K::kLeader, [](Scenario& s) { s.encoder.rows = 2; }},
      {"encoder.scale", K::kLeader, [](Scenario& s) { s.encoder.scale = 2.5; }},
      {"leader_policy.action", K::kFollower,
       [](Scenario& s) {
         s.leader_policy.action = {0.25, -0.5};
       }},
      {"evaluation.episodes", K::kLeader, [](Scenario& s) { s.evaluation.episodes = 3; }},
      {"evaluation.seed", K::kLeader, [](Scenario& s) { s.evaluation.seed = 18446744073709551u; }},
      {"evaluation.seeds", K::kLeader,
       [](Scenario& s) { s.evaluation.seeds = std::vector<std::uint64_t>(10, 9u); }},
      {"evaluation.starts", K::kNavigation,
       [](Scenario& s) {
         s.evaluation.starts = std::vector<Pose2>(10, Pose2{0.1, 1.0 / 3, -2});
       }},
  };
  // Every reward weight, through pointers to the reward structs' doubles.
  for (double NavigationReward::*m :
       {&NavigationReward::success, &NavigationReward::goal_tolerance, &NavigationReward::boundary,
        &NavigationReward::progress, &NavigationReward::distance, &NavigationReward::velocity,
        &NavigationReward::angular}) {
    p.push_back({"navigation.reward", K::kNavigation,
                 [m](Scenario& s) { s.navigation.reward.*m += 0.125; }});
  }
  for (double LeaderReward::*m :
       {&LeaderReward::park, &LeaderReward::near_goal, &LeaderReward::goal_tolerance,
        &LeaderReward::park_v, &LeaderReward::park_omega, &LeaderReward::collision,
        &LeaderReward::collision_distance, &LeaderReward::progress, &LeaderReward::distance,
        &LeaderReward::velocity, &LeaderReward::angular, &LeaderReward::effort,
        &LeaderReward::proximity, &LeaderReward::proximity_sigma, &LeaderReward::proximity_range,
        &LeaderReward::step}) {
    p.push_back({"leader.reward", K::kLeader, [m](Scenario& s) { s.leader.reward.*m += 0.125; }});
  }
  for (double FollowerReward::*m : {&FollowerReward::joint_success,
                                    &FollowerReward::leader_tolerance,
                                    &FollowerReward::slot_tolerance,
                                    &FollowerReward::boundary,
                                    &FollowerReward::relative_bound,
                                    &FollowerReward::collision,
                                    &FollowerReward::collision_distance,
                                    &FollowerReward::velocity_match_v,
                                    &FollowerReward::velocity_match_omega,
                                    &FollowerReward::progress,
                                    &FollowerReward::distance,
                                    &FollowerReward::lateral,
                                    &FollowerReward::in_zone,
                                    &FollowerReward::aligned,
                                    &FollowerReward::aligned_y,
                                    &FollowerReward::proximity,
                                    &FollowerReward::proximity_sigma,
                                    &FollowerReward::proximity_range,
                                    &FollowerReward::orientation,
                                    &FollowerReward::velocity,
                                    &FollowerReward::angular}) {
    p.push_back(
        {"follower.reward", K::kFollower, [m](Scenario& s) { s.follower.reward.*m += 0.125; }});
  }
  return p;
}

TEST(ScenarioRoundTripTest, EveryFieldSurvivesSaveAndLoad) {
  const std::filesystem::path dir = TempDir("fields");
  int index = 0;
  for (const Perturbation& p : Perturbations()) {
    SCOPED_TRACE(std::string(p.field) + " #" + std::to_string(index));
    Scenario base;
    base.name = "fields";
    base.kind = p.kind;
    Scenario changed = base;
    p.apply(changed);
    const std::string text = EmitScenario(changed);
    EXPECT_NE(text, EmitScenario(base));  // the field is written
    const std::filesystem::path file = dir / (std::to_string(index++) + ".yaml");
    SaveScenario(changed, file);
    EXPECT_EQ(EmitScenario(LoadScenario(file)), text);  // and read back
  }
  EXPECT_EQ(index, 30 + 7 + 16 + 21);
}

TEST(ScenarioRoundTripTest, EmitRejectsAnInvalidScenario) {
  Scenario s;
  s.name = "bad";
  s.navigation.max_steps = 0;
  try {
    EmitScenario(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "config.max_steps: expected >= 1, got 0");
  }
}

}  // namespace
}  // namespace rlnav
