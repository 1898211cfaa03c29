#include "rlnav/scenarios/world_yaml.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/io/file_io.h"

namespace rlnav {
namespace {

const std::filesystem::path kWorlds = std::filesystem::path(RLNAV_SOURCE_DIR) / "scenarios/worlds";

// A valid one-robot world, to which a case appends lines.
constexpr const char* kRobot = "robots:\n  - name: a\n    pose: [0, 0, 0]\n";

// Every field of a world's settings, of a robot and of an obstacle, to compare two worlds field
// by field: a tuple that differs prints the values of both.
auto Fields(const WorldConfig& c) {
  return std::tie(c.physics.control_dt, c.physics.substeps, c.physics.obstacle_substep_sync,
                  c.workspace.half_extent, c.sensor.max_rows, c.sensor.pad_distance, c.sensor.range,
                  c.sensor.robots_as_obstacles);
}
auto Fields(const RobotConfig& r) {
  return std::tie(r.name, r.pose.x, r.pose.y, r.pose.theta, r.mass, r.inertia, r.radius,
                  r.force_max, r.torque_max, r.v_max, r.omega_max, r.v0, r.omega0);
}
auto Fields(const ObstacleConfig& o) {
  return std::tie(o.shape, o.center, o.radius, o.size, o.yaw, o.motion, o.velocity, o.waypoints,
                  o.speed);
}

void ExpectSameConfig(const WorldConfig& a, const WorldConfig& b) {
  EXPECT_EQ(Fields(a), Fields(b));
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i)
    EXPECT_EQ(Fields(a.robots[i]), Fields(b.robots[i])) << "robot " << i;
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i)
    EXPECT_EQ(Fields(a.obstacles[i]), Fields(b.obstacles[i])) << "obstacle " << i;
}

std::string ErrorOf(const std::string& yaml) {
  try {
    ParseWorldYaml(yaml, "w.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

struct BadWorld {
  std::string name;
  std::string yaml;
  std::string message;  // expected substring, with file, line and column
};

const std::string kR(kRobot);

// A world of `n` robots in a row.
std::string ManyRobots(int n) {
  std::string text = "robots:\n";
  for (int i = 0; i < n; ++i)
    text += "  - {name: r" + std::to_string(i) + ", pose: [" + std::to_string(i) + ", 0, 0]}\n";
  return text;
}

// A world whose one obstacle patrols `n` waypoints.
std::string LongPatrol(int n) {
  std::string text = kR + "obstacles:\n  - center: [1, 1]\n    motion: waypoints\n    speed: 1\n" +
                     "    waypoints: [";
  for (int i = 0; i < n; ++i)
    text += (i > 0 ? ", [" : "[") + std::to_string(i % 5) + ", 2]";
  return text + "]\n";
}

// The cases of data/malformed_worlds.txt (its first lines give the format), then the three this
// file makes. Throws if the file cannot be read or is not in that format.
std::vector<BadWorld> MalformedWorlds() {
  const std::filesystem::path path =
      std::filesystem::path(RLNAV_TEST_DATA_DIR) / "malformed_worlds.txt";
  std::istringstream in(ReadTextFile(path));
  std::vector<BadWorld> cases;
  bool in_case = false;  // between a case's "== NAME" and its "-> MESSAGE"
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("== ")) {
      if (in_case) throw std::runtime_error(path.string() + ": a case without \"-> \": " + line);
      cases.push_back({line.substr(3), "", ""});
      in_case = true;
    } else if (in_case && line.starts_with("-> ")) {
      cases.back().message = line.substr(3);
      in_case = false;
    } else if (in_case) {
      cases.back().yaml += line;
      cases.back().yaml += '\n';
    } else if (!line.empty() && !line.starts_with('#')) {
      throw std::runtime_error(path.string() + ": a line outside a case: " + line);
    }
  }
  if (in_case) throw std::runtime_error(path.string() + ": the last case has no \"-> \"");
  cases.push_back({"TooManyRobots", ManyRobots(kMaxWorldRobots + 1),
                   "w.yaml:1:1: robots: expected at most 17 robots, got 18"});
  cases.push_back({"TooManyWaypoints", LongPatrol(kMaxObstacleWaypoints + 1),
                   "w.yaml:8:5: obstacles[0].waypoints: expected at most 100 waypoints, got 101"});
  // Its message ends in a space, which a line of the text file would not keep.
  cases.push_back({"SyntaxError", "robots: [\n  {name: a\n", "w.yaml:3:1: YAML syntax error: "});
  return cases;
}

class MalformedWorldTest : public ::testing::TestWithParam<BadWorld> {};

TEST_P(MalformedWorldTest, NamesFileLineKeyAndProblem) {
  const BadWorld& c = GetParam();
  const std::string message = ErrorOf(c.yaml);
  EXPECT_NE(message.find(c.message), std::string::npos)
      << "yaml:\n"
      << c.yaml << "\nmessage: " << message << "\nexpected: " << c.message;
}

INSTANTIATE_TEST_SUITE_P(Cases, MalformedWorldTest, ::testing::ValuesIn(MalformedWorlds()),
                         [](const ::testing::TestParamInfo<BadWorld>& info) {
                           return info.param.name;
                         });

// A case lost from the file would be a test lost without a failure.
TEST(WorldYamlTest, EveryMalformedWorldCaseIsRead) {
  const std::vector<BadWorld> cases = MalformedWorlds();
  EXPECT_EQ(cases.size(), 52u);
  for (const BadWorld& c : cases) {
    EXPECT_FALSE(c.name.empty());
    EXPECT_TRUE(c.message.starts_with("w.yaml:")) << c.name;
  }
}

TEST(WorldYamlTest, KeysLeftOutKeepTheStructDefaults) {
  const WorldConfig c = ParseWorldYaml(
      "robots:\n  - {name: a, pose: [1, 2, 0.5]}\nobstacles:\n  - {center: [3, 4]}\n");
  WorldConfig expected;
  RobotConfig robot;
  robot.name = "a";
  robot.pose = Pose2{1, 2, 0.5};
  expected.robots.push_back(robot);
  ObstacleConfig obstacle;
  obstacle.center = {3, 4};
  expected.obstacles.push_back(obstacle);
  ExpectSameConfig(c, expected);
  // The defaults are the SPEC's, not zeros: a wrong default would show here.
  EXPECT_EQ(c.physics.control_dt, 0.1);
  EXPECT_EQ(c.physics.substeps, 10);
  EXPECT_EQ(c.robots[0].mass, 1.0);
  EXPECT_EQ(c.robots[0].torque_max, 0.02);
  EXPECT_TRUE(std::isinf(c.sensor.range));
  EXPECT_EQ(c.obstacles[0].shape, ObstacleShape::kCircle);
  EXPECT_EQ(c.obstacles[0].motion, ObstacleMotion::kStatic);
}

TEST(WorldYamlTest, PresentKeysOverrideEveryField) {
  const WorldConfig c = ParseWorldYaml(
      "physics: {control_dt: 0.05, substeps: 4}\n"
      "workspace: {half_extent: [3, 4]}\n"
      "sensor: {max_rows: 6, pad_distance: 7.5, range: 2.5, robots_as_obstacles: true}\n"
      "robots:\n"
      "  - {name: r, pose: [0.5, -0.5, 1.5], mass: 2, inertia: 0.01, radius: 0.2, force_max: 3,\n"
      "     torque_max: 0.1, v_max: 0.8, omega_max: 2, v0: 0.3, omega0: -0.4}\n"
      "obstacles:\n"
      "  - {shape: box, center: [1, 1], size: [0.4, 0.2], yaw: 0.3, motion: bounce,"
      " velocity: [0.1, 0.2]}\n"
      "  - {center: [-1, -1], radius: 0.3, motion: waypoints, waypoints: [[0, -1], [0, 0]],"
      " speed: 0.5}\n");
  EXPECT_EQ(c.physics.control_dt, 0.05);
  EXPECT_EQ(c.physics.substeps, 4);
  EXPECT_EQ(c.workspace.half_extent, Eigen::Vector2d(3, 4));
  EXPECT_EQ(c.sensor.max_rows, 6);
  EXPECT_EQ(c.sensor.pad_distance, 7.5);
  EXPECT_EQ(c.sensor.range, 2.5);
  EXPECT_TRUE(c.sensor.robots_as_obstacles);
  const RobotConfig& r = c.robots.at(0);
  EXPECT_EQ(r.name, "r");
  EXPECT_EQ(r.pose.x, 0.5);
  EXPECT_EQ(r.pose.y, -0.5);
  EXPECT_EQ(r.pose.theta, 1.5);
  EXPECT_EQ(r.mass, 2.0);
  EXPECT_EQ(r.inertia, 0.01);
  EXPECT_EQ(r.radius, 0.2);
  EXPECT_EQ(r.force_max, 3.0);
  EXPECT_EQ(r.torque_max, 0.1);
  EXPECT_EQ(r.v_max, 0.8);
  EXPECT_EQ(r.omega_max, 2.0);
  EXPECT_EQ(r.v0, 0.3);
  EXPECT_EQ(r.omega0, -0.4);
  const ObstacleConfig& box = c.obstacles.at(0);
  EXPECT_EQ(box.shape, ObstacleShape::kBox);
  EXPECT_EQ(box.size, Eigen::Vector2d(0.4, 0.2));
  EXPECT_EQ(box.yaw, 0.3);
  EXPECT_EQ(box.motion, ObstacleMotion::kBounce);
  EXPECT_EQ(box.velocity, Eigen::Vector2d(0.1, 0.2));
  const ObstacleConfig& patrol = c.obstacles.at(1);
  EXPECT_EQ(patrol.motion, ObstacleMotion::kWaypoints);
  ASSERT_EQ(patrol.waypoints.size(), 2u);
  EXPECT_EQ(patrol.waypoints[0], Eigen::Vector2d(0, -1));
  EXPECT_EQ(patrol.waypoints[1], Eigen::Vector2d(0, 0));
  EXPECT_EQ(patrol.speed, 0.5);
}

// A robot's `lidar:` is absent unless the file sets it, keeps LidarConfig's defaults for the keys
// it leaves out, and is written back only when set (so worlds without one emit as before).
TEST(WorldYamlTest, ALidarIsOptionalAndRoundTrips) {
  const WorldConfig none = ParseWorldYaml(kRobot, "w.yaml");
  EXPECT_FALSE(none.robots[0].lidar.has_value());
  EXPECT_EQ(EmitWorldYaml(none).find("lidar"), std::string::npos);
  const WorldConfig with = ParseWorldYaml(
      std::string(kRobot) + "    lidar: {rays: 8, range_max: 4.5, dropout: 0.1}\n", "w.yaml");
  ASSERT_TRUE(with.robots[0].lidar.has_value());
  const LidarConfig& l = *with.robots[0].lidar;
  EXPECT_EQ(l.rays, 8);
  EXPECT_EQ(l.range_max, 4.5);
  EXPECT_EQ(l.dropout, 0.1);
  EXPECT_EQ(l.angle_min, LidarConfig{}.angle_min);
  EXPECT_EQ(l.noise_std, 0.0);
  const WorldConfig back = ParseWorldYaml(EmitWorldYaml(with), "emitted.yaml");
  ASSERT_TRUE(back.robots[0].lidar.has_value());
  EXPECT_EQ(back.robots[0].lidar->rays, 8);
  EXPECT_EQ(back.robots[0].lidar->range_max, 4.5);
  EXPECT_EQ(back.robots[0].lidar->angle_max, l.angle_max);
  EXPECT_NE(ErrorOf(std::string(kRobot) + "    lidar: {rays: 2, bogus: 1}\n").find("bogus"),
            std::string::npos);
  EXPECT_NE(ErrorOf(std::string(kRobot) + "    lidar: {dropout: 2}\n").find("lidar.dropout"),
            std::string::npos);
}

TEST(WorldYamlTest, UnlimitedRangeIsDotInf) {
  EXPECT_TRUE(std::isinf(ParseWorldYaml("sensor: {range: .inf}\n" + kR).sensor.range));
  EXPECT_TRUE(std::isinf(ParseWorldYaml("sensor: {range: .Inf}\n" + kR).sensor.range));
  // Plain "inf" is a string in YAML 1.2, and -.inf is out of range.
  EXPECT_NE(ErrorOf("sensor: {range: inf}\n" + kR).find("expected a number, got 'inf'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("sensor: {range: -.inf}\n" + kR).find("expected a value > 0, got -inf"),
            std::string::npos);
}

TEST(WorldYamlTest, ErrorIsAnInvalidArgumentWithItsParts) {
  try {
    ParseWorldYaml(kR + "    radius: -0.1\n", "w.yaml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const auto* input = dynamic_cast<const InputError*>(&e);
    ASSERT_NE(input, nullptr);
    EXPECT_EQ(input->location().file, "w.yaml");
    EXPECT_EQ(input->location().line, 4);
    EXPECT_EQ(input->location().column, 13);
    EXPECT_EQ(input->key(), "robots[0].radius");
    EXPECT_EQ(input->detail(), "expected 0.001 <= value <= 10 (m), got -0.1");
  }
}

TEST(WorldYamlTest, ExampleTable47LoadsTheThesisLayout) {
  const WorldConfig c = LoadWorldYaml(kWorlds / "table_4_7.yaml");
  EXPECT_EQ(c.workspace.half_extent, Eigen::Vector2d(10, 10));
  ASSERT_EQ(c.robots.size(), 1u);
  struct Row {
    double x, y, r;
    ObstacleMotion motion;
    double vx, vy;
  };
  const std::vector<Row> table = {{-4, 2, 0.75, ObstacleMotion::kLinear, 0.5, 0},
                                  {2, -4, 0.5, ObstacleMotion::kLinear, 0, 0.25},
                                  {5, 5, 0.35, ObstacleMotion::kStatic, 0, 0},
                                  {-4, -2, 0.2, ObstacleMotion::kStatic, 0, 0},
                                  {3, -3, 0.8, ObstacleMotion::kStatic, 0, 0}};
  ASSERT_EQ(c.obstacles.size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) {
    SCOPED_TRACE("obstacle " + std::to_string(i + 1));
    const ObstacleConfig& o = c.obstacles[i];
    EXPECT_EQ(o.shape, ObstacleShape::kCircle);
    EXPECT_EQ(o.center, Eigen::Vector2d(table[i].x, table[i].y));
    EXPECT_EQ(o.radius, table[i].r);
    EXPECT_EQ(o.motion, table[i].motion);
    EXPECT_EQ(o.velocity, Eigen::Vector2d(table[i].vx, table[i].vy));
  }
}

TEST(WorldYamlTest, ExampleBoxPatrolLoads) {
  const WorldConfig c = LoadWorldYaml(kWorlds / "box_patrol.yaml");
  ASSERT_EQ(c.robots.size(), 2u);
  EXPECT_EQ(c.robots[0].pose.theta, std::numbers::pi / 4);
  ASSERT_EQ(c.obstacles.size(), 3u);
  EXPECT_EQ(c.obstacles[0].shape, ObstacleShape::kBox);
  EXPECT_EQ(c.obstacles[1].motion, ObstacleMotion::kWaypoints);
  EXPECT_EQ(c.obstacles[1].waypoints.size(), 2u);
  EXPECT_EQ(c.obstacles[2].motion, ObstacleMotion::kBounce);
  EXPECT_TRUE(c.sensor.robots_as_obstacles);
}

TEST(WorldYamlTest, EveryExampleWorldLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kWorlds)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(LoadWorldYaml(entry.path()));
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(WorldYamlTest, EmitThenParseGivesTheSameConfig) {
  for (const char* file : {"table_4_7.yaml", "box_patrol.yaml"}) {
    SCOPED_TRACE(file);
    const WorldConfig c = LoadWorldYaml(kWorlds / file);
    ExpectSameConfig(ParseWorldYaml(EmitWorldYaml(c)), c);
  }
}

TEST(WorldYamlTest, RoundTripKeepsEveryBitOfAwkwardValues) {
  WorldConfig c;
  c.physics.control_dt = 1.0 / 30.0;
  c.physics.substeps = 7;
  c.physics.obstacle_substep_sync = true;
  c.workspace.half_extent = {std::numbers::pi, 1e-3 + 3.0};
  c.sensor.range = 0.1 + 0.2;  // 0.30000000000000004
  c.sensor.pad_distance = -1.5;
  for (const char* name : {"1", "true", "~", "a b: c", "robot"}) {
    RobotConfig r;
    r.name = name;
    r.pose = Pose2{static_cast<double>(c.robots.size()), -1e-300, -std::numbers::pi + 1e-12};
    r.v0 = 5e-324;                           // the smallest denormal
    r.omega_max = std::nextafter(1e3, 0.0);  // the largest below the bound
    c.robots.push_back(r);
  }
  ObstacleConfig box;
  box.shape = ObstacleShape::kBox;
  box.center = {2.0 / 3.0, -7.0};
  box.size = {0.1, 123456.789};
  box.yaw = -0.0;
  box.motion = ObstacleMotion::kLinear;
  box.velocity = {1e-17, -0.3};
  c.obstacles.push_back(box);
  ObstacleConfig patrol;
  patrol.motion = ObstacleMotion::kWaypoints;
  patrol.waypoints = {{0.1, 0.2}, {0.3, 0.4}, {1e7, -1e-10}};
  patrol.speed = 0.7;
  c.obstacles.push_back(patrol);

  const std::string yaml = EmitWorldYaml(c);
  const WorldConfig back = ParseWorldYaml(yaml, "emitted");
  ExpectSameConfig(back, c);
  EXPECT_TRUE(std::signbit(back.obstacles[0].yaw)) << yaml;
  EXPECT_EQ(back.robots[0].v0, 5e-324) << yaml;
}

TEST(WorldYamlTest, SaveThenLoadGivesTheSameConfig) {
  const WorldConfig c = LoadWorldYaml(kWorlds / "box_patrol.yaml");
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "rlnav_world_yaml_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "saved.yaml";
  SaveWorldYaml(c, file);
  ExpectSameConfig(LoadWorldYaml(file), c);
  std::filesystem::remove_all(dir);
}

TEST(WorldYamlTest, EmitRejectsAnInvalidConfig) {
  WorldConfig c;  // no robots
  EXPECT_THROW(EmitWorldYaml(c), std::invalid_argument);
}

TEST(WorldYamlTest, MissingFileIsAnInputError) {
  try {
    LoadWorldYaml("/nonexistent/world.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/world.yaml: cannot read file: No such file or directory");
  }
}

TEST(WorldYamlTest, WorldNodeCanBeEmbeddedInALargerFile) {
  // Scenario files will hold a world under a key; paths and lines are then those of the whole file.
  const YamlDocument doc = YamlDocument::Parse(
      "env:\n  world:\n    robots:\n      - {name: a, pose: [0, 0, 0], mass: 0}\n", "s.yaml");
  try {
    ReadWorldConfig(doc.root().Require("env").Require("world"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "s.yaml:4:42: env.world.robots[0].mass: expected 1e-06 <= value <= 1000000 (kg), got 0");
  }
}

}  // namespace
}  // namespace rlnav
