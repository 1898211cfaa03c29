#include "rlnav/scenarios/world_yaml.h"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "rlnav/io/file_io.h"
#include "world_yaml_internal.h"

namespace rlnav {
namespace {

// The YAML spelling of each enumerator, in the order the choice lists show them.
constexpr std::array<std::string_view, 2> kShapeNames = {"circle", "box"};
constexpr std::array<ObstacleShape, 2> kShapes = {ObstacleShape::kCircle, ObstacleShape::kBox};
constexpr std::array<std::string_view, 4> kMotionNames = {"static", "linear", "bounce",
                                                          "waypoints"};
constexpr std::array<ObstacleMotion, 4> kMotions = {
    ObstacleMotion::kStatic, ObstacleMotion::kLinear, ObstacleMotion::kBounce,
    ObstacleMotion::kWaypoints};

template <class Enum, std::size_t N>
std::string NameOf(Enum value, const std::array<Enum, N>& values,
                   const std::array<std::string_view, N>& names) {
  for (std::size_t i = 0; i < N; ++i) {
    if (values[i] == value) return std::string(names[i]);
  }
  throw std::logic_error("world_yaml: enumerator without a YAML name");
}

void ReadPhysics(const YamlNode& node, PhysicsConfig* out) {
  node.CheckKeys({"control_dt", "substeps", "obstacle_substep_sync"});
  node.Get("control_dt", &out->control_dt);
  node.Get("substeps", &out->substeps);
  node.Get("obstacle_substep_sync", &out->obstacle_substep_sync);
}

void ReadWorkspace(const YamlNode& node, WorkspaceConfig* out) {
  node.CheckKeys({"half_extent"});
  node.Get("half_extent", &out->half_extent);
}

RobotConfig ReadRobot(const YamlNode& node) {
  RobotConfig r;
  internal::ReadRobotInto(node, /*require_name_and_pose=*/true, &r);
  return r;
}

// A key that exists for obstacles but not for this shape or motion is an error of its own, so that
// `radius` on a box is not silently ignored.
void RejectKeys(const YamlNode& node, std::initializer_list<std::string_view> keys,
                const std::string& why) {
  for (std::string_view key : keys) {
    if (node.Has(key)) node.FailKey(key, "key does not apply to " + why);
  }
}

ObstacleConfig ReadObstacle(const YamlNode& node) {
  node.CheckKeys(
      {"shape", "center", "radius", "size", "yaw", "motion", "velocity", "waypoints", "speed"});
  ObstacleConfig o;
  if (auto shape = node.Find("shape")) o.shape = kShapes[shape->AsChoice(kShapeNames)];
  if (auto motion = node.Find("motion")) o.motion = kMotions[motion->AsChoice(kMotionNames)];
  const std::string motion_name = NameOf(o.motion, kMotions, kMotionNames);

  o.center = node.Require("center").As<Eigen::Vector2d>();
  if (o.shape == ObstacleShape::kCircle) {
    RejectKeys(node, {"size", "yaw"}, "shape 'circle' (a circle has a radius)");
    node.Get("radius", &o.radius);
  } else {
    RejectKeys(node, {"radius"}, "shape 'box' (a box has a size [w, h] and a yaw)");
    node.Get("size", &o.size);
    node.Get("yaw", &o.yaw);
  }
  switch (o.motion) {
    case ObstacleMotion::kStatic:
      RejectKeys(node, {"velocity", "waypoints", "speed"}, "motion 'static'");
      break;
    case ObstacleMotion::kLinear:
    case ObstacleMotion::kBounce:
      RejectKeys(node, {"waypoints", "speed"},
                 "motion '" + motion_name + "' (it moves with a constant velocity)");
      node.Get("velocity", &o.velocity);
      break;
    case ObstacleMotion::kWaypoints:
      RejectKeys(node, {"velocity"}, "motion 'waypoints' (it moves at a constant speed)");
      if (auto waypoints = node.Find("waypoints")) {
        waypoints->ForEachListItem([&o](const YamlNode& item, std::size_t) {
          o.waypoints.push_back(item.As<Eigen::Vector2d>());
        });
      }
      node.Get("speed", &o.speed);
      break;
  }
  return o;
}

using internal::FormatNumber;

void EmitNumbers(YAML::Emitter& out, std::initializer_list<double> values) {
  out << YAML::Flow << YAML::BeginSeq;
  for (double v : values)
    out << FormatNumber(v);
  out << YAML::EndSeq;
}

void EmitKeyNumber(YAML::Emitter& out, const char* key, double value) {
  out << YAML::Key << key << YAML::Value << FormatNumber(value);
}

}  // namespace

namespace internal {

void ReadSensorInto(const YamlNode& node, SensorConfig* out) {
  node.CheckKeys({"max_rows", "pad_distance", "range", "robots_as_obstacles"});
  node.Get("max_rows", &out->max_rows);
  node.Get("pad_distance", &out->pad_distance);
  node.Get("range", &out->range);
  node.Get("robots_as_obstacles", &out->robots_as_obstacles);
}

std::string FormatNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end);
}

void ReadRobotInto(const YamlNode& node, bool require_name_and_pose, RobotConfig* out) {
  node.CheckKeys({"name", "pose", "mass", "inertia", "radius", "force_max", "torque_max", "v_max",
                  "omega_max", "v0", "omega0"});
  RobotConfig& r = *out;
  if (require_name_and_pose) {
    r.name = node.Require("name").As<std::string>();
    const auto pose = node.Require("pose").AsNumbers<3>("[x, y, theta]");
    r.pose = Pose2{pose[0], pose[1], pose[2]};
  } else {
    node.Get("name", &r.name);
    if (auto pose_node = node.Find("pose")) {
      const auto pose = pose_node->AsNumbers<3>("[x, y, theta]");
      r.pose = Pose2{pose[0], pose[1], pose[2]};
    }
  }
  node.Get("mass", &r.mass);
  node.Get("inertia", &r.inertia);
  node.Get("radius", &r.radius);
  node.Get("force_max", &r.force_max);
  node.Get("torque_max", &r.torque_max);
  node.Get("v_max", &r.v_max);
  node.Get("omega_max", &r.omega_max);
  node.Get("v0", &r.v0);
  node.Get("omega0", &r.omega0);
}

void ReadWorldInto(const YamlNode& node, WorldConfig* out) {
  node.CheckKeys({"physics", "workspace", "sensor", "robots", "obstacles"});
  WorldConfig& c = *out;
  if (auto physics = node.Find("physics")) ReadPhysics(*physics, &c.physics);
  if (auto workspace = node.Find("workspace")) ReadWorkspace(*workspace, &c.workspace);
  if (auto sensor = node.Find("sensor")) internal::ReadSensorInto(*sensor, &c.sensor);
  if (auto robots = node.Find("robots")) {
    c.robots.clear();
    robots->ForEachListItem(
        [&c](const YamlNode& item, std::size_t) { c.robots.push_back(ReadRobot(item)); });
  }
  if (auto obstacles = node.Find("obstacles")) {
    c.obstacles.clear();
    obstacles->ForEachListItem(
        [&c](const YamlNode& item, std::size_t) { c.obstacles.push_back(ReadObstacle(item)); });
  }
}

}  // namespace internal

WorldConfig ReadWorldConfig(const YamlNode& node) {
  WorldConfig c;
  internal::ReadWorldInto(node, &c);
  node.Require("robots");
  try {
    Validate(c);
  } catch (const std::invalid_argument& e) {
    node.RethrowAt(e);
  }
  return c;
}

WorldConfig ParseWorldYaml(std::string_view text, std::string file) {
  return ReadWorldConfig(YamlDocument::Parse(text, std::move(file)).root());
}

WorldConfig LoadWorldYaml(const std::filesystem::path& path) {
  return ReadWorldConfig(YamlDocument::Load(path).root());
}

namespace internal {

void EmitRobot(YAML::Emitter& out, const RobotConfig& r) {
  out << YAML::BeginMap;
  // Quoted, so that a name such as "1", "true" or "~" reads back as that string.
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << r.name;
  out << YAML::Key << "pose" << YAML::Value;
  EmitNumbers(out, {r.pose.x, r.pose.y, r.pose.theta});
  EmitKeyNumber(out, "mass", r.mass);
  EmitKeyNumber(out, "inertia", r.inertia);
  EmitKeyNumber(out, "radius", r.radius);
  EmitKeyNumber(out, "force_max", r.force_max);
  EmitKeyNumber(out, "torque_max", r.torque_max);
  EmitKeyNumber(out, "v_max", r.v_max);
  EmitKeyNumber(out, "omega_max", r.omega_max);
  EmitKeyNumber(out, "v0", r.v0);
  EmitKeyNumber(out, "omega0", r.omega0);
  out << YAML::EndMap;
}

void EmitSensor(YAML::Emitter& out, const SensorConfig& sensor) {
  out << YAML::BeginMap;
  out << YAML::Key << "max_rows" << YAML::Value << sensor.max_rows;
  EmitKeyNumber(out, "pad_distance", sensor.pad_distance);
  EmitKeyNumber(out, "range", sensor.range);
  out << YAML::Key << "robots_as_obstacles" << YAML::Value
      << (sensor.robots_as_obstacles ? "true" : "false");
  out << YAML::EndMap;
}

void EmitWorld(YAML::Emitter& out, const WorldConfig& c) {
  out << YAML::BeginMap;

  out << YAML::Key << "physics" << YAML::Value << YAML::BeginMap;
  EmitKeyNumber(out, "control_dt", c.physics.control_dt);
  out << YAML::Key << "substeps" << YAML::Value << c.physics.substeps;
  out << YAML::Key << "obstacle_substep_sync" << YAML::Value
      << (c.physics.obstacle_substep_sync ? "true" : "false");
  out << YAML::EndMap;

  out << YAML::Key << "workspace" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "half_extent" << YAML::Value;
  EmitNumbers(out, {c.workspace.half_extent.x(), c.workspace.half_extent.y()});
  out << YAML::EndMap;

  out << YAML::Key << "sensor" << YAML::Value;
  EmitSensor(out, c.sensor);

  out << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const RobotConfig& r : c.robots)
    EmitRobot(out, r);
  out << YAML::EndSeq;

  out << YAML::Key << "obstacles" << YAML::Value;
  if (c.obstacles.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const ObstacleConfig& o : c.obstacles) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "shape" << YAML::Value << NameOf(o.shape, kShapes, kShapeNames);
    out << YAML::Key << "center" << YAML::Value;
    EmitNumbers(out, {o.center.x(), o.center.y()});
    if (o.shape == ObstacleShape::kCircle) {
      EmitKeyNumber(out, "radius", o.radius);
    } else {
      out << YAML::Key << "size" << YAML::Value;
      EmitNumbers(out, {o.size.x(), o.size.y()});
      EmitKeyNumber(out, "yaw", o.yaw);
    }
    out << YAML::Key << "motion" << YAML::Value << NameOf(o.motion, kMotions, kMotionNames);
    if (o.motion == ObstacleMotion::kLinear || o.motion == ObstacleMotion::kBounce) {
      out << YAML::Key << "velocity" << YAML::Value;
      EmitNumbers(out, {o.velocity.x(), o.velocity.y()});
    } else if (o.motion == ObstacleMotion::kWaypoints) {
      out << YAML::Key << "waypoints" << YAML::Value << YAML::Flow << YAML::BeginSeq;
      for (const Eigen::Vector2d& w : o.waypoints)
        EmitNumbers(out, {w.x(), w.y()});
      out << YAML::EndSeq;
      EmitKeyNumber(out, "speed", o.speed);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;

  out << YAML::EndMap;
}

}  // namespace internal

std::string EmitWorldYaml(const WorldConfig& c) {
  Validate(c);
  YAML::Emitter out;
  internal::EmitWorld(out, c);
  if (!out.good()) {
    throw std::logic_error("EmitWorldYaml: yaml-cpp emitter error: " + out.GetLastError());
  }
  return std::string(out.c_str()) + "\n";
}

void SaveWorldYaml(const WorldConfig& config, const std::filesystem::path& path) {
  WriteFileAtomically(path, EmitWorldYaml(config));
}

}  // namespace rlnav
