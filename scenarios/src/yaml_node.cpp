#include "rlnav/scenarios/yaml_node.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"

namespace rlnav {
namespace internal {

struct YamlDocumentData {
  std::string file;
  YAML::Node root;
  /// Location of every node, by key path, recorded once at parse time so that validators that
  /// only know a field path ("robots[1].mass") can be reported at the right line.
  std::map<std::string, SourceLocation, std::less<>> locations;
};

struct YamlNodeData {
  std::shared_ptr<const YamlDocumentData> doc;
  YAML::Node node;
  std::string path;
  SourceLocation location;
};

}  // namespace internal

namespace {

using internal::YamlDocumentData;
using internal::YamlNodeData;

constexpr std::string_view kPlainTag = "?";
constexpr std::string_view kQuotedTag = "!";

SourceLocation ToLocation(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

// Reads the events of a YAML stream from yaml-cpp's parser, before any node is built: the start of
// each document (the mark of its first token and of its root node, what YAML::Node::Mark() of that
// document's root is), and the limits on what a document would expand to. Nodes are counted as
// they come, an alias as the nodes of the anchor it repeats (kMaxYamlNodes), and every node's
// nesting is checked before yaml-cpp's recursive parser goes into it (kMaxYamlDepth): an alias
// bomb or a deep nesting is an InputError at the node that passes the limit, before it has cost
// memory.
class StreamScan : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start;
    YAML::Mark root = YAML::Mark::null_mark();
  };

  StreamScan(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  const std::vector<Document>& documents() const { return documents_; }

  void OnDocumentStart(const YAML::Mark& mark) override {
    documents_.push_back({mark});
    // Anchors and the node count are per document (yaml-cpp numbers anchors from 1 in each).
    nodes_ = 0;
    anchors_.clear();
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    Node(mark, 0);
    if (anchor >= anchors_.size() || anchors_[anchor] < 0) {
      throw InputError(ToLocation(file_, mark), "",
                       AliasAt(mark) + " is inside the node its anchor names (a recursive alias)");
    }
    Count(mark, anchors_[anchor], [&] {
      return AliasAt(mark) + " expands the document to more than " + std::to_string(kMaxYamlNodes) +
             " nodes, the most a YAML document may have";
    });
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Collection {
    YAML::anchor_t anchor;
    long nodes_before;  // nodes_ before the collection
  };

  // Records the root of the document, makes room for the node's anchor and checks its nesting.
  void Node(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (!documents_.empty() && documents_.back().root.is_null()) documents_.back().root = mark;
    if (anchor != 0 && anchors_.size() <= anchor) anchors_.resize(anchor + 1, kOpen);
    if (open_.size() > static_cast<std::size_t>(kMaxYamlDepth)) {
      throw InputError(
          ToLocation(file_, mark), "",
          "expected nesting at most " + std::to_string(kMaxYamlDepth) + " levels deep");
    }
  }
  template <class Message>
  void Count(const YAML::Mark& mark, long nodes, const Message& message) {
    nodes_ += nodes;  // both at most kMaxYamlNodes: no overflow
    if (nodes_ > kMaxYamlNodes) throw InputError(ToLocation(file_, mark), "", message());
  }
  void Count(const YAML::Mark& mark) {
    Count(mark, 1, [] {
      return "expected at most " + std::to_string(kMaxYamlNodes) +
             " nodes in a YAML document, got more";
    });
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Node(mark, anchor);
    Count(mark);
    if (anchor != 0) anchors_[anchor] = 1;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Node(mark, anchor);
    open_.push_back({anchor, nodes_});
    Count(mark);
  }
  void Close() {
    const Collection c = open_.back();
    open_.pop_back();
    if (c.anchor != 0) anchors_[c.anchor] = nodes_ - c.nodes_before;
  }
  // "the alias *name" at `mark`, its name from the text (yaml-cpp's events carry its number).
  std::string AliasAt(const YAML::Mark& mark) const {
    constexpr std::size_t kShown = 60;
    const std::size_t pos = static_cast<std::size_t>(mark.pos);
    if (pos >= text_.size() || text_[pos] != '*') return "an alias";
    const std::size_t end = std::min(text_.find_first_of(" \t\r\n,[]{}", pos), text_.size());
    if (end - pos > kShown) return "the alias " + std::string(text_.substr(pos, kShown)) + "...";
    return "the alias " + std::string(text_.substr(pos, end - pos));
  }

  static constexpr long kOpen = -1;  // an anchor whose node has not ended yet

  std::string_view text_;
  const std::string& file_;
  std::vector<Document> documents_;
  long nodes_ = 0;
  // By yaml-cpp's anchor number: the nodes of the anchored node, aliases expanded, or kOpen.
  std::vector<long> anchors_;
  std::vector<Collection> open_;
};

// The documents of `text`, each as its start and root marks, read by yaml-cpp's parser one
// document at a time, within the limits StreamScan checks. yaml-cpp 0.7's own loop
// (YAML::LoadAll) does not return on a stream in which a token that cannot start a node follows a
// document (a `,`, `]`, `}` or `?` left at the top level, e.g. a line starting with ", 2, 0]"
// below a block mapping): the parser then reports an empty document without consuming the token,
// again and again, with memory growing (fuzz/regressions/). Here a document that starts where the
// one before it started is that case, and an InputError at the token.
std::vector<StreamScan::Document> ReadDocumentMarks(std::string_view text,
                                                    const std::string& file) {
  std::istringstream stream{std::string(text)};
  YAML::Parser parser(stream);
  StreamScan scan(text, file);
  while (parser.HandleNextDocument(scan)) {
    const std::vector<StreamScan::Document>& documents = scan.documents();
    const std::size_t n = documents.size();
    if (n >= 2 && documents[n - 1].start.pos == documents[n - 2].start.pos) {
      const YAML::Mark& at = documents[n - 1].start;
      const std::size_t pos = static_cast<std::size_t>(at.pos);
      const std::string token = pos < text.size() ? QuoteExcerpt(text.substr(pos, 1))
                                                  : std::string("the end of the file");
      throw InputError(
          ToLocation(file, at), "",
          "YAML syntax error: expected a node or the end of the document, got " + token);
    }
  }
  return scan.documents();
}

std::string JoinKey(const std::string& path, std::string_view key) {
  if (path.empty()) return std::string(key);
  std::string out = path;
  out += '.';
  out += key;
  return out;
}

std::string JoinIndex(const std::string& path, std::size_t index) {
  return path + "[" + std::to_string(index) + "]";
}

std::string JoinRelative(const std::string& path, std::string_view relative) {
  if (relative.empty()) return path;
  if (path.empty() || relative.front() == '[') return path + std::string(relative);
  return path + "." + std::string(relative);
}

// Where a map value is reported: a scalar at its value, anything else (a null, whose mark yaml-cpp
// puts on the next token, or a block collection, whose mark is its first item) at its key.
SourceLocation ValueLocation(const std::string& file, const YAML::Node& key,
                             const YAML::Node& value) {
  if (value.IsScalar() && !value.Mark().is_null()) return ToLocation(file, value.Mark());
  return ToLocation(file, key.Mark());
}

// The start of a key path too long to show whole.
std::string Shorten(const std::string& path) {
  constexpr std::size_t kShown = 60;
  return path.size() <= kShown ? path : path.substr(0, kShown) + "...";
}

// YAML is Unicode text, and every string read from it (a scenario's name and description, robot
// names, paths) ends up in records, metrics.json, metrics.md and file names; yaml-cpp passes bytes
// that are not UTF-8 through. `what` is "text" or "a key in UTF-8 text".
void RequireUtf8(const std::string& text, const SourceLocation& location, const std::string& path,
                 const char* what) {
  if (const std::size_t bad = FindInvalidUtf8(text); bad != std::string::npos) {
    throw InputError(location, Shorten(path),
                     std::string("expected ") + what + ", got " + QuoteExcerpt(text) + " (byte " +
                         std::to_string(bad + 1) + " is not UTF-8)");
  }
}

// Records the location of every node and enforces the structural rules yaml-cpp does not: unique
// scalar keys, and UTF-8 text in every scalar. Aliases are walked into as often as they occur;
// StreamScan has bounded that to kMaxYamlNodes nodes, and the nesting they expand to is checked
// here.
void Walk(const YAML::Node& node, const std::string& path, const SourceLocation& location,
          int depth, YamlDocumentData* doc) {
  if (depth > kMaxYamlDepth) {
    throw InputError(location, Shorten(path),
                     "expected nesting at most " + std::to_string(kMaxYamlDepth) + " levels deep");
  }
  if (path.size() > kMaxYamlKeyPathLength) {
    throw InputError(location, Shorten(path),
                     "expected a key path of at most " + std::to_string(kMaxYamlKeyPathLength) +
                         " characters, got " + std::to_string(path.size()));
  }
  doc->locations.emplace(path, location);
  if (node.IsMap()) {
    std::map<std::string, int> seen;  // key -> line
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;  // a copy: `it->` returns a temporary proxy
      const SourceLocation key_location = ToLocation(doc->file, key.Mark());
      if (!key.IsScalar()) {
        throw InputError(key_location, path, "expected a scalar key, got a complex key");
      }
      RequireUtf8(key.Scalar(), key_location, path, "a key in UTF-8 text");
      const std::string child = JoinKey(path, key.Scalar());
      const auto [first, inserted] = seen.emplace(key.Scalar(), key_location.line);
      if (!inserted) {
        throw InputError(key_location, child,
                         "duplicate key (first on line " + std::to_string(first->second) + ")");
      }
      Walk(it->second, child, ValueLocation(doc->file, key, it->second), depth + 1, doc);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const SourceLocation item_location =
          item.Mark().is_null() ? location : ToLocation(doc->file, item.Mark());
      Walk(item, JoinIndex(path, i), item_location, depth + 1, doc);
    }
  } else if (node.IsScalar()) {
    RequireUtf8(node.Scalar(), location, path, "UTF-8 text");
  }
}

bool IsDigit(char c) {
  return c >= '0' && c <= '9';
}

enum class NumberStatus { kOk, kNotANumber, kOutOfRange };

// YAML 1.2 core-schema float: [-+]? ( . [0-9]+ | [0-9]+ ( . [0-9]* )? ) ( [eE] [-+]? [0-9]+ )?,
// or .inf / .nan in their three spellings.
NumberStatus ParseYamlNumber(std::string_view text, double* out) {
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body.front() == '-' || body.front() == '+')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    const double inf = std::numeric_limits<double>::infinity();
    *out = negative ? -inf : inf;
    return NumberStatus::kOk;
  }
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    *out = std::numeric_limits<double>::quiet_NaN();
    return NumberStatus::kOk;
  }
  // Check the grammar first: from_chars alone would also accept "inf", "nan" and "1e".
  std::size_t i = 0;
  std::size_t digits = 0;
  while (i < body.size() && IsDigit(body[i]))
    ++i, ++digits;
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (i < body.size() && IsDigit(body[i]))
      ++i, ++digits;
  }
  if (digits == 0) return NumberStatus::kNotANumber;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    if (i < body.size() && (body[i] == '-' || body[i] == '+')) ++i;
    std::size_t exponent_digits = 0;
    while (i < body.size() && IsDigit(body[i]))
      ++i, ++exponent_digits;
    if (exponent_digits == 0) return NumberStatus::kNotANumber;
  }
  if (i != body.size()) return NumberStatus::kNotANumber;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || end != body.data() + body.size()) return NumberStatus::kNotANumber;
  *out = negative ? -value : value;
  return NumberStatus::kOk;
}

// YAML 1.2 core-schema decimal integer [-+]?[0-9]+ that fits a long long.
std::optional<long long> ParseYamlInteger(std::string_view text) {
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body.front() == '-' || body.front() == '+')) {
    negative = body.front() == '-';
    body.remove_prefix(1);
  }
  if (body.empty()) return std::nullopt;
  for (char c : body) {
    if (!IsDigit(c)) return std::nullopt;
  }
  // Parse with the sign so that the most negative value fits.
  std::string signed_text = (negative ? "-" : "") + std::string(body);
  long long value = 0;
  const auto [end, ec] =
      std::from_chars(signed_text.data(), signed_text.data() + signed_text.size(), value);
  if (ec != std::errc() || end != signed_text.data() + signed_text.size()) return std::nullopt;
  return value;
}

bool HasNumberTag(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == kPlainTag || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

}  // namespace

// --- YamlNode ---

YamlNode::YamlNode(std::shared_ptr<const internal::YamlNodeData> data) : data_(std::move(data)) {}

YamlNode::Kind YamlNode::kind() const {
  switch (data_->node.Type()) {
    case YAML::NodeType::Scalar:
      return Kind::kScalar;
    case YAML::NodeType::Sequence:
      return Kind::kList;
    case YAML::NodeType::Map:
      return Kind::kMap;
    default:
      return Kind::kNull;
  }
}

const std::string& YamlNode::path() const {
  return data_->path;
}

const SourceLocation& YamlNode::location() const {
  return data_->location;
}

std::string YamlNode::Describe() const {
  const YAML::Node& node = data_->node;
  switch (kind()) {
    case Kind::kNull:
      return "null";
    case Kind::kScalar:
      if (node.Tag() == kQuotedTag) return "a quoted string " + QuoteExcerpt(node.Scalar());
      if (node.Tag() != kPlainTag) return QuoteExcerpt(node.Scalar()) + " tagged " + node.Tag();
      return QuoteExcerpt(node.Scalar());
    case Kind::kList:
      return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
    case Kind::kMap:
      return "a map";
  }
  return "?";
}

void YamlNode::Fail(const std::string& detail) const {
  throw InputError(data_->location, data_->path, detail);
}

void YamlNode::FailExpected(const std::string& expected) const {
  Fail("expected " + expected + ", got " + Describe());
}

void YamlNode::FailAt(std::string_view relative_path, const std::string& detail) const {
  const std::string full = JoinRelative(data_->path, relative_path);
  // The deepest recorded node on the path: a field the file leaves at its default is reported
  // where its enclosing map is.
  const auto& locations = data_->doc->locations;
  std::string probe = full;
  while (probe.size() > data_->path.size()) {
    if (auto it = locations.find(probe); it != locations.end()) {
      throw InputError(it->second, full, detail);
    }
    const std::size_t cut = probe.find_last_of(".[");
    if (cut == std::string::npos) break;
    probe.resize(cut);
  }
  throw InputError(data_->location, full, detail);
}

void YamlNode::RethrowAt(const std::invalid_argument& error) const {
  if (const auto* input = dynamic_cast<const InputError*>(&error)) throw *input;
  const std::string_view message = error.what();
  const std::size_t colon = message.find(": ");
  const std::string_view field = message.substr(0, colon);
  const bool is_path = colon != std::string_view::npos && !field.empty() &&
                       field.find_first_of(" \t'\"") == std::string_view::npos;
  if (!is_path) Fail(std::string(message));
  FailAt(field, std::string(message.substr(colon + 2)));
}

std::vector<std::string> YamlNode::Keys() const {
  if (!IsMap()) FailExpected("a map");
  std::vector<std::string> keys;
  for (auto it = data_->node.begin(); it != data_->node.end(); ++it) {
    keys.push_back(it->first.Scalar());
  }
  return keys;
}

bool YamlNode::Has(std::string_view key) const {
  return Find(key).has_value();
}

std::optional<YamlNode> YamlNode::Find(std::string_view key) const {
  if (!IsMap()) FailExpected("a map");
  for (auto it = data_->node.begin(); it != data_->node.end(); ++it) {
    if (it->first.Scalar() != key) continue;
    auto child = std::make_shared<YamlNodeData>();
    child->doc = data_->doc;
    child->node = it->second;
    child->path = JoinKey(data_->path, key);
    child->location = data_->doc->locations.at(child->path);
    return YamlNode(std::move(child));
  }
  return std::nullopt;
}

YamlNode YamlNode::Require(std::string_view key) const {
  std::optional<YamlNode> value = Find(key);
  if (!value) throw InputError(data_->location, JoinKey(data_->path, key), "missing required key");
  return *value;
}

void YamlNode::CheckKeys(std::span<const std::string_view> allowed) const {
  if (!IsMap()) FailExpected("a map");
  for (auto it = data_->node.begin(); it != data_->node.end(); ++it) {
    const std::string& key = it->first.Scalar();
    bool known = false;
    for (std::string_view a : allowed)
      known = known || a == key;
    if (known) continue;
    std::string expected;
    for (std::string_view a : allowed) {
      if (!expected.empty()) expected += ", ";
      expected += a;
    }
    FailKey(key, "unknown key (expected one of: " + expected + ")");
  }
}

void YamlNode::FailKey(std::string_view key, const std::string& detail) const {
  if (!IsMap()) FailExpected("a map");
  for (auto it = data_->node.begin(); it != data_->node.end(); ++it) {
    if (it->first.Scalar() == key) {
      throw InputError(ToLocation(data_->doc->file, it->first.Mark()), JoinKey(data_->path, key),
                       detail);
    }
  }
  throw InputError(data_->location, JoinKey(data_->path, key), detail);
}

std::size_t YamlNode::size() const {
  if (!IsList()) FailExpected("a list");
  return data_->node.size();
}

YamlNode YamlNode::At(std::size_t index) const {
  const std::size_t n = size();
  if (index >= n) {
    Fail("item " + std::to_string(index) + " requested from a list of " + std::to_string(n));
  }
  auto child = std::make_shared<YamlNodeData>();
  child->doc = data_->doc;
  child->node = data_->node[index];
  child->path = JoinIndex(data_->path, index);
  child->location = data_->doc->locations.at(child->path);
  return YamlNode(std::move(child));
}

void YamlNode::ForEachListItem(
    const std::function<void(const YamlNode& item, std::size_t index)>& fn) const {
  const std::size_t n = size();
  for (std::size_t i = 0; i < n; ++i)
    fn(At(i), i);
}

template <>
double YamlNode::As<double>() const {
  const YAML::Node& node = data_->node;
  if (!IsScalar() || !HasNumberTag(node)) FailExpected("a number");
  double value = 0.0;
  switch (ParseYamlNumber(node.Scalar(), &value)) {
    case NumberStatus::kOk:
      return value;
    case NumberStatus::kOutOfRange:
      FailExpected("a number within the range of a double");
    case NumberStatus::kNotANumber:
      break;
  }
  FailExpected("a number");
}

template <>
long YamlNode::As<long>() const {
  const YAML::Node& node = data_->node;
  if (!IsScalar() || !HasNumberTag(node)) FailExpected("an integer");
  const std::optional<long long> value = ParseYamlInteger(node.Scalar());
  if (!value || *value < std::numeric_limits<long>::min() ||
      *value > std::numeric_limits<long>::max()) {
    FailExpected("an integer");
  }
  return static_cast<long>(*value);
}

template <>
int YamlNode::As<int>() const {
  const YAML::Node& node = data_->node;
  if (!IsScalar() || !HasNumberTag(node)) FailExpected("an integer");
  const std::optional<long long> value = ParseYamlInteger(node.Scalar());
  if (!value) FailExpected("an integer");
  if (*value < std::numeric_limits<int>::min() || *value > std::numeric_limits<int>::max()) {
    FailExpected("an integer within the range of int");
  }
  return static_cast<int>(*value);
}

template <>
bool YamlNode::As<bool>() const {
  const YAML::Node& node = data_->node;
  if (IsScalar() && (node.Tag() == kPlainTag || node.Tag() == "tag:yaml.org,2002:bool")) {
    const std::string& s = node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  FailExpected("true or false");
}

template <>
std::string YamlNode::As<std::string>() const {
  if (!IsScalar()) FailExpected("a string");
  return data_->node.Scalar();
}

void YamlNode::AsNumbers(std::span<double> out, std::string_view what) const {
  std::string expected =
      "a list of " + std::to_string(out.size()) + (out.size() == 1 ? " number" : " numbers");
  if (!what.empty()) expected += " " + std::string(what);
  if (!IsList() || data_->node.size() != out.size()) FailExpected(expected);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = At(i).As<double>();
}

template <>
Eigen::Vector2d YamlNode::As<Eigen::Vector2d>() const {
  const auto xy = AsNumbers<2>();
  return {xy[0], xy[1]};
}

template <>
std::vector<double> YamlNode::As<std::vector<double>>() const {
  std::vector<double> out(size());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = At(i).As<double>();
  return out;
}

std::size_t YamlNode::AsChoice(std::span<const std::string_view> choices) const {
  std::string expected = "one of: ";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) expected += ", ";
    expected += choices[i];
  }
  if (IsScalar()) {
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (data_->node.Scalar() == choices[i]) return i;
    }
  }
  FailExpected(expected);
}

// --- YamlDocument ---

YamlDocument::YamlDocument(std::shared_ptr<const internal::YamlDocumentData> data)
    : data_(std::move(data)) {}

YamlDocument YamlDocument::Parse(std::string_view text, std::string file) {
  auto doc = std::make_shared<YamlDocumentData>();
  doc->file = std::move(file);
  if (text.size() > kMaxYamlBytes) {
    throw InputError({doc->file}, "",
                     std::to_string(text.size()) + " bytes, more than the " +
                         FormatByteCount(kMaxYamlBytes) + " a YAML document may have");
  }
  // The stream is checked first (ReadDocumentMarks: the limits, and yaml-cpp's YAML::LoadAll can
  // loop forever), then its one document is built by YAML::Load, which reads only the first.
  try {
    const std::vector<StreamScan::Document> documents = ReadDocumentMarks(text, doc->file);
    if (documents.size() > 1) {
      throw InputError(ToLocation(doc->file, documents[1].root), "",
                       "expected one YAML document, got " + std::to_string(documents.size()));
    }
    if (!documents.empty()) doc->root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError(ToLocation(doc->file, e.mark), "", "YAML syntax error: " + e.msg);
  }
  SourceLocation root_location = ToLocation(doc->file, doc->root.Mark());
  if (root_location.line == 0) root_location = {doc->file, 1, 1};
  Walk(doc->root, "", root_location, 0, doc.get());
  return YamlDocument(std::move(doc));
}

YamlDocument YamlDocument::Load(const std::filesystem::path& path) {
  return Parse(ReadTextFile(path, kYamlFileSizeLimit), path.string());
}

YamlNode YamlDocument::root() const {
  auto node = std::make_shared<YamlNodeData>();
  node->doc = data_;
  node->node = data_->root;
  node->path = "";
  node->location = data_->locations.at("");
  return YamlNode(std::move(node));
}

const std::string& YamlDocument::file() const {
  return data_->file;
}

}  // namespace rlnav
