// Pieces of the WORLD.yaml binding that the scenario binding reuses: reading onto existing values
// (so that a scenario's `world:` overrides the env's default world key by key) and emitting into a
// larger document. yaml-cpp types stay in src/.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

#include "rlnav/env/config.h"
#include "rlnav/scenarios/yaml_node.h"

namespace rlnav::internal {

/// Reads the keys present in the map `node` onto `*out` without validating: `physics`,
/// `workspace` and `sensor` merge key by key, `robots` and `obstacles` replace the lists.
void ReadWorldInto(const YamlNode& node, WorldConfig* out);

/// Reads the keys present in the map `node` onto `*out`; `name` and `pose` are required if
/// `require_name_and_pose` (world robots) and optional otherwise (a follower's body, whose pose is
/// drawn at reset).
void ReadRobotInto(const YamlNode& node, bool require_name_and_pose, RobotConfig* out);

/// Reads the keys present in the sensor map `node` onto `*out` (max_rows, pad_distance, range,
/// robots_as_obstacles) without validating.
void ReadSensorInto(const YamlNode& node, SensorConfig* out);

/// Emits `sensor` as a map, every key written.
void EmitSensor(YAML::Emitter& out, const SensorConfig& sensor);

/// Emits `config` as a map, every key written (no validation).
void EmitWorld(YAML::Emitter& out, const WorldConfig& config);

/// Emits `robot` as a map, every key written.
void EmitRobot(YAML::Emitter& out, const RobotConfig& robot);

/// Shortest decimal text that parses back to the same double; .inf, -.inf, .nan otherwise.
std::string FormatNumber(double value);

}  // namespace rlnav::internal
