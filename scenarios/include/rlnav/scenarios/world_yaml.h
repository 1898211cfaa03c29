// WORLD.yaml: a rlnav::WorldConfig as a YAML file (keys, units and defaults in docs/world_yaml.md).
// Loading is strict: unknown keys, keys that do not apply (a radius on a box), wrong types, missing
// required keys and values rlnav::Validate rejects are InputErrors with the file, line, column and
// key path. Keys left out keep the defaults of the config structs.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "rlnav/env/config.h"
#include "rlnav/scenarios/yaml_node.h"

namespace rlnav {

/// Reads a world from a map node (the top level of a WORLD.yaml, or a `world:` entry of a
/// scenario file) and validates it, reporting Validate's errors at the offending key's line.
WorldConfig ReadWorldConfig(const YamlNode& node);

/// Parses WORLD.yaml text; `file` names it in messages.
WorldConfig ParseWorldYaml(std::string_view text, std::string file = "<string>");

/// Loads the WORLD.yaml at `path`.
WorldConfig LoadWorldYaml(const std::filesystem::path& path);

/// The YAML text of `config`, every key written explicitly, numbers in shortest round-trip form,
/// so that ParseWorldYaml(EmitWorldYaml(c)) == c for any valid c whose fields that do not apply
/// (the radius of a box, the velocity of a static obstacle, ...) hold their defaults. Throws
/// std::invalid_argument if `config` does not pass Validate.
std::string EmitWorldYaml(const WorldConfig& config);

/// Writes EmitWorldYaml(config) to `path` atomically (see WriteFileAtomically).
void SaveWorldYaml(const WorldConfig& config, const std::filesystem::path& path);

}  // namespace rlnav
