// Scenario validation through the envs' own checks, the builders, and the built-in scenario files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rlnav/env/nearest_rows_encoder.h"
#include "rlnav/io/input_error.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& detail) {
  std::string message = path;
  message += ": ";
  message += detail;
  throw std::invalid_argument(message);
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

// Runs `check` and rethrows its std::invalid_argument with the field path rooted at `prefix`
// ("config.", "config.leader.", "encoder."): the envs name fields relative to their own config
// and start their messages with the env's name ("leader: max_steps: expected >= 1"), which goes.
template <class F>
void Under(std::string_view prefix, std::string_view tag, F&& check) {
  try {
    check();
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    std::string_view message = e.what();
    if (!tag.empty() && message.substr(0, tag.size()) == tag &&
        message.substr(tag.size(), 2) == ": ") {
      message.remove_prefix(tag.size() + 2);
    }
    const std::size_t colon = message.find(": ");
    const std::string_view field = message.substr(0, colon);
    std::string rooted(prefix);
    if (colon != std::string_view::npos && !field.empty() &&
        field.find_first_of(" \t'\"") == std::string_view::npos) {
      if (field.front() == '[' && !rooted.empty() && rooted.back() == '.') rooted.pop_back();
      rooted += message;
    } else {
      if (!rooted.empty() && rooted.back() == '.') rooted.pop_back();
      rooted += ": ";
      rooted += message;
    }
    throw std::invalid_argument(rooted);
  }
}

// `prefix` is the path of the world, e.g. "config.world".
void CheckWorld(const WorldConfig& world, const std::string& prefix) {
  if (world.obstacles.size() > static_cast<std::size_t>(kMaxScenarioObstacles)) {
    Fail(prefix + ".obstacles", "expected at most " + std::to_string(kMaxScenarioObstacles) +
                                    " obstacles, got " + std::to_string(world.obstacles.size()));
  }
  Under(prefix + ".", "", [&] { Validate(world); });
}

// The follower's body, validated as the only robot of its world; `prefix` is its path.
void CheckBody(const WorldConfig& leader_world, const RobotConfig& body,
               const std::string& prefix) {
  WorldConfig w;
  w.workspace = leader_world.workspace;
  w.robots = {body};
  w.robots[0].pose = Pose2{};  // drawn at reset
  try {
    Validate(w);
  } catch (const std::invalid_argument& e) {
    std::string_view message = e.what();
    constexpr std::string_view kRobot = "robots[0]";
    std::string rooted = prefix;
    if (message.substr(0, kRobot.size()) == kRobot) {
      message.remove_prefix(kRobot.size());
      rooted += message;
    } else {
      rooted += ": ";
      rooted += message;
    }
    throw std::invalid_argument(rooted);
  }
}

class ConstantPolicy final : public Policy {
 public:
  explicit ConstantPolicy(const Eigen::Vector2d& action) : action_(action) {}
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action = action_; }

 private:
  Eigen::Vector2d action_;
};

std::shared_ptr<const ObservationEncoder> BuildEncoder(const Scenario& s) {
  const int input_rows = s.world().sensor.max_rows;
  std::shared_ptr<const ObservationEncoder> encoder;
  Under("encoder.", "NearestRowsEncoder", [&] {
    encoder = std::make_shared<NearestRowsEncoder>(input_rows, s.encoder.rows, s.encoder.scale);
  });
  return encoder;
}

PolicyFactory BuildLeaderPolicy(const Scenario& s) {
  const Eigen::Vector2d action = s.leader_policy.action;
  if (!(std::abs(action.x()) <= 1.0 && std::abs(action.y()) <= 1.0)) {
    Fail("leader_policy.action", "expected [a_F, a_T] each in [-1, 1], got [" + Number(action.x()) +
                                     ", " + Number(action.y()) + "]");
  }
  return [action] { return std::make_unique<ConstantPolicy>(action); };
}

void CheckLeaderPart(const LeaderConfig& c, const std::string& prefix,
                     const std::shared_ptr<const ObservationEncoder>& encoder) {
  CheckWorld(c.world, prefix + "world");
  Under(prefix, "leader", [&] { LeaderEnv env(c, encoder); });
}

void CheckEvaluation(const Scenario& s) {
  const EvaluationSpec& e = s.evaluation;
  if (e.episodes < 1)
    Fail("evaluation.episodes", "expected >= 1, got " + std::to_string(e.episodes));
  const std::string episodes = " (episodes: " + std::to_string(e.episodes) + ")";
  if (!e.seeds.empty() && e.seeds.size() != static_cast<std::size_t>(e.episodes)) {
    Fail("evaluation.seeds",
         "expected one seed per episode" + episodes + ", got " + std::to_string(e.seeds.size()));
  }
  if (e.starts.empty()) return;
  if (e.starts.size() != static_cast<std::size_t>(e.episodes)) {
    Fail("evaluation.starts",
         "expected one start per episode" + episodes + ", got " + std::to_string(e.starts.size()));
  }
  const Eigen::Vector2d bound = s.world().workspace.half_extent;
  for (std::size_t i = 0; i < e.starts.size(); ++i) {
    const Pose2& p = e.starts[i];
    if (!(std::abs(p.x) < bound.x() && std::abs(p.y) < bound.y() && std::isfinite(p.theta))) {
      Fail("evaluation.starts[" + std::to_string(i) + "]",
           "expected a finite pose inside the workspace (|x| < " + Number(bound.x()) + ", |y| < " +
               Number(bound.y()) + "), got [" + Number(p.x) + ", " + Number(p.y) + ", " +
               Number(p.theta) + "]");
    }
  }
}

}  // namespace

void Validate(const Scenario& s) {
  if (s.name.empty()) Fail("name", "expected a non-empty name");
  CheckEvaluation(s);
  switch (s.kind) {
    case EnvKind::kNavigation:
      CheckWorld(s.navigation.world, "config.world");
      Under("config.", "navigation", [&] { NavigationEnv env(s.navigation); });
      return;
    case EnvKind::kLeader: {
      CheckWorld(s.leader.world, "config.world");
      const auto encoder = BuildEncoder(s);
      Under("config.", "leader", [&] { LeaderEnv env(s.leader, encoder); });
      return;
    }
    case EnvKind::kFollower: {
      CheckWorld(s.follower.leader.world, "config.leader.world");
      const auto encoder = BuildEncoder(s);
      CheckLeaderPart(s.follower.leader, "config.leader.", encoder);
      CheckBody(s.follower.leader.world, s.follower.follower, "config.follower");
      const PolicyFactory policy = BuildLeaderPolicy(s);
      Under("config.", "follower", [&] { FollowerEnv env(s.follower, encoder, policy); });
      return;
    }
    case EnvKind::kFormation: {
      const FollowerConfig& f = s.formation.follower;
      CheckWorld(f.leader.world, "config.follower.leader.world");
      const auto encoder = BuildEncoder(s);
      CheckLeaderPart(f.leader, "config.follower.leader.", encoder);
      CheckBody(f.leader.world, f.follower, "config.follower.follower");
      const PolicyFactory policy = BuildLeaderPolicy(s);
      Under("config.", "formation", [&] { FormationEnv env(s.formation, encoder, policy); });
      return;
    }
  }
}

std::shared_ptr<const ObservationEncoder> MakeEncoder(const Scenario& scenario) {
  CheckWorld(scenario.world(), "config.world");
  return BuildEncoder(scenario);
}

PolicyFactory MakeLeaderPolicy(const Scenario& scenario) {
  return BuildLeaderPolicy(scenario);
}

std::unique_ptr<Env> MakeEnv(const Scenario& s) {
  Validate(s);
  switch (s.kind) {
    case EnvKind::kNavigation:
      return std::make_unique<NavigationEnv>(s.navigation);
    case EnvKind::kLeader:
      return std::make_unique<LeaderEnv>(s.leader, BuildEncoder(s));
    case EnvKind::kFollower:
      return std::make_unique<FollowerEnv>(s.follower, BuildEncoder(s), BuildLeaderPolicy(s));
    case EnvKind::kFormation:
      break;
  }
  throw std::invalid_argument("MakeEnv: scenario '" + s.name +
                              "' is a formation (multi-agent): use MakeFormationEnv");
}

std::unique_ptr<FormationEnv> MakeFormationEnv(const Scenario& s) {
  if (s.kind != EnvKind::kFormation) {
    std::string message = "MakeFormationEnv: scenario '";
    message += s.name;
    message += "' is a ";
    message += ToString(s.kind);
    message += " scenario: use MakeEnv";
    throw std::invalid_argument(message);
  }
  Validate(s);
  return std::make_unique<FormationEnv>(s.formation, BuildEncoder(s), BuildLeaderPolicy(s));
}

// --- built-in scenarios ---

std::filesystem::path ScenarioDirectory() {
  if (const char* dir = std::getenv("RLNAV_SCENARIO_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  std::error_code ec;
  const std::filesystem::path source = RLNAV_SCENARIOS_SOURCE_DIR;
  if (std::filesystem::is_directory(source, ec)) return source;
  return RLNAV_SCENARIOS_INSTALL_DIR;
}

std::vector<std::string> BuiltinScenarioNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory(), ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path ScenarioPath(std::string_view name) {
  const std::filesystem::path path = ScenarioDirectory() / (std::string(name) + ".yaml");
  std::error_code ec;
  if (!name.empty() && name.find('/') == std::string_view::npos &&
      std::filesystem::is_regular_file(path, ec)) {
    return path;
  }
  std::string message = "unknown scenario '";
  message += name;
  message += "' (built-in: ";
  const std::vector<std::string> names = BuiltinScenarioNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) message += ", ";
    message += names[i];
  }
  message += "; or give the path of a .yaml file)";
  throw std::invalid_argument(message);
}

Scenario BuiltinScenario(std::string_view name) {
  return LoadScenario(ScenarioPath(name));
}

Scenario LoadScenarioByName(std::string_view path_or_name) {
  const auto ends_with = [path_or_name](std::string_view suffix) {
    return path_or_name.size() >= suffix.size() &&
           path_or_name.substr(path_or_name.size() - suffix.size()) == suffix;
  };
  if (path_or_name.find('/') != std::string_view::npos || ends_with(".yaml") || ends_with(".yml")) {
    return LoadScenario(std::filesystem::path(path_or_name));
  }
  return BuiltinScenario(path_or_name);
}

}  // namespace rlnav
