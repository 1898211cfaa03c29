// Writing a scenario back as YAML: EmitScenario (every key of its kind, no `base`),
// TrainingScenarioText (the text `rlnav train` keeps in its checkpoints) and SaveScenario.
#include "rlnav/scenarios/scenario.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config_yaml.h"
#include "rlnav/io/file_io.h"
#include "scenario_internal.h"
#include "world_yaml_internal.h"

namespace rlnav {

namespace {

using internal::YamlEmitArchive;

// `key: ` and the struct's map, by its schema; `args` go to its Serialize.
template <class T, class... Args>
void EmitSection(YAML::Emitter& out, const char* key, T* value, Args... args) {
  out << YAML::Key << key << YAML::Value;
  YamlEmitArchive::EmitStruct(&out, value, args...);
}

}  // namespace

std::string EmitScenario(const Scenario& scenario) {
  Validate(scenario);
  Scenario s = scenario;  // the archives take pointers: they also read
  const EnvKind kind = s.kind();
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << s.name;
  out << YAML::Key << "description" << YAML::Value << YAML::DoubleQuoted << s.description;
  out << YAML::Key << "env" << YAML::Value << std::string(ToString(kind));
  out << YAML::Key << "config" << YAML::Value;
  std::visit([&out](auto& c) { YamlEmitArchive::EmitStruct(&out, &c); }, s.config);
  if (internal::SectionApplies("encoder", kind)) EmitSection(out, "encoder", &s.encoder);
  if (internal::SectionApplies("leader_policy", kind)) {
    EmitSection(out, "leader_policy", &s.leader_policy);
  }
  if (s.follower_shield.enabled && internal::SectionApplies("follower_shield", kind)) {
    EmitSection(out, "follower_shield", &s.follower_shield);
  }
  EmitSection(out, "agent", &s.agent);
  EmitSection(out, "training", &s.training, kind);
  EmitSection(out, "evaluation", &s.evaluation, kind);
  out << YAML::EndMap;
  if (!out.good()) {
    throw std::logic_error("EmitScenario: yaml-cpp emitter error: " + out.GetLastError());
  }
  std::string text = out.c_str();
  text += '\n';
  return text;
}

std::string TrainingScenarioText(const Scenario& scenario, std::string_view algorithm) {
  Scenario s = scenario;
  s.name = "training";
  s.description.clear();
  s.file.clear();
  s.source = nullptr;
  s.evaluation = EvaluationSpec{};
  s.follower_shield = FollowerShieldSpec{};
  s.agent.algorithm = std::string(algorithm);
  const agents::AgentConfigs configs;
  if (algorithm != "ddpg") s.agent.configs.ddpg = configs.ddpg;
  if (algorithm != "td3") s.agent.configs.td3 = configs.td3;
  if (algorithm != "sac") s.agent.configs.sac = configs.sac;
  const agents::TrainerConfig defaults;
  agents::TrainerConfig& t = s.training.trainer;
  t.max_episodes = defaults.max_episodes;
  t.max_wall_seconds = defaults.max_wall_seconds;
  t.checkpoint_every = defaults.checkpoint_every;
  t.checkpoint_replay = defaults.checkpoint_replay;
  t.update_threads = defaults.update_threads;
  t.progress_seconds = defaults.progress_seconds;
  t.seed = defaults.seed;
  s.training.stop_score.reset();
  return EmitScenario(s);
}

void SaveScenario(const Scenario& scenario, const std::filesystem::path& path) {
  WriteFileAtomically(path, EmitScenario(scenario));
}

}  // namespace rlnav
