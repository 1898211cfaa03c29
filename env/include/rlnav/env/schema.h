// The field lists of the env config structs (their schema), after Drake's
// `template <class Archive> void Serialize(Archive* a)`: each config struct names its fields, in
// the order a file lists them, with their valid ranges, next to its definition. Every user of a
// config walks that one list with its own archive: the env constructors check the ranges
// (ValidateConfig below), the scenario loader reads YAML and reports at the key's line, the emitter
// writes every key, and a test holds docs/scenarios.md's key tables to it.
//
// An archive has these members (T: a struct with Serialize, E: an enum):
//
//   Visit(key, double*, const Range&)            a number in a range
//   Visit(key, int*, const IntRange&)            an integer in a range
//   Visit(key, bool*)
//   Visit(key, Eigen::Vector2d*, const Range&)   [x, y], each in the range
//   Visit(key, std::vector<Eigen::Vector2d>*, const Range&)
//   Visit(key, Pose2*, const Range& position)    [x, y, theta], x and y in the range
//   VisitName(key, std::string*)                 a name: non-empty UTF-8 text
//   VisitList(key, std::vector<T>*, const ListLimits&)   a list of maps (robots, obstacles)
//   VisitBody(key, RobotBody*, std::string* name)  a robot body; name null: the env names it
//   VisitChoice(key, E*, const std::array<Choice<E>, N>&)
//   VisitPart(key, T*)                           a nested map
//   VisitOptionalPart(key, std::optional<T>*)    a nested map that may be absent (empty: absent)
//   Rule(key, bool holds, std::string_view expected, double got)   a rule across fields
//   Retired(key, double value, std::string_view why)
//
// and, for the scenario sections outside the env configs (agent, training, encoder, leader policy,
// follower shield, evaluation: rlnav/agents/configs.h, rlnav/scenarios/scenario.h):
//
//   Visit(key, long*, const IntRange&)                  a 64-bit integer in a range
//   Visit(key, std::uint64_t*)                          a seed: an integer >= 0
//   Visit(key, std::optional<double>*, const Range&)    a number in a range, or not set
//   Visit(key, std::optional<int>*, const IntRange&)
//   Visit(key, std::vector<int>*, const IntRange&)      a list, each in the range
//   Visit(key, std::vector<std::uint64_t>*)             a list of seeds
//   Visit(key, std::vector<Pose2>*)                     a list of [x, y, theta]
//   VisitModel(key, std::filesystem::path*)             a model file (found as ResolveModelPath)
//   VisitChoice(key, std::string*, const std::array<std::string_view, N>&)   one of the names
//   Rule(key, bool holds, std::string_view expected, std::string_view got)
//   bool Applies(key, bool applies, std::string_view why)   whether the key applies (the fields
//       visited under it); `why` is the error a file that sets a key that does not apply gets
//   Require(key, bool required)                         a file's map must set the key
//   bool WrittenIf(key, bool written)                   the emitter writes the key only if
//       `written` (a key added after checkpoints were written, or one that is off by default)
//
// An archive that does not care about a call takes it with a template that does nothing (the
// keys, reading and emitting archives of the scenario loader, the checking archive below).
// A retired key had no effect and older files (EmitScenario before Dec 2026) still hold it with
// `value`: it is accepted with exactly that value and refused with any other (it would be silently
// ignored), and it is never written.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/config.h"
#include "rlnav/env/range.h"

namespace rlnav {

/// The longest episode an env's `max_steps` may set: 10,000 s at the 10 Hz control rate (a
/// recorder reserves this many steps up front; the thesis's longest is 600).
inline constexpr int kMaxEpisodeSteps = 100000;

/// The most followers (`slots`) a formation may have: each costs an edge-sensor reading, an encoder
/// pass and a policy evaluation per step, and a Bullet body; 16 is eight times the thesis's
/// triangle (2 followers), and with the leader a world of kMaxWorldRobots robots.
inline constexpr int kMaxFormationFollowers = kMaxWorldRobots - 1;

namespace internal {

/// %.10g, as every range message prints numbers.
std::string FormatRangeNumber(double value);

/// The checking archive: throws std::invalid_argument "<prefix><key>: expected ..., got ..." at
/// the first field out of range. Reads nothing and writes nothing.
class CheckArchive {
 public:
  explicit CheckArchive(std::string prefix = {}) : prefix_(std::move(prefix)) {}

  void Visit(std::string_view key, double* v, const Range& r) const {
    if (!r.Contains(*v)) Fail(key, r.Expected(), FormatRangeNumber(*v));
  }
  void Visit(std::string_view key, int* v, const IntRange& r) const {
    if (!r.Contains(*v)) Fail(key, r.Expected(*v), std::to_string(*v));
  }
  void Visit(std::string_view, bool*) const {}
  void Visit(std::string_view key, Eigen::Vector2d* v, const Range& r) const {
    for (int i = 0; i < 2; ++i) {
      const std::string index = std::string(key) + "[" + std::to_string(i) + "]";
      Visit(index, &(*v)[i], r);
    }
  }
  void Visit(std::string_view key, std::vector<Eigen::Vector2d>* list, const Range& r) const {
    for (std::size_t i = 0; i < list->size(); ++i) {
      Visit(std::string(key) + "[" + std::to_string(i) + "]", &(*list)[i], r);
    }
  }
  /// A non-empty UTF-8 name (records and metrics.md hold it).
  void VisitName(std::string_view key, std::string* name) const;
  /// [x, y] in `position`, theta finite.
  void Visit(std::string_view key, Pose2* pose, const Range& position) const;
  /// The count within `limits`, before the items are walked; then each item ("key[i].").
  template <class T>
  void VisitList(std::string_view key, std::vector<T>* list, const ListLimits& limits) const {
    CheckCount(key, list->size(), limits);
    for (std::size_t i = 0; i < list->size(); ++i) {
      CheckArchive nested(prefix_ + std::string(key) + "[" + std::to_string(i) + "].");
      (*list)[i].Serialize(&nested);
    }
  }
  /// The body's keys (RobotBody::Serialize); a given name must be non-empty.
  void VisitBody(std::string_view key, RobotBody* body, std::string* name) const;
  template <class E, std::size_t N>
  void VisitChoice(std::string_view, E*, const std::array<Choice<E>, N>&) const {}
  template <class T>
  void VisitPart(std::string_view key, T* part) const {
    CheckArchive nested(prefix_ + std::string(key) + ".");
    part->Serialize(&nested);
  }
  template <class T>
  void VisitOptionalPart(std::string_view key, std::optional<T>* part) const {
    if (part->has_value()) VisitPart(key, &**part);
  }
  void Rule(std::string_view key, bool holds, std::string_view expected, double got) const {
    if (!holds) Fail(key, std::string(expected), FormatRangeNumber(got));
  }
  void Rule(std::string_view key, bool holds, std::string_view expected,
            std::string_view got) const {
    if (!holds) Fail(key, std::string(expected), std::string(got));
  }
  void Retired(std::string_view, double, std::string_view) const {}

  void Visit(std::string_view key, long* v, const IntRange& r) const {
    if (!r.Contains(*v)) Fail(key, r.Expected(*v), std::to_string(*v));
  }
  void Visit(std::string_view key, std::uint64_t* v) const {
    // Files hold seeds as signed 64-bit integers (the reader refuses negative ones).
    if (*v > static_cast<std::uint64_t>(std::numeric_limits<long>::max())) {
      Fail(key, "an integer <= " + std::to_string(std::numeric_limits<long>::max()),
           std::to_string(*v));
    }
  }
  void Visit(std::string_view key, std::optional<double>* v, const Range& r) const {
    if (v->has_value()) Visit(key, &**v, r);
  }
  void Visit(std::string_view key, std::optional<int>* v, const IntRange& r) const {
    if (v->has_value()) Visit(key, &**v, r);
  }
  void Visit(std::string_view key, std::vector<int>* list, const IntRange& r) const {
    for (std::size_t i = 0; i < list->size(); ++i) {
      Visit(std::string(key) + "[" + std::to_string(i) + "]", &(*list)[i], r);
    }
  }
  void Visit(std::string_view key, std::vector<std::uint64_t>* list) const {
    for (std::size_t i = 0; i < list->size(); ++i) {
      Visit(std::string(key) + "[" + std::to_string(i) + "]", &(*list)[i]);
    }
  }
  /// A pose's place is checked against its world where the world is known (CheckStartPose).
  void Visit(std::string_view, std::vector<Pose2>*) const {}
  /// Whether the file exists is checked as it is read, whether it loads as it is built.
  void VisitModel(std::string_view, std::filesystem::path*) const {}
  template <std::size_t N>
  void VisitChoice(std::string_view key, std::string* v,
                   const std::array<std::string_view, N>& names) const {
    std::string list;
    for (std::string_view name : names) {
      if (name == *v) return;
      if (!list.empty()) list += ", ";
      list += name;
    }
    Fail(key, "one of: " + list, QuoteChoice(*v));
  }
  /// A key that does not apply is not checked.
  bool Applies(std::string_view, bool applies, std::string_view) const { return applies; }
  void Require(std::string_view, bool) const {}
  bool WrittenIf(std::string_view, bool) const { return true; }

 private:
  [[noreturn]] void Fail(std::string_view key, const std::string& expected,
                         const std::string& got) const;
  void CheckCount(std::string_view key, std::size_t count, const ListLimits& limits) const;
  /// `text` quoted for a message, at most 60 bytes of it (QuoteExcerpt).
  static std::string QuoteChoice(const std::string& text);
  std::string prefix_;
};

}  // namespace internal

/// Checks every field of `config` against its schema. Throws std::invalid_argument
/// "<prefix><field path>: expected ..., got ..." (e.g. "reward.goal_tolerance: expected a finite
/// value > 0, got -0.1") at the first field out of range or rule broken.
/// `args` go to Serialize after the archive (a scenario section's env kind).
template <class Config, class... Args>
void ValidateConfig(const Config& config, std::string prefix = {}, Args... args) {
  internal::CheckArchive archive(std::move(prefix));
  // The checking archive only reads; Serialize takes pointers because the other archives write.
  const_cast<Config&>(config).Serialize(&archive, args...);
}

}  // namespace rlnav
