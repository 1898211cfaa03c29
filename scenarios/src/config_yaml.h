// The YAML archives of the schemas (rlnav/env/schema.h: the env configs; rlnav/agents/configs.h
// and rlnav/scenarios/scenario.h: the other scenario sections): reading a struct from a map onto
// its current values (keys left out keep them), emitting every key, and listing the keys the
// strict reader accepts. One Serialize per struct drives all three, so that a field cannot be read
// but not written, or accepted but not checked. yaml-cpp stays in src/.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rlnav/env/schema.h"
#include "rlnav/scenarios/scenario.h"
#include "rlnav/scenarios/yaml_node.h"
#include "world_yaml_internal.h"

namespace rlnav::internal {

/// A seed: an integer >= 0.
std::uint64_t ReadSeed(const YamlNode& node);

/// The model file a `model:` value names (ResolveModelPath relative to `dir`, the directory of
/// the file the node is in); an error at the key if there is none.
std::filesystem::path ReadModel(const YamlNode& node, const std::filesystem::path& dir);

// The `model:` values of a scenario's layers, looked up once every layer has been read, so that
// a value a later layer replaces is never looked up: a child that names its own encoder model
// loads where its base's model file does not exist.
class ModelPaths {
 public:
  // Sets `*target` to the value of `node` as written (`dir`: the directory of the file the node
  // is in); Resolve() replaces it with the file's path. `target` must outlive Resolve().
  void Read(const YamlNode& node, const std::filesystem::path& dir, std::filesystem::path* target) {
    const std::string text = node.As<std::string>();
    if (text.empty()) node.FailExpected("the path of a model file");
    *target = text;
    entries_.push_back(Entry{node, dir, target, text});
  }
  // Looks up each target's value as its last layer wrote it, reporting a missing file at that
  // layer's key; a target that a later layer reset (a leader_policy map replaces its base's
  // whole) or set again is looked up once, for the value it holds.
  void Resolve() {
    std::vector<const std::filesystem::path*> done;
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
      if (std::find(done.begin(), done.end(), it->target) != done.end()) continue;
      done.push_back(it->target);
      if (it->target->native() == it->text) *it->target = ReadModel(it->node, it->dir);
    }
  }

 private:
  struct Entry {
    YamlNode node;
    std::filesystem::path dir;
    std::filesystem::path* target;
    std::string text;
  };
  std::vector<Entry> entries_;
};

/// Where a reader puts the `model:` values it meets: the directory of the file being read and the
/// scenario's ModelPaths. Without one a model key is an error (a config that holds none).
struct ModelContext {
  std::filesystem::path dir;
  ModelPaths* models = nullptr;
};

/// The keys a struct's map may hold (retired ones included), in schema order.
class KeysArchive {
 public:
  template <class... Rest>
  void Visit(std::string_view key, Rest&&...) {
    Add(key);
  }
  template <class... Rest>
  void VisitBody(std::string_view key, Rest&&...) {
    Add(key);
  }
  template <class... Rest>
  void VisitChoice(std::string_view key, Rest&&...) {
    Add(key);
  }
  template <class... Rest>
  void VisitModel(std::string_view key, Rest&&...) {
    Add(key);
  }
  template <class... Rest>
  void VisitName(std::string_view key, Rest&&...) {
    Add(key);
  }
  template <class... Rest>
  void VisitList(std::string_view key, Rest&&...) {
    Add(key);
  }
  template <class T>
  void VisitPart(std::string_view key, T*) {
    Add(key);
  }
  template <class T>
  void VisitOptionalPart(std::string_view key, std::optional<T>*) {
    Add(key);
  }
  template <class Got>
  void Rule(std::string_view, bool, std::string_view, const Got&) {}
  void Retired(std::string_view key, double, std::string_view) { Add(key); }
  /// Every key is listed, whether it applies or not (a reader then says why it does not).
  bool Applies(std::string_view, bool, std::string_view) { return true; }
  void Require(std::string_view, bool) {}
  bool WrittenIf(std::string_view, bool) { return true; }

  const std::vector<std::string_view>& keys() const { return keys_; }

 private:
  void Add(std::string_view key) {
    for (std::string_view k : keys_) {
      if (k == key) return;
    }
    keys_.push_back(key);
  }
  std::vector<std::string_view> keys_;
};

/// Reads the keys present in one map onto the struct's fields, without range checks (Validate
/// checks the merged scenario once).
class YamlReadArchive {
 public:
  explicit YamlReadArchive(const YamlNode& node, const ModelContext* models = nullptr)
      : node_(node), models_(models) {}

  void Visit(std::string_view key, double* v, const Range&) { node_.Get(key, v); }
  void Visit(std::string_view key, int* v, const IntRange&) { node_.Get(key, v); }
  void Visit(std::string_view key, bool* v) { node_.Get(key, v); }
  void Visit(std::string_view key, Eigen::Vector2d* v, const Range&) { node_.Get(key, v); }
  void Visit(std::string_view key, long* v, const IntRange&) { node_.Get(key, v); }
  /// An integer >= 0.
  void Visit(std::string_view key, std::uint64_t* v);
  void Visit(std::string_view key, std::optional<double>* v, const Range&);
  void Visit(std::string_view key, std::optional<int>* v, const IntRange&);
  /// A list replaces the current one whole.
  void Visit(std::string_view key, std::vector<Eigen::Vector2d>* list, const Range&);
  void Visit(std::string_view key, std::vector<int>* list, const IntRange&);
  void Visit(std::string_view key, std::vector<std::uint64_t>* list);
  void Visit(std::string_view key, std::vector<Pose2>* list);
  /// The value as written; the ModelContext's ModelPaths finds the file once every layer is read.
  void VisitModel(std::string_view key, std::filesystem::path* path);
  template <std::size_t N>
  void VisitChoice(std::string_view key, std::string* v,
                   const std::array<std::string_view, N>& names) {
    if (std::optional<YamlNode> node = node_.Find(key)) *v = names[node->AsChoice(names)];
  }
  void VisitName(std::string_view key, std::string* name) { node_.Get(key, name); }
  void Visit(std::string_view key, Pose2* pose, const Range&);
  /// A list replaces the current one whole; each item is read as a map onto a default T.
  template <class T>
  void VisitList(std::string_view key, std::vector<T>* list, const ListLimits&) {
    std::optional<YamlNode> node = node_.Find(key);
    if (!node) return;
    list->clear();
    node->ForEachListItem([this, list](const YamlNode& item, std::size_t) {
      T value{};
      ReadStruct(item, &value, models_);
      list->push_back(std::move(value));
    });
  }
  /// The robot keys of docs/world_yaml.md; `name` only if the config names the robot, `pose`
  /// never (the env places it): both retired at the values older files wrote.
  void VisitBody(std::string_view key, RobotBody* body, std::string* name);
  template <class E, std::size_t N>
  void VisitChoice(std::string_view key, E* v, const std::array<Choice<E>, N>& choices) {
    std::optional<YamlNode> node = node_.Find(key);
    if (!node) return;
    std::array<std::string_view, N> names;
    for (std::size_t i = 0; i < N; ++i)
      names[i] = choices[i].name;
    *v = choices[node->AsChoice(names)].value;
  }
  template <class T>
  void VisitPart(std::string_view key, T* part) {
    if (std::optional<YamlNode> node = node_.Find(key)) ReadStruct(*node, part, models_);
  }
  /// Present in the file: set, from its defaults and the file's keys; absent: left as it is.
  template <class T>
  void VisitOptionalPart(std::string_view key, std::optional<T>* part) {
    if (std::optional<YamlNode> node = node_.Find(key)) {
      if (!part->has_value()) part->emplace();
      ReadStruct(*node, &**part, models_);
    }
  }
  template <class Got>
  void Rule(std::string_view, bool, std::string_view, const Got&) {}
  /// Accepted with exactly `value`; any other value is an error at the key (it has no effect).
  void Retired(std::string_view key, double value, std::string_view why);
  /// A key that does not apply is an error at the key, `why` its message.
  bool Applies(std::string_view key, bool applies, std::string_view why) {
    if (!applies && node_.Has(key)) node_.FailKey(key, std::string(why));
    return applies;
  }
  /// "missing required key" at the map if `required` and the map does not set it.
  void Require(std::string_view key, bool required) {
    if (required && !node_.Has(key)) node_.Require(key);
  }
  bool WrittenIf(std::string_view, bool) { return true; }

  /// Checks the keys of the map `node` against T's schema, then reads them onto `*out`; `args`
  /// go to Serialize after the archive (a scenario section's env kind).
  template <class T, class... Args>
  static void ReadStruct(const YamlNode& node, T* out, const ModelContext* models = nullptr,
                         Args... args) {
    KeysArchive keys;
    out->Serialize(&keys, args...);
    node.CheckKeys(keys.keys());
    YamlReadArchive reader(node, models);
    out->Serialize(&reader, args...);
  }

 private:
  YamlNode node_;
  const ModelContext* models_;
};

/// Emits every key of a struct into the current map, in schema order (retired keys are not
/// written).
class YamlEmitArchive {
 public:
  explicit YamlEmitArchive(YAML::Emitter* out) : out_(*out) {}

  void Visit(std::string_view key, double* v, const Range&) {
    Key(key);
    out_ << FormatNumber(*v);
  }
  void Visit(std::string_view key, int* v, const IntRange&) {
    Key(key);
    out_ << *v;
  }
  void Visit(std::string_view key, bool* v) {
    Key(key);
    out_ << (*v ? "true" : "false");
  }
  void Visit(std::string_view key, Eigen::Vector2d* v, const Range&) {
    Key(key);
    EmitVector(*v);
  }
  void Visit(std::string_view key, std::vector<Eigen::Vector2d>* list, const Range&);
  void Visit(std::string_view key, long* v, const IntRange&) {
    Key(key);
    out_ << *v;
  }
  void Visit(std::string_view key, std::uint64_t* v) {
    Key(key);
    out_ << *v;
  }
  /// Not written when not set.
  void Visit(std::string_view key, std::optional<double>* v, const Range&) {
    if (!v->has_value()) return;
    Key(key);
    out_ << FormatNumber(**v);
  }
  void Visit(std::string_view key, std::optional<int>* v, const IntRange&) {
    if (!v->has_value()) return;
    Key(key);
    out_ << **v;
  }
  void Visit(std::string_view key, std::vector<int>* list, const IntRange&);
  void Visit(std::string_view key, std::vector<std::uint64_t>* list);
  void Visit(std::string_view key, std::vector<Pose2>* list);
  /// A shipped model by its bare name (portable), any other as the absolute path it was resolved
  /// to; not written when empty.
  void VisitModel(std::string_view key, std::filesystem::path* path);
  template <std::size_t N>
  void VisitChoice(std::string_view key, std::string* v, const std::array<std::string_view, N>&) {
    Key(key);
    out_ << *v;
  }
  /// Quoted, so that a name such as "1", "true" or "~" reads back as that string.
  void VisitName(std::string_view key, std::string* name) {
    Key(key);
    out_ << YAML::DoubleQuoted << *name;
  }
  void Visit(std::string_view key, Pose2* pose, const Range&) {
    Key(key);
    out_ << YAML::Flow << YAML::BeginSeq << FormatNumber(pose->x) << FormatNumber(pose->y)
         << FormatNumber(pose->theta) << YAML::EndSeq;
  }
  /// Each item a map (on one line if `limits.flow`); an empty list as [].
  template <class T>
  void VisitList(std::string_view key, std::vector<T>* list, const ListLimits& limits) {
    Key(key);
    if (list->empty()) out_ << YAML::Flow;
    out_ << YAML::BeginSeq;
    for (T& item : *list) {
      if (limits.flow) out_ << YAML::Flow;
      EmitStruct(&out_, &item);
    }
    out_ << YAML::EndSeq;
  }
  void VisitBody(std::string_view key, RobotBody* body, std::string* name);
  template <class E, std::size_t N>
  void VisitChoice(std::string_view key, E* v, const std::array<Choice<E>, N>& choices) {
    for (const Choice<E>& c : choices) {
      if (c.value != *v) continue;
      Key(key);
      out_ << std::string(c.name);
      return;
    }
    throw std::logic_error("YamlEmitArchive: an enumerator without a name");
  }
  template <class T>
  void VisitPart(std::string_view key, T* part) {
    Key(key);
    EmitStruct(&out_, part);
  }
  /// Written only when set.
  template <class T>
  void VisitOptionalPart(std::string_view key, std::optional<T>* part) {
    if (part->has_value()) VisitPart(key, &**part);
  }
  template <class Got>
  void Rule(std::string_view, bool, std::string_view, const Got&) {}
  void Retired(std::string_view, double, std::string_view) {}
  /// A key that does not apply is not written.
  bool Applies(std::string_view, bool applies, std::string_view) { return applies; }
  void Require(std::string_view, bool) {}
  bool WrittenIf(std::string_view, bool written) { return written; }

  /// Emits `*value` as a map; `args` go to Serialize after the archive.
  template <class T, class... Args>
  static void EmitStruct(YAML::Emitter* out, T* value, Args... args) {
    *out << YAML::BeginMap;
    YamlEmitArchive archive(out);
    value->Serialize(&archive, args...);
    *out << YAML::EndMap;
  }

 private:
  void Key(std::string_view key) { out_ << YAML::Key << std::string(key) << YAML::Value; }
  void EmitVector(const Eigen::Vector2d& v);
  YAML::Emitter& out_;
};

}  // namespace rlnav::internal
