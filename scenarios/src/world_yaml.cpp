#include "rlnav/scenarios/world_yaml.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "config_yaml.h"
#include "rlnav/env/schema.h"
#include "rlnav/io/file_io.h"
#include "world_yaml_internal.h"

namespace rlnav {

namespace internal {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, end);
}

}  // namespace internal

// The world's schema is WorldConfig::Serialize (rlnav/env/config.h): the YAML archives read and
// write it, ValidateConfig checks it.
WorldConfig ReadWorldConfig(const YamlNode& node) {
  WorldConfig c;
  internal::YamlReadArchive::ReadStruct(node, &c);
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

std::string EmitWorldYaml(const WorldConfig& c) {
  Validate(c);
  YAML::Emitter out;
  WorldConfig copy = c;  // the archives take pointers: they also read
  internal::YamlEmitArchive::EmitStruct(&out, &copy);
  if (!out.good()) {
    throw std::logic_error("EmitWorldYaml: yaml-cpp emitter error: " + out.GetLastError());
  }
  return std::string(out.c_str()) + "\n";
}

void SaveWorldYaml(const WorldConfig& config, const std::filesystem::path& path) {
  WriteFileAtomically(path, EmitWorldYaml(config));
}

}  // namespace rlnav
