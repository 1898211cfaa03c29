// A strict, location-aware reader over a parsed YAML document, on which the scenario bindings
// (world, env, agent, training, evaluation) are written. Every read names its key path, and every
// error is an InputError "file:line:column: key.path: expected ..., got ...". yaml-cpp stays in
// src/: nodes here are opaque handles.
//
// A binding reads one struct from one map, e.g.
//
//   void Read(const YamlNode& node, PhysicsConfig* out) {
//     node.CheckKeys({"control_dt", "substeps"});  // unknown keys are errors
//     node.Get("control_dt", &out->control_dt);   // present keys override the struct default
//     node.Get("substeps", &out->substeps);
//   }
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"

namespace rlnav {

// Limits on every YAML input — a scenario and each file of its `base:` chain, WORLD.yaml, an
// encoder dataset file, and text given to YamlDocument::Parse — so that a small file cannot take
// the machine's memory or stack. Passing one is an InputError naming the file (and the line and
// column where the limit is passed) and the limit (docs/scenarios.md, "Limits").

/// The most bytes of YAML text: 1 MiB. The shipped scenarios have less than 5 kB; the largest
/// valid one (10,000 evaluation starts) about 0.3 MB. yaml-cpp's scanner holds the tokens of a
/// flow collection (~100 bytes each, up to two a byte) before it reports its first node, so this
/// bounds that memory too.
inline constexpr std::size_t kMaxYamlBytes = std::size_t{1} << 20;
/// The limit ReadTextFile applies to YAML files: kMaxYamlBytes, "a YAML file".
inline constexpr FileSizeLimit kYamlFileSizeLimit{kMaxYamlBytes, "a YAML file"};
/// The most nodes (scalars, nulls, lists and maps, keys included) of a document, an alias counted
/// as all the nodes of the anchor it repeats: 100,000. Counted while yaml-cpp parses, before the
/// document is built or walked, so that an alias bomb (419 bytes: anchors nested 7 deep with ten
/// aliases each, 10^7 nodes once expanded) is refused at the alias that passes the limit. The
/// largest valid scenario has ~50,000.
inline constexpr long kMaxYamlNodes = 100000;
/// The most levels of nesting of lists and maps, aliases expanded: 64 (a scenario needs 6). Also
/// checked while parsing, so that yaml-cpp's recursive parser never goes deeper.
inline constexpr int kMaxYamlDepth = 64;
/// The longest key path of a node ("config.world.obstacles[12].velocity[1]" has 38 characters):
/// 256. Every node's path is kept for error locations, so this bounds them to kMaxYamlNodes short
/// strings.
inline constexpr std::size_t kMaxYamlKeyPathLength = 256;

namespace internal {
struct YamlNodeData;
struct YamlDocumentData;
}  // namespace internal

/// One node of a YamlDocument, with its key path from the document root ("robots[1].pose[0]";
/// empty for the root) and its location. Cheap to copy; keeps its document alive.
///
/// Scalars are typed by YAML 1.2 core-schema rules, strictly: a number is a plain (unquoted)
/// scalar such as 1, -2.5e-3, .inf, -.inf or .nan; an integer has no fraction or exponent; a bool
/// is true or false (also True/TRUE/False/FALSE; not yes/no/on/off); a string is any scalar.
/// Null (`key:` or `key: ~`) is none of them.
class YamlNode {
 public:
  enum class Kind { kNull, kScalar, kList, kMap };

  Kind kind() const;
  bool IsNull() const { return kind() == Kind::kNull; }
  bool IsScalar() const { return kind() == Kind::kScalar; }
  bool IsList() const { return kind() == Kind::kList; }
  bool IsMap() const { return kind() == Kind::kMap; }

  /// Key path from the document root, e.g. "obstacles[2].velocity".
  const std::string& path() const;
  /// Where the node is: its value for scalars, its key for maps, lists and nulls under a key.
  const SourceLocation& location() const;
  /// What the node is, for "got ..." in messages: "'abc'", "a quoted string '1.5'", "null",
  /// "a list of 3 items", "a map".
  std::string Describe() const;

  /// Throws InputError at this node: "<location>: <path>: <detail>".
  [[noreturn]] void Fail(const std::string& detail) const;
  /// Throws InputError "<location>: <path>: expected <expected>, got <Describe()>".
  [[noreturn]] void FailExpected(const std::string& expected) const;
  /// Throws InputError at the location of `relative_path` below this node (deepest node of the
  /// document on that path; this node if none), with that path. `relative_path` is as a
  /// validator names a field, "robots[1].mass" or "half_extent[0]".
  [[noreturn]] void FailAt(std::string_view relative_path, const std::string& detail) const;
  /// Rethrows a validator's std::invalid_argument whose message is "<field path>: <detail>"
  /// (the convention of rlnav::Validate) as an InputError at that field's location below this
  /// node. Messages without that shape are reported at this node.
  [[noreturn]] void RethrowAt(const std::invalid_argument& error) const;

  // --- maps (each throws "expected a map, got ..." if the node is not a map) ---

  /// Keys in document order.
  std::vector<std::string> Keys() const;
  bool Has(std::string_view key) const;
  /// The value under `key`, or nullopt if the key is absent.
  std::optional<YamlNode> Find(std::string_view key) const;
  /// The value under `key`; throws "<path>.<key>: missing required key" at this map otherwise.
  YamlNode Require(std::string_view key) const;
  /// If `key` is present, reads it as T into `*field` and returns true; otherwise leaves `*field`
  /// (the struct default) untouched and returns false. T as for As<T>().
  template <class T>
  bool Get(std::string_view key, T* field) const {
    std::optional<YamlNode> value = Find(key);
    if (!value) return false;
    *field = value->As<T>();
    return true;
  }
  /// Throws "<path>.<key>: unknown key (expected one of: a, b, c)" at the first key of this map
  /// that is not in `allowed`.
  void CheckKeys(std::span<const std::string_view> allowed) const;
  void CheckKeys(std::initializer_list<std::string_view> allowed) const {
    CheckKeys(std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }
  /// Throws InputError "<path>.<key>: <detail>" at the location of `key` in this map.
  [[noreturn]] void FailKey(std::string_view key, const std::string& detail) const;

  // --- lists (each throws "expected a list, got ..." if the node is not a list) ---

  std::size_t size() const;
  /// Item `index` (< size()).
  YamlNode At(std::size_t index) const;
  /// Calls `fn(item, index)` for every item in order.
  void ForEachListItem(
      const std::function<void(const YamlNode& item, std::size_t index)>& fn) const;

  // --- values ---

  /// Reads the node as T: bool, int, long, double, std::string, Eigen::Vector2d (a list of 2
  /// numbers) or std::vector<double>. Throws "expected <type>, got <Describe()>" otherwise.
  template <class T>
  T As() const;
  /// Reads a list of exactly out.size() numbers into `out`; `what` names them in the message,
  /// e.g. "[x, y, theta]" gives "expected a list of 3 numbers [x, y, theta], got a map".
  void AsNumbers(std::span<double> out, std::string_view what = {}) const;
  template <std::size_t N>
  std::array<double, N> AsNumbers(std::string_view what = {}) const {
    std::array<double, N> out{};
    AsNumbers(std::span<double>(out), what);
    return out;
  }
  /// Reads a string that must be one of `choices` and returns its index; throws
  /// "expected one of: static, linear, got 'foo'" otherwise.
  std::size_t AsChoice(std::span<const std::string_view> choices) const;
  std::size_t AsChoice(std::initializer_list<std::string_view> choices) const {
    return AsChoice(std::span<const std::string_view>(choices.begin(), choices.size()));
  }

 private:
  friend class YamlDocument;
  explicit YamlNode(std::shared_ptr<const internal::YamlNodeData> data);
  std::shared_ptr<const internal::YamlNodeData> data_;
};

template <>
bool YamlNode::As<bool>() const;
template <>
int YamlNode::As<int>() const;
template <>
long YamlNode::As<long>() const;
template <>
double YamlNode::As<double>() const;
template <>
std::string YamlNode::As<std::string>() const;
template <>
Eigen::Vector2d YamlNode::As<Eigen::Vector2d>() const;
template <>
std::vector<double> YamlNode::As<std::vector<double>>() const;

/// A parsed YAML file. Parsing is strict beyond YAML itself: exactly one document, no duplicate
/// keys in a map, only scalar keys.
class YamlDocument {
 public:
  /// Parses `text`; `file` names it in messages. Throws InputError on a syntax error (at
  /// yaml-cpp's mark), on several documents, on duplicate or non-scalar keys, and past any of the
  /// limits above ("bomb.yaml:5:36: the alias *d expands the document to more than 100000 nodes,
  /// the most a YAML document may have").
  static YamlDocument Parse(std::string_view text, std::string file);
  /// Reads and parses the file at `path` (named in messages as given). Throws InputError if it
  /// cannot be read, is not a regular file or has more than kMaxYamlBytes (ReadTextFile), and as
  /// Parse.
  static YamlDocument Load(const std::filesystem::path& path);

  /// The top-level node (null for an empty file).
  YamlNode root() const;
  const std::string& file() const;

 private:
  explicit YamlDocument(std::shared_ptr<const internal::YamlDocumentData> data);
  std::shared_ptr<const internal::YamlDocumentData> data_;
};

}  // namespace rlnav
