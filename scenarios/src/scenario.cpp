// Loading a scenario: the files of its `base:` chain collected as layers and merged onto the
// env's defaults (ReadLayers, with the section readers of scenario_read.cpp), an error reported
// in the layer that set the value (RethrowInLayers); ParseScenario and LoadScenario.
#include "rlnav/scenarios/scenario.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>
#include <vector>

#include "config_yaml.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/yaml_node.h"
#include "scenario_internal.h"
#include "scenario_source.h"
#include "warnings.h"

namespace rlnav {
namespace {

using internal::ModelContext;
using internal::ModelPaths;
using internal::YamlReadArchive;

constexpr std::array<std::string_view, 4> kKindNames = {"navigation", "leader", "follower",
                                                        "formation"};
constexpr std::array<EnvKind, 4> kKinds = {EnvKind::kNavigation, EnvKind::kLeader,
                                           EnvKind::kFollower, EnvKind::kFormation};

constexpr std::array<std::string_view, 11> kTopLevelKeys = {
    "name",          "description",     "base",  "env",      "config",    "encoder",
    "leader_policy", "follower_shield", "agent", "training", "evaluation"};

// --- layered loading ---

using internal::Layer;

std::filesystem::path Directory(const std::string& file) {
  return std::filesystem::path(file).parent_path();
}

// The canonical form of `path` for cycle detection (the lexical one if it does not exist).
std::filesystem::path Canonical(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  if (ec) return std::filesystem::absolute(path).lexically_normal();
  return canonical;
}

// Appends the layers of the chain that ends in `document` (base-most first). `chain` holds the
// canonical paths of the files that extend this one, for cycle detection.
void CollectLayers(YamlDocument document, std::vector<std::filesystem::path>* chain,
                   std::vector<Layer>* layers) {
  const YamlNode root = document.root();
  if (!root.IsMap()) root.FailExpected("a map (a scenario file)");
  if (root.Has("dataset") && !root.Has("env")) {
    root.FailKey("dataset",
                 "this is an encoder dataset file, not a scenario (use it with "
                 "`rlnav encoder dataset --config`)");
  }
  root.CheckKeys(kTopLevelKeys);
  if (auto base = root.Find("base")) {
    const std::string text = base->As<std::string>();
    if (text.empty()) base->FailExpected("the path of a scenario file");
    std::filesystem::path path = text;
    if (path.is_relative()) path = Directory(document.file()) / path;
    const std::filesystem::path canonical = Canonical(path);
    for (std::size_t i = 0; i < chain->size(); ++i) {
      if ((*chain)[i] != canonical) continue;
      std::string cycle;
      for (std::size_t j = i; j < chain->size(); ++j) {
        cycle += (*chain)[j].filename().string();
        cycle += " -> ";
      }
      cycle += canonical.filename().string();
      base->Fail("base cycle: " + cycle);
    }
    std::optional<YamlDocument> base_document;
    try {
      base_document = YamlDocument::Parse(ReadTextFile(path, kYamlFileSizeLimit),
                                          path.lexically_normal().string());
    } catch (const InputError& e) {
      // A base that cannot be read is reported where it is named, with the file it resolves to
      // ("<path>: cannot read file: ..."); errors inside it stay there.
      if (e.location().line != 0) throw;
      base->Fail(std::string("cannot read base scenario: ") + e.what());
    }
    chain->push_back(canonical);
    CollectLayers(std::move(*base_document), chain, layers);
    chain->pop_back();
  }
  layers->push_back(Layer{document, root});
}

// The node at `path` below `root` as far as the document has it, and whether the layer set the
// value at `path` (a scalar or a list on the way replaces whatever the layers below had).
struct PathMatch {
  std::size_t length = 0;
  bool owns = false;
};

PathMatch MatchPath(const YamlNode& root, std::string_view path) {
  PathMatch match;
  YamlNode node = root;
  std::size_t pos = 0;
  while (pos < path.size()) {
    if (node.IsScalar() || node.IsList()) {
      match.owns = true;
      if (!node.IsList()) return match;
    }
    std::size_t end = path.find_first_of(".[", path[pos] == '[' ? pos + 1 : pos);
    if (end == std::string_view::npos) end = path.size();
    if (path[pos] == '[') {
      const std::size_t close = path.find(']', pos);
      if (!node.IsList() || close == std::string_view::npos) return match;
      std::size_t index = 0;
      for (std::size_t i = pos + 1; i < close; ++i)
        index = index * 10 + static_cast<std::size_t>(path[i] - '0');
      if (index >= node.size()) return match;
      node = node.At(index);
      end = close + 1;
    } else {
      if (!node.IsMap()) return match;
      std::optional<YamlNode> child = node.Find(path.substr(pos, end - pos));
      if (!child) return match;
      node = *child;
    }
    match.length = end;
    pos = end < path.size() && path[end] == '.' ? end + 1 : end;
  }
  match.owns = true;
  return match;
}

// Reports a Validate error "<path>: <detail>" in the layer whose value it concerns: the topmost
// layer that set the value (or replaced a list or scalar on its path), else the one holding most
// of the path.
}  // namespace

namespace internal {

[[noreturn]] void RethrowInLayers(const std::invalid_argument& error,
                                  const std::vector<Layer>& layers) {
  const std::string_view message = error.what();
  const std::size_t colon = message.find(": ");
  const std::string_view field = message.substr(0, colon);
  const YamlNode& top = layers.back().root;
  if (colon == std::string_view::npos || field.empty() ||
      field.find_first_of(" \t'\"") != std::string_view::npos) {
    top.Fail(std::string(message));
  }
  const Layer* best = &layers.back();
  std::size_t best_length = 0;
  for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
    const PathMatch match = MatchPath(it->root, field);
    if (match.owns) {
      best = &*it;
      break;
    }
    if (match.length > best_length) {
      best = &*it;
      best_length = match.length;
    }
  }
  best->root.FailAt(field, std::string(message.substr(colon + 2)));
}

}  // namespace internal

namespace {

using internal::RethrowInLayers;

Scenario ReadLayers(const std::vector<Layer>& layers) {
  const YamlNode& top = layers.back().root;
  Scenario s;
  // The kind: every layer that names it must agree.
  std::optional<EnvKind> kind;
  std::string kind_file;
  for (const Layer& layer : layers) {
    if (auto env = layer.root.Find("env")) {
      const EnvKind k = kKinds[env->AsChoice(kKindNames)];
      if (kind && *kind != k) {
        env->Fail("expected '" + std::string(ToString(*kind)) + "' (the env of the base " +
                  kind_file + "), got " + env->Describe());
      }
      kind = k;
      kind_file = Quote(layer.document.file());
    }
  }
  if (!kind) throw InputError(top.location(), "env", "missing required key");
  s.config = DefaultEnvConfig(*kind);
  const EnvKind k = *kind;

  // Each section is read by its struct's schema (Serialize), key by key onto the layers below,
  // except leader_policy and follower_shield, whose maps replace the base's whole.
  ModelPaths models;
  for (const Layer& layer : layers) {
    const YamlNode& root = layer.root;
    const ModelContext context{Directory(layer.document.file()), &models};
    if (auto config = root.Find("config")) {
      std::visit([&](auto& c) { YamlReadArchive::ReadStruct(*config, &c); }, s.config);
    }
    for (const internal::Section& section : internal::kSections) {
      if (root.Has(section.key) && !section.applies(k)) {
        root.FailKey(section.key, "key does not apply to env '" + std::string(ToString(k)) + "' (" +
                                      std::string(section.why) + ")");
      }
    }
    if (auto encoder = root.Find("encoder")) {
      YamlReadArchive::ReadStruct(*encoder, &s.encoder, &context);
    }
    if (auto policy = root.Find("leader_policy")) {
      s.leader_policy = LeaderPolicySpec{};
      YamlReadArchive::ReadStruct(*policy, &s.leader_policy, &context);
    }
    if (auto shield = root.Find("follower_shield")) {
      s.follower_shield = FollowerShieldSpec{};
      s.follower_shield.enabled = true;
      YamlReadArchive::ReadStruct(*shield, &s.follower_shield);
    }
    if (auto agent = root.Find("agent")) YamlReadArchive::ReadStruct(*agent, &s.agent);
    if (auto training = root.Find("training")) {
      YamlReadArchive::ReadStruct(*training, &s.training, &context, k);
    }
    if (auto evaluation = root.Find("evaluation")) {
      YamlReadArchive::ReadStruct(*evaluation, &s.evaluation, &context, k);
    }
  }
  models.Resolve();
  // Name and description describe the file itself and are not inherited.
  if (!top.Get("name", &s.name)) {
    s.name = std::filesystem::path(layers.back().document.file()).stem().string();
  }
  top.Get("description", &s.description);
  if (s.name.empty()) {
    top.Require("name").FailExpected("a non-empty name");
  }
  try {
    Validate(s);
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    RethrowInLayers(e, layers);
  }
  s.source = std::make_shared<const ScenarioSource>(ScenarioSource{layers});
  return s;
}

Scenario LoadDocument(YamlDocument document) {
  std::vector<std::filesystem::path> chain;
  if (!document.file().empty() && document.file().front() != '<')
    chain.push_back(Canonical(document.file()));
  std::vector<Layer> layers;
  CollectLayers(std::move(document), &chain, &layers);
  return ReadLayers(layers);
}

}  // namespace

std::string_view ToString(EnvKind kind) {
  for (std::size_t i = 0; i < kKinds.size(); ++i) {
    if (kKinds[i] == kind) return kKindNames[i];
  }
  return "?";
}

std::uint64_t EvaluationSpec::SeedOf(int episode) const {
  if (episode >= 0 && static_cast<std::size_t>(episode) < seeds.size()) {
    return seeds[static_cast<std::size_t>(episode)];
  }
  return seed + static_cast<std::uint64_t>(episode);
}

EnvConfig DefaultEnvConfig(EnvKind kind) {
  switch (kind) {
    case EnvKind::kNavigation:
      return NavigationConfig{};
    case EnvKind::kLeader:
      return LeaderConfig{};
    case EnvKind::kFollower:
      return FollowerConfig{};
    case EnvKind::kFormation:
      return FormationConfig{};
  }
  throw std::invalid_argument("DefaultEnvConfig: unknown env kind");
}

const WorldConfig& Scenario::world() const {
  struct WorldOf {
    const WorldConfig& operator()(const NavigationConfig& c) const { return c.world; }
    const WorldConfig& operator()(const LeaderConfig& c) const { return c.world; }
    const WorldConfig& operator()(const FollowerConfig& c) const { return c.leader.world; }
    const WorldConfig& operator()(const FormationConfig& c) const {
      return c.follower.leader.world;
    }
  };
  return std::visit(WorldOf{}, config);
}

Scenario ParseScenario(std::string_view text, std::string file) {
  Scenario s = LoadDocument(YamlDocument::Parse(text, std::move(file)));
  internal::PrintScenarioWarnings(s, std::cerr);  // once per load (warnings.cpp)
  return s;
}

Scenario LoadScenario(const std::filesystem::path& path) {
  Scenario s = LoadDocument(YamlDocument::Load(path));
  s.file = path;
  internal::PrintScenarioWarnings(s, std::cerr);  // once per load (warnings.cpp)
  return s;
}

}  // namespace rlnav
