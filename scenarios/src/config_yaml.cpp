#include "config_yaml.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

#include "rlnav/io/text.h"

namespace rlnav::internal {

std::filesystem::path ReadModel(const YamlNode& node, const std::filesystem::path& dir) {
  const std::string text = node.As<std::string>();
  if (text.empty()) node.FailExpected("the path of a model file");
  try {
    return ResolveModelPath(text, dir);
  } catch (const std::invalid_argument& e) {
    node.Fail(e.what());
  }
}

std::uint64_t ReadSeed(const YamlNode& node) {
  const long value = node.As<long>();
  if (value < 0) node.FailExpected("an integer >= 0");
  return static_cast<std::uint64_t>(value);
}

void YamlReadArchive::Visit(std::string_view key, std::uint64_t* v) {
  if (std::optional<YamlNode> node = node_.Find(key)) *v = ReadSeed(*node);
}

void YamlReadArchive::Visit(std::string_view key, std::optional<double>* v, const Range&) {
  if (std::optional<YamlNode> node = node_.Find(key)) *v = node->As<double>();
}

void YamlReadArchive::Visit(std::string_view key, std::optional<int>* v, const IntRange&) {
  if (std::optional<YamlNode> node = node_.Find(key)) *v = node->As<int>();
}

void YamlReadArchive::Visit(std::string_view key, std::vector<int>* list, const IntRange&) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  list->clear();
  node->ForEachListItem(
      [list](const YamlNode& item, std::size_t) { list->push_back(item.As<int>()); });
}

void YamlReadArchive::Visit(std::string_view key, std::vector<std::uint64_t>* list) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  list->clear();
  node->ForEachListItem(
      [list](const YamlNode& item, std::size_t) { list->push_back(ReadSeed(item)); });
}

void YamlReadArchive::Visit(std::string_view key, std::vector<Pose2>* list) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  list->clear();
  node->ForEachListItem([list](const YamlNode& item, std::size_t) {
    const auto pose = item.AsNumbers<3>("[x, y, theta]");
    list->push_back(Pose2{pose[0], pose[1], pose[2]});
  });
}

void YamlReadArchive::VisitModel(std::string_view key, std::filesystem::path* path) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  if (models_ == nullptr || models_->models == nullptr) {
    node->Fail("a model file cannot be named here");
  }
  models_->models->Read(*node, models_->dir, path);
}

void YamlEmitArchive::Visit(std::string_view key, std::vector<int>* list, const IntRange&) {
  Key(key);
  out_ << YAML::Flow << YAML::BeginSeq;
  for (int v : *list)
    out_ << v;
  out_ << YAML::EndSeq;
}

void YamlEmitArchive::Visit(std::string_view key, std::vector<std::uint64_t>* list) {
  Key(key);
  out_ << YAML::Flow << YAML::BeginSeq;
  for (std::uint64_t v : *list)
    out_ << v;
  out_ << YAML::EndSeq;
}

void YamlEmitArchive::Visit(std::string_view key, std::vector<Pose2>* list) {
  Key(key);
  out_ << YAML::BeginSeq;
  for (const Pose2& p : *list) {
    out_ << YAML::Flow << YAML::BeginSeq << FormatNumber(p.x) << FormatNumber(p.y)
         << FormatNumber(p.theta) << YAML::EndSeq;
  }
  out_ << YAML::EndSeq;
}

void YamlEmitArchive::VisitModel(std::string_view key, std::filesystem::path* path) {
  if (path->empty()) return;
  Key(key);
  std::error_code ec;
  const std::filesystem::path shipped = ModelDirectory() / path->filename();
  if (std::filesystem::exists(shipped, ec) && std::filesystem::equivalent(shipped, *path, ec)) {
    out_ << path->filename().string();
  } else {
    out_ << std::filesystem::absolute(*path).lexically_normal().string();
  }
}

void YamlReadArchive::Visit(std::string_view key, std::vector<Eigen::Vector2d>* list,
                            const Range&) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  list->clear();
  node->ForEachListItem(
      [list](const YamlNode& item, std::size_t) { list->push_back(item.As<Eigen::Vector2d>()); });
}

void YamlReadArchive::Visit(std::string_view key, Pose2* pose, const Range&) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  const auto xyt = node->AsNumbers<3>("[x, y, theta]");
  *pose = Pose2{xyt[0], xyt[1], xyt[2]};
}

void YamlReadArchive::VisitBody(std::string_view key, RobotBody* body, std::string* name) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  // The robot keys onto a robot made of the body; its name and pose are then taken apart.
  constexpr std::string_view kFormerName = "follower";  // what older files wrote
  RobotConfig robot;
  static_cast<RobotBody&>(robot) = *body;
  robot.name = name != nullptr ? *name : std::string(kFormerName);
  ReadStruct(*node, &robot, nullptr, /*named_and_placed=*/false);
  *body = robot;
  if (name != nullptr) {
    *name = robot.name;
  } else if (robot.name != kFormerName) {
    node->Require("name").Fail(
        "key has no effect in this env (the env names its followers follower_1, follower_2, "
        "...); expected it left out or 'follower' as older files write it, got " +
        QuoteExcerpt(robot.name));
  }
  if (robot.pose.x != 0.0 || robot.pose.y != 0.0 || robot.pose.theta != 0.0) {
    node->Require("pose").Fail(
        "key has no effect in this env (the env places the follower at every reset); expected it "
        "left out or [0, 0, 0] as older files write it");
  }
}

void YamlReadArchive::Retired(std::string_view key, double value, std::string_view why) {
  std::optional<YamlNode> node = node_.Find(key);
  if (!node) return;
  const double got = node->As<double>();
  if (got == value) return;
  node->Fail("key has no effect in this env (" + std::string(why) + "); expected it left out or " +
             FormatNumber(value) + " as older files write it, got " + FormatNumber(got));
}

void YamlEmitArchive::Visit(std::string_view key, std::vector<Eigen::Vector2d>* list,
                            const Range&) {
  Key(key);
  out_ << YAML::Flow << YAML::BeginSeq;
  for (const Eigen::Vector2d& v : *list)
    EmitVector(v);
  out_ << YAML::EndSeq;
}

void YamlEmitArchive::VisitBody(std::string_view key, RobotBody* body, std::string* name) {
  Key(key);
  out_ << YAML::BeginMap;
  // Quoted, so that a name such as "1", "true" or "~" reads back as that string.
  if (name != nullptr) out_ << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << *name;
  YamlEmitArchive body_keys(&out_);
  body->Serialize(&body_keys);
  out_ << YAML::EndMap;
}

void YamlEmitArchive::EmitVector(const Eigen::Vector2d& v) {
  out_ << YAML::Flow << YAML::BeginSeq << FormatNumber(v.x()) << FormatNumber(v.y())
       << YAML::EndSeq;
}

}  // namespace rlnav::internal
