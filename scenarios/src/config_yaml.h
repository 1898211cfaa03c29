// The YAML archives of the env config schemas (rlnav/env/schema.h): reading a config struct from a
// map onto its current values (keys left out keep them), emitting every key, and listing the keys
// the strict reader accepts. One Serialize per struct drives all three, so that a field cannot be
// read but not written, or accepted but not checked. yaml-cpp stays in src/.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rlnav/env/schema.h"
#include "rlnav/scenarios/yaml_node.h"
#include "world_yaml_internal.h"

namespace rlnav::internal {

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
  template <class T>
  void VisitPart(std::string_view key, T*) {
    Add(key);
  }
  void Rule(std::string_view, bool, std::string_view, double) {}
  void Retired(std::string_view key, double, std::string_view) { Add(key); }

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
  explicit YamlReadArchive(const YamlNode& node) : node_(node) {}

  void Visit(std::string_view key, double* v, const Range&) { node_.Get(key, v); }
  void Visit(std::string_view key, int* v, const IntRange&) { node_.Get(key, v); }
  void Visit(std::string_view key, bool* v) { node_.Get(key, v); }
  void Visit(std::string_view key, Eigen::Vector2d* v, const Range&) { node_.Get(key, v); }
  /// A list replaces the current one whole.
  void Visit(std::string_view key, std::vector<Eigen::Vector2d>* list, const Range&);
  /// `physics`, `workspace` and `sensor` merge key by key; `robots` and `obstacles` replace.
  void Visit(std::string_view key, WorldConfig* world);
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
    if (std::optional<YamlNode> node = node_.Find(key)) ReadStruct(*node, part);
  }
  void Rule(std::string_view, bool, std::string_view, double) {}
  /// Accepted with exactly `value`; any other value is an error at the key (it has no effect).
  void Retired(std::string_view key, double value, std::string_view why);

  /// Checks the keys of the map `node` against T's schema, then reads them onto `*out`.
  template <class T>
  static void ReadStruct(const YamlNode& node, T* out) {
    KeysArchive keys;
    out->Serialize(&keys);
    node.CheckKeys(keys.keys());
    YamlReadArchive reader(node);
    out->Serialize(&reader);
  }

 private:
  YamlNode node_;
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
  void Visit(std::string_view key, WorldConfig* world) {
    Key(key);
    EmitWorld(out_, *world);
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
  void Rule(std::string_view, bool, std::string_view, double) {}
  void Retired(std::string_view, double, std::string_view) {}

  /// Emits `*value` as a map.
  template <class T>
  static void EmitStruct(YAML::Emitter* out, T* value) {
    *out << YAML::BeginMap;
    YamlEmitArchive archive(out);
    value->Serialize(&archive);
    *out << YAML::EndMap;
  }

 private:
  void Key(std::string_view key) { out_ << YAML::Key << std::string(key) << YAML::Value; }
  void EmitVector(const Eigen::Vector2d& v);
  YAML::Emitter& out_;
};

}  // namespace rlnav::internal
