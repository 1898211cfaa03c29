// The key tables of docs/scenarios.md are the schemas' (the Serialize of each section's struct):
// every key, in schema order, with the range its archive checks and, for the sections outside
// `config`, the default its struct holds. A key added to a schema and not to the docs, or a range
// changed in one place only, fails here.
#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/encoder/collision_dataset.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {
namespace {

struct Row {
  std::string key;
  std::string range;
  std::string value;  ///< the default, as the docs write it
};

std::string Code(const std::string& text) {
  return "`" + text + "`";
}

std::string Number(double v) {
  return FormatShortestDouble(v);
}

// One row per key of a struct, in schema order: nested maps flattened ("reward.success",
// "exploration.sigma"), the leader and follower parts of follower/formation as one `map` row (they
// have their own tables), retired keys left out; ranges as Range::Doc writes them, then the rules
// on the key; defaults as the docs write them.
class DocArchive {
 public:
  explicit DocArchive(std::string prefix = {}) : prefix_(std::move(prefix)) {}
  void Visit(std::string_view key, double* v, const Range& r) {
    Add(key, r.Doc(), Code(Number(*v)));
  }
  void Visit(std::string_view key, int* v, const IntRange& r) {
    Add(key, r.Doc(), Code(std::to_string(*v)));
  }
  void Visit(std::string_view key, long* v, const IntRange& r) {
    Add(key, r.Doc(), Code(std::to_string(*v)));
  }
  void Visit(std::string_view key, bool* v) { Add(key, "–", Code(*v ? "true" : "false")); }
  void Visit(std::string_view key, Eigen::Vector2d* v, const Range& r) {
    Add(key, r.Doc(), Code("[" + Number(v->x()) + ", " + Number(v->y()) + "]"));
  }
  void Visit(std::string_view key, std::vector<Eigen::Vector2d>* v, const Range& r) {
    Add(key, r.Doc(), v->empty() ? Code("[]") : "");
  }
  void Visit(std::string_view key, std::uint64_t* v) {
    Add(key, "integer ≥ 0", Code(std::to_string(*v)));
  }
  void Visit(std::string_view key, std::optional<double>* v, const Range& r) {
    Add(key, r.Doc(), v->has_value() ? Code(Number(**v)) : "not set");
  }
  void Visit(std::string_view key, std::optional<int>* v, const IntRange& r) {
    Add(key, r.Doc(), v->has_value() ? Code(std::to_string(**v)) : "not set");
  }
  void Visit(std::string_view key, std::vector<int>* v, const IntRange& r) {
    std::string list;
    for (int i : *v)
      list += (list.empty() ? "" : ", ") + std::to_string(i);
    Add(key, "each " + r.Doc(), Code("[" + list + "]"));
  }
  void Visit(std::string_view key, std::vector<std::uint64_t>* v) {
    Add(key, "each integer ≥ 0", v->empty() ? Code("[]") : "");
  }
  void Visit(std::string_view key, std::vector<Pose2>* v) {
    Add(key, "CheckStartPose", v->empty() ? Code("[]") : "");
  }
  void VisitModel(std::string_view key, std::filesystem::path* v) {
    Add(key, "a model file", v->empty() ? "none" : Code(v->filename().string()));
  }
  void VisitName(std::string_view key, std::string* v) {
    Add(key, "non-empty UTF-8 text", Code("\"" + *v + "\""));
  }
  void Visit(std::string_view key, Pose2*, const Range& r) {
    Add(key, "x, y: " + r.Doc() + "; theta finite", "");
  }
  template <class T>
  void VisitList(std::string_view key, std::vector<T>*, const ListLimits& limits) {
    Add(key, std::to_string(limits.min) + " … " + std::to_string(limits.max) + " items", "");
  }
  void VisitBody(std::string_view key, RobotBody*, std::string*) {
    Add(key, "docs/world_yaml.md", "");
  }
  template <class E, std::size_t N>
  void VisitChoice(std::string_view key, E* v, const std::array<Choice<E>, N>& choices) {
    std::string value;
    for (const Choice<E>& c : choices) {
      if (c.value == *v) value = Code(std::string(c.name));
    }
    Add(key, "–", value);
  }
  template <std::size_t N>
  void VisitChoice(std::string_view key, std::string* v, const std::array<std::string_view, N>&) {
    Add(key, "–", Code(*v));
  }
  template <class T>
  void VisitPart(std::string_view key, T* part) {
    if constexpr (std::is_same_v<T, WorldConfig>) {
      Add(key, "docs/world_yaml.md; at most " + std::to_string(kMaxWorldObstacles) + " obstacles",
          "");
    } else if constexpr (std::is_same_v<T, FollowerLeader> || std::is_same_v<T, FollowerPart> ||
                         std::is_same_v<T, agents::SacConfig> ||
                         std::is_same_v<T, agents::Td3Config> ||
                         std::is_same_v<T, agents::DdpgConfig>) {
      Add(key, "its table", "");
    } else {
      DocArchive nested(prefix_ + std::string(key) + ".");
      part->Serialize(&nested);
      rows_.insert(rows_.end(), nested.rows_.begin(), nested.rows_.end());
    }
  }
  template <class T>
  void VisitOptionalPart(std::string_view key, std::optional<T>*) {
    Add(key, "its table; absent: none", "");
  }
  template <class Got>
  void Rule(std::string_view key, bool, std::string_view expected, const Got&) {
    for (Row& row : rows_) {
      if (row.key == prefix_ + std::string(key) ||
          row.key + ".robots" == prefix_ + std::string(key)) {
        row.range += "; " + std::string(expected);
      }
    }
  }
  void Retired(std::string_view, double, std::string_view) {}
  bool Applies(std::string_view, bool, std::string_view) { return true; }
  void Require(std::string_view key, bool required) {
    if (!required) return;
    for (Row& row : rows_) {
      if (row.key == prefix_ + std::string(key)) row.value = "required";
    }
    required_.push_back(prefix_ + std::string(key));
  }
  bool WrittenIf(std::string_view, bool) { return true; }

  std::vector<Row> rows_;

 private:
  void Add(std::string_view key, std::string range, std::string value) {
    const std::string full = prefix_ + std::string(key);
    if (std::find(required_.begin(), required_.end(), full) != required_.end()) value = "required";
    rows_.push_back(Row{full, std::move(range), std::move(value)});
  }
  std::string prefix_;
  std::vector<std::string> required_;
};

template <class T, class... Args>
std::vector<Row> SchemaRows(T value, Args... args) {
  DocArchive archive;
  value.Serialize(&archive, args...);
  return archive.rows_;
}

// The rows of the first table after the `###` heading that contains `heading`: the key, range and
// default columns ("(no ... column)" where the table has none).
std::vector<Row> DocRows(const std::string& doc, const std::string& heading) {
  std::istringstream in(doc);
  std::string line;
  while (std::getline(in, line) &&
         !(line.rfind("### ", 0) == 0 && line.find(heading) != std::string::npos)) {
  }
  if (!in) return {{"(no heading)", heading, ""}};
  std::vector<std::string> columns;
  std::vector<Row> rows;
  const auto cells = [](const std::string& row) {
    std::vector<std::string> out;
    std::string cell;
    for (std::size_t i = 1; i < row.size(); ++i) {
      if (row[i] == '|' && row[i - 1] != '\\') {
        const std::size_t b = cell.find_first_not_of(' ');
        const std::size_t e = cell.find_last_not_of(' ');
        out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
        cell.clear();
      } else {
        cell += row[i];
      }
    }
    return out;
  };
  const auto column = [&](const std::vector<std::string>& row, const char* name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) return "(no " + std::string(name) + " column)";
    return row.at(static_cast<std::size_t>(it - columns.begin()));
  };
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (!columns.empty()) break;
      continue;
    }
    if (columns.empty()) {
      columns = cells(line);
      continue;
    }
    if (line.rfind("|---", 0) == 0) continue;
    const std::vector<std::string> row = cells(line);
    std::string key = row.at(0);
    key.erase(std::remove(key.begin(), key.end(), '`'), key.end());
    rows.push_back(Row{key, column(row, "range"), column(row, "default")});
  }
  return rows;
}

std::string Table(const std::vector<Row>& rows, bool with_defaults) {
  std::string text;
  for (const Row& row : rows) {
    text += "| `" + row.key + "` | " + row.range;
    if (with_defaults) text += " | " + row.value;
    text += " |\n";
  }
  return text;
}

std::string Docs(const char* name = "scenarios.md") {
  return ReadTextFile(std::filesystem::path(RLNAV_SOURCE_DIR) / "docs" / name);
}

TEST(ScenarioDocsTest, TheConfigTablesListExactlyTheSchemaKeysAndRanges) {
  const std::string doc = Docs();
  const std::vector<std::pair<std::string, std::vector<Row>>> tables = {
      {"(`NavigationConfig`", SchemaRows(NavigationConfig{})},
      {"(`LeaderConfig`", SchemaRows(LeaderConfig{})},
      {"(`FollowerConfig`", SchemaRows(FollowerConfig{})},
      {"(`FollowerLeader`", SchemaRows(FollowerLeader{})},
      {"(`FollowerPart`", SchemaRows(FollowerPart{})},
      {"(`FormationConfig`", SchemaRows(FormationConfig{})}};
  for (const auto& [heading, schema] : tables) {
    SCOPED_TRACE(heading);
    EXPECT_EQ(Table(DocRows(doc, heading), false), Table(schema, false));
  }
}

// The shield as a file's `follower_shield` map reads: on unless it says `enabled: false`.
FollowerShieldSpec OnShield() {
  FollowerShieldSpec shield;
  shield.enabled = true;
  return shield;
}

// The other sections' tables hold the defaults too (their structs' defaults; the env configs'
// defaults are partly prose, "the Table 4.7 obstacles").
TEST(ScenarioDocsTest, TheSectionTablesListExactlyTheSchemaKeysRangesAndDefaults) {
  const std::string doc = Docs();
  const std::vector<std::pair<std::string, std::vector<Row>>> tables = {
      {"`encoder`", SchemaRows(EncoderSpec{})},
      {"`leader_policy`", SchemaRows(LeaderPolicySpec{})},
      {"`follower_shield`", SchemaRows(OnShield())},
      {"`agent` (", SchemaRows(AgentSpec{})},
      {"`agent.sac`", SchemaRows(agents::SacConfig{})},
      {"`agent.td3`", SchemaRows(agents::Td3Config{})},
      {"`agent.ddpg`", SchemaRows(agents::DdpgConfig{})},
      // Each with the env kind every key applies to.
      {"`training`", SchemaRows(TrainingSpec{}, EnvKind::kFormation)},
      {"`evaluation`", SchemaRows(EvaluationSpec{}, EnvKind::kNavigation)}};
  for (const auto& [heading, schema] : tables) {
    SCOPED_TRACE(heading);
    EXPECT_EQ(Table(DocRows(doc, heading), true), Table(schema, true));
  }
}

// docs/world_yaml.md's tables are WorldConfig's parts' schemas (keys and ranges; the defaults there
// are prose).
TEST(ScenarioDocsTest, TheWorldTablesListExactlyTheSchemaKeysAndRanges) {
  const std::string doc = Docs("world_yaml.md");
  const std::vector<std::pair<std::string, std::vector<Row>>> tables = {
      {"`physics`", SchemaRows(PhysicsConfig{})}, {"`workspace`", SchemaRows(WorkspaceConfig{})},
      {"`sensor`", SchemaRows(SensorConfig{})},   {"`robots`", SchemaRows(RobotConfig{})},
      {"`lidar`", SchemaRows(LidarConfig{})},     {"`obstacles`", SchemaRows(ObstacleConfig{})}};
  for (const auto& [heading, schema] : tables) {
    SCOPED_TRACE(heading);
    EXPECT_EQ(Table(DocRows(doc, heading), false), Table(schema, false));
  }
  // The list limits the headings state.
  WorldConfig world;
  const std::vector<Row> lists = SchemaRows(world);
  EXPECT_EQ(Table(lists, false),
            "| `physics.control_dt` | 0.0001 ≤ value ≤ 1 |\n"
            "| `physics.substeps` | 1 … 1,000 |\n"
            "| `physics.obstacle_substep_sync` | – |\n"
            "| `workspace.half_extent` | 0 < value ≤ 1,000,000 |\n"
            "| `sensor.max_rows` | 1 … 100 |\n"
            "| `sensor.pad_distance` | -10,000,000 ≤ value ≤ 10,000,000 |\n"
            "| `sensor.range` | > 0 |\n"
            "| `sensor.robots_as_obstacles` | – |\n"
            "| `robots` | 1 … 17 items |\n"
            "| `obstacles` | 0 … 100 items |\n");
  EXPECT_NE(doc.find("### `robots` — a list of 1 to 17 robots"), std::string::npos);
  EXPECT_NE(doc.find("### `obstacles` — a list of up to 100 obstacles"), std::string::npos);
}

// An encoder dataset file's `dataset:` table is CollisionDatasetConfig's schema.
TEST(ScenarioDocsTest, TheEncoderDatasetTableListsExactlyTheSchemaKeysAndRanges) {
  EXPECT_EQ(Table(DocRows(Docs(), "`dataset` — the collision dataset"), false),
            Table(SchemaRows(CollisionDatasetConfig{}), false));
}

}  // namespace
}  // namespace rlnav
