// Encoder dataset files (docs/scenarios.md, "Encoder dataset files"): reading, emitting and finding
// them by name.
#include "rlnav/scenarios/encoder_dataset.h"

#include <algorithm>
#include <array>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config_yaml.h"
#include "rlnav/scenarios/yaml_node.h"
#include "scenario_internal.h"
#include "world_yaml_internal.h"

namespace rlnav {
namespace {

using internal::ReadSeed;

constexpr std::array<std::string_view, 4> kDatasetTopLevelKeys = {"name", "description", "dataset",
                                                                  "seed"};

EncoderDatasetSpec ReadEncoderDataset(const YamlDocument& document) {
  const YamlNode root = document.root();
  if (!root.IsMap()) root.FailExpected("a map (an encoder dataset file)");
  if (root.Has("env")) {
    root.FailKey("env", "this is a scenario key; an encoder dataset file has `dataset:` instead");
  }
  root.CheckKeys(kDatasetTopLevelKeys);
  EncoderDatasetSpec spec;
  const YamlNode dataset = root.Require("dataset");
  internal::YamlReadArchive::ReadStruct(dataset, &spec.dataset);
  if (auto seed = root.Find("seed")) spec.seed = ReadSeed(*seed);
  if (!root.Get("name", &spec.name))
    spec.name = std::filesystem::path(document.file()).stem().string();
  root.Get("description", &spec.description);
  if (spec.name.empty()) root.Require("name").FailExpected("a non-empty name");
  try {
    Validate(spec.dataset);
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    // Validate(CollisionDatasetConfig) names fields as "CollisionDatasetConfig.<field>: ..." or
    // "<field>: ..."; report it at the field below `dataset`.
    std::string_view message = e.what();
    constexpr std::string_view kPrefix = "CollisionDatasetConfig.";
    if (message.substr(0, kPrefix.size()) == kPrefix) message.remove_prefix(kPrefix.size());
    const std::size_t colon = message.find(": ");
    if (colon == std::string_view::npos) dataset.Fail(std::string(message));
    dataset.FailAt(message.substr(0, colon), std::string(message.substr(colon + 2)));
  }
  return spec;
}

}  // namespace

EncoderDatasetSpec ParseEncoderDataset(std::string_view text, std::string file) {
  return ReadEncoderDataset(YamlDocument::Parse(text, std::move(file)));
}

EncoderDatasetSpec LoadEncoderDataset(const std::filesystem::path& path) {
  EncoderDatasetSpec spec = ReadEncoderDataset(YamlDocument::Load(path));
  spec.file = path;
  return spec;
}

std::string EmitEncoderDataset(const EncoderDatasetSpec& spec) {
  Validate(spec.dataset);
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << spec.name;
  out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << spec.description;
  out << YAML::Key << "dataset" << YAML::Value;
  CollisionDatasetConfig dataset = spec.dataset;  // the archives take pointers: they also read
  internal::YamlEmitArchive::EmitStruct(&out, &dataset);
  out << YAML::Key << "seed" << YAML::Value << spec.seed;
  out << YAML::EndMap;
  if (!out.good()) {
    throw std::logic_error("EmitEncoderDataset: yaml-cpp emitter error: " + out.GetLastError());
  }
  std::string text = out.c_str();
  text += '\n';
  return text;
}

EncoderDatasetSpec LoadEncoderDatasetByName(std::string_view path_or_name) {
  if (internal::NamesAFile(path_or_name)) {
    return LoadEncoderDataset(std::filesystem::path(path_or_name));
  }
  const std::filesystem::path path = ScenarioDirectory() / (std::string(path_or_name) + ".yaml");
  std::error_code ec;
  if (path_or_name.empty() || !std::filesystem::is_regular_file(path, ec) ||
      !IsEncoderDatasetFile(path)) {
    std::string message = "unknown encoder dataset '";
    message += path_or_name;
    const std::vector<std::string> names = BuiltinEncoderDatasetNames();
    if (names.empty()) {
      // Not "built-in: ;": say where none was found.
      message += "' (no built-in encoder dataset files in '";
      message += ScenarioDirectory().string();
      message += "'; give the path of a .yaml file, or set RLNAV_SCENARIO_DIR)";
      throw std::invalid_argument(message);
    }
    message += "' (built-in: ";
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i > 0) message += ", ";
      message += names[i];
    }
    message += "; or give the path of a .yaml file)";
    throw std::invalid_argument(message);
  }
  return LoadEncoderDataset(path);
}

std::vector<std::string> BuiltinEncoderDatasetNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory(), ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml" &&
        IsEncoderDatasetFile(entry.path())) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace rlnav
