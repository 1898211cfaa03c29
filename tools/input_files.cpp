#include "input_files.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "commands.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::tools {
namespace {

// The UTF-8 byte order mark that spreadsheet exports write at the start of a file.
constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

}  // namespace

ActionTable ReadActions(const std::filesystem::path& path, const WorldConfig& world) {
  CsvReader csv = CsvReader::Load(path);
  csv.CheckColumns({"step", "robot", "a_force", "a_torque"});
  const int c_step = csv.RequireColumn("step");
  const int c_robot = csv.RequireColumn("robot");
  const int c_force = csv.RequireColumn("a_force");
  const int c_torque = csv.RequireColumn("a_torque");

  const std::size_t num_robots = world.robots.size();
  std::string robot_list;
  for (const RobotConfig& r : world.robots) {
    if (!robot_list.empty()) robot_list += ", ";
    robot_list += r.name;
  }
  ActionTable table;
  std::vector<int> line_of(num_robots, 0);  // line of each robot's row in the current step, 0: none
  std::size_t rows_in_step = 0;
  long step = -1;  // the step being read; -1 before the first row

  // The robots without a row in the current step, for messages.
  auto missing = [&] {
    std::string names;
    for (std::size_t i = 0; i < num_robots; ++i) {
      if (line_of[i] != 0) continue;
      if (!names.empty()) names += ", ";
      names += Quote(world.robots[i].name);
    }
    return names;
  };

  while (csv.Next()) {
    const long s = csv.Integer(c_step);
    // A negative step is refused before anything else: -1 equals the "no step yet" marker, and
    // skipping the step change with it indexed the table at -num_robots.
    if (s < 0) csv.Fail(c_step, "expected a step >= 0, got " + std::to_string(s));
    if (s != step) {
      if (step < 0 && s != 0) {
        csv.Fail(c_step, "expected the first step to be 0, got " + std::to_string(s));
      }
      if (s < step) {
        csv.Fail(c_step, "expected steps in increasing order, got step " + std::to_string(s) +
                             " after step " + std::to_string(step));
      }
      if (step >= 0 && rows_in_step < num_robots) {
        csv.Fail(c_step, "step " + std::to_string(step) + " has no row for robot " + missing() +
                             " (expected one row per robot per step)");
      }
      if (step >= 0 && s != step + 1) {
        csv.Fail(c_step, "expected step " + std::to_string(step + 1) + " after step " +
                             std::to_string(step) + ", got " + std::to_string(s) +
                             " (steps are consecutive from 0)");
      }
      step = s;
      rows_in_step = 0;
      std::fill(line_of.begin(), line_of.end(), 0);
      table.actions.resize(table.actions.size() + num_robots);
      table.num_steps = step + 1;
    }
    const std::string& name = csv.Field(c_robot);
    std::size_t r = 0;
    while (r < num_robots && world.robots[r].name != name)
      ++r;
    if (r == num_robots) {
      csv.Fail(c_robot,
               "unknown robot " + QuoteExcerpt(name) + " (the world's robots: " + robot_list + ")");
    }
    if (line_of[r] != 0) {
      csv.Fail(c_robot, "duplicate row for robot " + QuoteExcerpt(name) + " in step " +
                            std::to_string(step) + " (first on line " + std::to_string(line_of[r]) +
                            ")");
    }
    line_of[r] = csv.line();
    ++rows_in_step;
    const double a_force = csv.FiniteDouble(c_force);
    const double a_torque = csv.FiniteDouble(c_torque);
    table.actions[static_cast<std::size_t>(step) * num_robots + r] = {a_force, a_torque};
  }
  if (step >= 0 && rows_in_step < num_robots) {
    csv.FailRow("step " + std::to_string(step) + " has no row for robot " + missing() +
                " (expected one row per robot per step; the file ends here)");
  }
  return table;
}

std::vector<StartPoses> ReadStarts(const std::filesystem::path& path, bool two_poses,
                                   const WorldConfig& world, double follower_radius) {
  std::string text = ReadTextFile(path, kStartsFileSizeLimit);
  if (text.starts_with(kUtf8Bom)) text.erase(0, kUtf8Bom.size());
  std::vector<StartPoses> starts;
  std::size_t pos = 0;
  int line = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (const std::size_t hash = row.find('#'); hash != std::string::npos) row.resize(hash);
    if (row.find_first_not_of(" \t\r") == std::string::npos) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<double> values;
    std::size_t p = 0;
    while (p <= row.size()) {
      std::size_t comma = row.find(',', p);
      if (comma == std::string::npos) comma = row.size();
      const std::string field = row.substr(p, comma - p);
      char* tail = nullptr;
      const double v = std::strtod(field.c_str(), &tail);
      if (tail == field.c_str() || !std::isfinite(v) ||
          std::string(tail).find_first_not_of(" \t\r") != std::string::npos) {
        // An excerpt: a binary file is one "line" of kilobytes (issue 29).
        std::string message = path.string();
        message += ":" + std::to_string(line) + ": expected a number, got ";
        message += QuoteExcerpt(field);
        throw UsageError(message);
      }
      values.push_back(v);
      p = comma + 1;
    }
    const std::size_t expected = two_poses ? 6 : 3;
    if (values.size() != expected) {
      std::string message = path.string();
      message += ":" + std::to_string(line) + ": expected " + std::to_string(expected) +
                 " values (" + (two_poses ? "xL,yL,thetaL,xF,yF,thetaF" : "x,y,theta") + "), got " +
                 std::to_string(values.size());
      throw UsageError(message);
    }
    StartPoses s{Pose2{values[0], values[1], values[2]}};
    if (two_poses) s.push_back(Pose2{values[3], values[4], values[5]});
    const auto check = [&](const Pose2& pose, double radius, const char* which) {
      try {
        CheckStartPose(world, radius, pose);
      } catch (const std::invalid_argument& e) {
        std::string message = path.string();
        message += ":" + std::to_string(line) + ": ";
        message += which;
        message += e.what();
        throw UsageError(message);
      }
    };
    check(s[0], world.robots.front().radius, two_poses ? "leader start: " : "");
    if (two_poses) check(s[1], follower_radius, "follower start: ");
    starts.push_back(s);
    if (end == text.size()) break;
  }
  if (starts.empty()) {
    std::string message = path.string();
    message += ": no starts";
    throw UsageError(message);
  }
  return starts;
}

}  // namespace rlnav::tools
