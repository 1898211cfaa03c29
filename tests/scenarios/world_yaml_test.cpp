#include "rlnav/scenarios/world_yaml.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/io/file_io.h"

namespace rlnav {
namespace {

const std::filesystem::path kWorlds = std::filesystem::path(RLNAV_SOURCE_DIR) / "scenarios/worlds";

// A valid one-robot world, to which a case appends lines.
constexpr const char* kRobot = "robots:\n  - name: a\n    pose: [0, 0, 0]\n";

void ExpectSameConfig(const WorldConfig& a, const WorldConfig& b) {
  EXPECT_EQ(a.physics.control_dt, b.physics.control_dt);
  EXPECT_EQ(a.physics.substeps, b.physics.substeps);
  EXPECT_EQ(a.physics.obstacle_substep_sync, b.physics.obstacle_substep_sync);
  EXPECT_EQ(a.workspace.half_extent, b.workspace.half_extent);
  EXPECT_EQ(a.sensor.max_rows, b.sensor.max_rows);
  EXPECT_EQ(a.sensor.pad_distance, b.sensor.pad_distance);
  EXPECT_EQ(a.sensor.range, b.sensor.range);
  EXPECT_EQ(a.sensor.robots_as_obstacles, b.sensor.robots_as_obstacles);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    SCOPED_TRACE("robot " + std::to_string(i));
    const RobotConfig& x = a.robots[i];
    const RobotConfig& y = b.robots[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.pose.x, y.pose.x);
    EXPECT_EQ(x.pose.y, y.pose.y);
    EXPECT_EQ(x.pose.theta, y.pose.theta);
    EXPECT_EQ(x.mass, y.mass);
    EXPECT_EQ(x.inertia, y.inertia);
    EXPECT_EQ(x.radius, y.radius);
    EXPECT_EQ(x.force_max, y.force_max);
    EXPECT_EQ(x.torque_max, y.torque_max);
    EXPECT_EQ(x.v_max, y.v_max);
    EXPECT_EQ(x.omega_max, y.omega_max);
    EXPECT_EQ(x.v0, y.v0);
    EXPECT_EQ(x.omega0, y.omega0);
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    SCOPED_TRACE("obstacle " + std::to_string(i));
    const ObstacleConfig& x = a.obstacles[i];
    const ObstacleConfig& y = b.obstacles[i];
    EXPECT_EQ(x.shape, y.shape);
    EXPECT_EQ(x.center, y.center);
    EXPECT_EQ(x.radius, y.radius);
    EXPECT_EQ(x.size, y.size);
    EXPECT_EQ(x.yaw, y.yaw);
    EXPECT_EQ(x.motion, y.motion);
    EXPECT_EQ(x.velocity, y.velocity);
    EXPECT_EQ(x.waypoints, y.waypoints);
    EXPECT_EQ(x.speed, y.speed);
  }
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
  const char* name;
  std::string yaml;
  const char* message;  // expected substring, with file, line and column
};

class MalformedWorldTest : public ::testing::TestWithParam<BadWorld> {};

TEST_P(MalformedWorldTest, NamesFileLineKeyAndProblem) {
  const BadWorld& c = GetParam();
  const std::string message = ErrorOf(c.yaml);
  EXPECT_NE(message.find(c.message), std::string::npos)
      << "yaml:\n"
      << c.yaml << "\nmessage: " << message << "\nexpected: " << c.message;
}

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

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedWorldTest,
    ::testing::Values(
        // Structure.
        BadWorld{"EmptyFile", "", "w.yaml:1:1: expected a map, got null"},
        BadWorld{"TopLevelList", "- 1\n", "w.yaml:1:1: expected a map, got a list of 1 item"},
        BadWorld{"UnknownTopLevelKey", kR + "robot: {}\n",
                 "w.yaml:4:1: robot: unknown key (expected one of: physics, workspace, sensor, "
                 "robots, obstacles)"},
        BadWorld{"UnknownNestedKey", "physics:\n  substep: 3\n" + kR,
                 "w.yaml:2:3: physics.substep: unknown key (expected one of: control_dt, "
                 "substeps, obstacle_substep_sync)"},
        BadWorld{"UnknownRobotKey", kR + "    speed: 1\n",
                 "w.yaml:4:5: robots[0].speed: unknown key (expected one of: name, pose, mass,"},
        BadWorld{"DuplicateKey", "physics: {}\n" + kR + "physics: {}\n",
                 "w.yaml:5:1: physics: duplicate key (first on line 1)"},
        BadWorld{"SyntaxError", "robots: [\n  {name: a\n", "w.yaml:3:1: YAML syntax error: "},
        BadWorld{"TwoDocuments", kR + "---\n" + kR,
                 "w.yaml:5:1: expected one YAML document, got 2"},
        BadWorld{"MissingRobots", "physics: {}\n", "w.yaml:1:1: robots: missing required key"},
        BadWorld{"RobotsIsAMap", "robots: {a: 1}\n",
                 "w.yaml:1:1: robots: expected a list, got a map"},
        BadWorld{"RobotIsAScalar", "robots: [a]\n",
                 "w.yaml:1:10: robots[0]: expected a map, got 'a'"},
        BadWorld{"MissingName", "robots:\n  - pose: [0, 0, 0]\n",
                 "w.yaml:2:5: robots[0].name: missing required key"},
        BadWorld{"MissingPose", kR + "  - name: b\n",
                 "w.yaml:4:5: robots[1].pose: missing required key"},
        BadWorld{"NameIsAList", "robots:\n  - name: [a]\n    pose: [0, 0, 0]\n",
                 "w.yaml:2:5: robots[0].name: expected a string, got a list of 1 item"},
        // Types.
        BadWorld{"StringForNumber", "physics: {control_dt: fast}\n" + kR,
                 "w.yaml:1:23: physics.control_dt: expected a number, got 'fast'"},
        BadWorld{"QuotedNumber", kR + "    mass: \"1.0\"\n",
                 "w.yaml:4:11: robots[0].mass: expected a number, got a quoted string '1.0'"},
        BadWorld{"NullNumber", kR + "    mass:\n",
                 "w.yaml:4:5: robots[0].mass: expected a number, got null"},
        BadWorld{"NumberOutOfDoubleRange", kR + "    mass: 1e400\n",
                 "w.yaml:4:11: robots[0].mass: expected a number within the range of a double, "
                 "got '1e400'"},
        BadWorld{"FractionalInteger", "physics: {substeps: 2.5}\n" + kR,
                 "w.yaml:1:21: physics.substeps: expected an integer, got '2.5'"},
        BadWorld{"YesIsNotABool", "sensor: {robots_as_obstacles: yes}\n" + kR,
                 "w.yaml:1:31: sensor.robots_as_obstacles: expected true or false, got 'yes'"},
        BadWorld{"MapWhereListExpected", "robots:\n  - name: a\n    pose: {x: 0}\n",
                 "w.yaml:3:5: robots[0].pose: expected a list of 3 numbers [x, y, theta], got a "
                 "map"},
        BadWorld{"ShortPose", "robots:\n  - name: a\n    pose: [0, 0]\n",
                 "w.yaml:3:5: robots[0].pose: expected a list of 3 numbers [x, y, theta], got a "
                 "list of 2 items"},
        BadWorld{"BadPoseElement", "robots:\n  - name: a\n    pose: [0, zero, 0]\n",
                 "w.yaml:3:15: robots[0].pose[1]: expected a number, got 'zero'"},
        BadWorld{"HalfExtentScalar", "workspace: {half_extent: 5}\n" + kR,
                 "w.yaml:1:26: workspace.half_extent: expected a list of 2 numbers, got '5'"},
        // Obstacles: shape, motion and the keys that apply to them.
        BadWorld{"UnknownShape", kR + "obstacles:\n  - {shape: star, center: [1, 1]}\n",
                 "w.yaml:5:13: obstacles[0].shape: expected one of: circle, box, got 'star'"},
        BadWorld{"UnknownMotion", kR + "obstacles:\n  - {center: [1, 1], motion: spin}\n",
                 "w.yaml:5:30: obstacles[0].motion: expected one of: static, linear, bounce, "
                 "waypoints, got 'spin'"},
        BadWorld{"UnknownObstacleKey", kR + "obstacles:\n  - {center: [1, 1], colour: red}\n",
                 "w.yaml:5:22: obstacles[0].colour: unknown key (expected one of: shape, center,"},
        BadWorld{"MissingCenter", kR + "obstacles:\n  - {radius: 1}\n",
                 "w.yaml:5:5: obstacles[0].center: missing required key"},
        BadWorld{"RadiusOnBox",
                 kR + "obstacles:\n  - shape: box\n    center: [1, 1]\n    radius: 0.5\n",
                 "w.yaml:7:5: obstacles[0].radius: key does not apply to shape 'box'"},
        BadWorld{"SizeOnCircle", kR + "obstacles:\n  - {center: [1, 1], size: [1, 2]}\n",
                 "w.yaml:5:22: obstacles[0].size: key does not apply to shape 'circle'"},
        BadWorld{"YawOnCircle", kR + "obstacles:\n  - {center: [1, 1], yaw: 1}\n",
                 "w.yaml:5:22: obstacles[0].yaw: key does not apply to shape 'circle'"},
        BadWorld{"VelocityOnStatic", kR + "obstacles:\n  - {center: [1, 1], velocity: [1, 0]}\n",
                 "w.yaml:5:22: obstacles[0].velocity: key does not apply to motion 'static'"},
        BadWorld{"WaypointsOnLinear",
                 kR + "obstacles:\n  - {center: [1, 1], motion: linear, waypoints: [[0, 0]]}\n",
                 "w.yaml:5:38: obstacles[0].waypoints: key does not apply to motion 'linear'"},
        BadWorld{"SpeedOnBounce",
                 kR + "obstacles:\n  - {center: [1, 1], motion: bounce, speed: 1}\n",
                 "w.yaml:5:38: obstacles[0].speed: key does not apply to motion 'bounce'"},
        BadWorld{"VelocityOnWaypoints",
                 kR + "obstacles:\n  - center: [1, 1]\n    motion: waypoints\n"
                      "    waypoints: [[2, 2]]\n    speed: 1\n    velocity: [1, 0]\n",
                 "w.yaml:9:5: obstacles[0].velocity: key does not apply to motion 'waypoints'"},
        BadWorld{"ShortWaypoint",
                 kR + "obstacles:\n  - center: [1, 1]\n    motion: waypoints\n"
                      "    speed: 1\n    waypoints: [[2, 2], [3]]\n",
                 "w.yaml:8:25: obstacles[0].waypoints[1]: expected a list of 2 numbers, got a "
                 "list of 1 item"},
        // Out-of-range values found by rlnav::Validate, reported at the key's line.
        BadWorld{"NegativeMass", kR + "  - name: b\n    pose: [1, 1, 0]\n    mass: -1\n",
                 "w.yaml:6:11: robots[1].mass: expected 1e-06 <= value <= 1e+06 (kg), got -1"},
        BadWorld{"ZeroSubsteps", "physics:\n  control_dt: 0.1\n  substeps: 0\n" + kR,
                 "w.yaml:3:13: physics.substeps: expected an integer in [1, 1000], got 0"},
        BadWorld{"NegativeHalfExtent", "workspace: {half_extent: [5, -1]}\n" + kR,
                 "w.yaml:1:30: workspace.half_extent[1]: expected 0 < value <= 1e6 (m), got -1"},
        BadWorld{"HugeHalfExtent", "workspace: {half_extent: [1e7, 5]}\n" + kR,
                 "w.yaml:1:27: workspace.half_extent[0]: expected 0 < value <= 1e6 (m), got "
                 "1e+07"},
        BadWorld{"ZeroRange", "sensor: {range: 0}\n" + kR,
                 "w.yaml:1:17: sensor.range: expected a value > 0, got 0"},
        BadWorld{"NanRange", "sensor: {range: .nan}\n" + kR,
                 "w.yaml:1:17: sensor.range: expected a value > 0, got nan"},
        BadWorld{"ZeroMaxRows", "sensor: {max_rows: 0}\n" + kR,
                 "w.yaml:1:20: sensor.max_rows: expected an integer in [1, 100], got 0"},
        BadWorld{"NoRobots", "physics: {}\nrobots: []\n",
                 "w.yaml:2:1: robots: expected at least one robot, got 0"},
        BadWorld{"DuplicateRobotName", kR + "  - name: a\n    pose: [1, 1, 0]\n",
                 "w.yaml:4:11: robots[1].name: expected a unique name, got duplicate 'a'"},
        // Issue 29: physical parameters in physical ranges, and bounded counts.
        BadWorld{"TinyInertia", kR + "    inertia: 1e-300\n",
                 "w.yaml:4:14: robots[0].inertia: expected 1e-12 <= value <= 1e+09 (kg m^2), got "
                 "1e-300"},
        BadWorld{"HugeObstacleSpeed",
                 kR + "obstacles:\n  - {center: [1, 1], radius: 0.5, motion: linear, velocity: "
                      "[1e9, 0]}\n",
                 "w.yaml:5:62: obstacles[0].velocity[0]: expected -1000 <= value <= 1000 (m/s), "
                 "got 1e+09"},
        BadWorld{"TooManyRobots", ManyRobots(kMaxWorldRobots + 1),
                 "w.yaml:1:1: robots: expected at most 17 robots, got 18"},
        BadWorld{"TooManyWaypoints", LongPatrol(kMaxObstacleWaypoints + 1),
                 "w.yaml:8:5: obstacles[0].waypoints: expected at most 100 waypoints, got 101"},
        BadWorld{"InfinitePose", "robots:\n  - name: a\n    pose: [0, .inf, 0]\n",
                 "w.yaml:3:15: robots[0].pose[1]: expected -1e+07 <= value <= 1e+07 (m), got inf"},
        // A field the file leaves at its default is reported at its enclosing map.
        BadWorld{"WaypointsMotionWithoutWaypoints",
                 kR + "obstacles:\n  - {center: [1, 1], motion: waypoints, speed: 1}\n",
                 "w.yaml:5:5: obstacles[0].waypoints: expected at least one waypoint"},
        BadWorld{"BounceOutsideBounds",
                 "workspace: {half_extent: [2, 2]}\n" + kR +
                     "obstacles:\n  - {center: [1.8, 0], radius: 0.5, motion: bounce}\n",
                 "w.yaml:6:15: obstacles[0].center[0]: expected |x| <= half_extent - shape "
                 "extent for motion 'bounce', got 1.8"}),
    [](const ::testing::TestParamInfo<BadWorld>& info) { return info.param.name; });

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
        "s.yaml:4:42: env.world.robots[0].mass: expected 1e-06 <= value <= 1e+06 (kg), got 0");
  }
}

}  // namespace
}  // namespace rlnav
