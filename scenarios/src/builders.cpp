// Scenario validation through the envs' own checks, the builders, and the built-in scenario files.
#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/controllers.h"
#include "rlnav/encoder/frozen_encoder.h"
#include "rlnav/env/nearest_rows_encoder.h"
#include "rlnav/env/one_learner_env.h"
#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/scenario.h"
#include "scenario_fields.h"
#include "scenario_source.h"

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
  if (s.encoder.kind == EncoderSpec::Kind::kLstm) {
    try {
      encoder = LoadEncoder(s.encoder.model);
    } catch (const std::exception& e) {
      Fail("encoder.model",
           "cannot load the encoder model '" + s.encoder.model.string() + "': " + e.what());
    }
    if (encoder->input_rows() != input_rows) {
      Fail("encoder.model", "expected an encoder of " + std::to_string(input_rows) +
                                " rows (world.sensor.max_rows), got one of " +
                                std::to_string(encoder->input_rows()));
    }
    return encoder;
  }
  Under("encoder.", "NearestRowsEncoder", [&] {
    encoder = std::make_shared<NearestRowsEncoder>(input_rows, s.encoder.rows, s.encoder.scale);
  });
  return encoder;
}

// Loads a policy file; `field` names it in messages. `observation_dim`: the size it must take,
// that of the `robot` ("leader", "follower") observation.
std::unique_ptr<agents::ActorPolicy> LoadPolicyFor(const std::filesystem::path& path,
                                                   int observation_dim, const std::string& field,
                                                   const std::string& robot = "leader") {
  std::unique_ptr<agents::ActorPolicy> policy;
  try {
    policy = agents::LoadPolicy(path);
  } catch (const std::exception& e) {
    Fail(field, "cannot load the policy '" + path.string() + "': " + e.what());
  }
  const long inputs = static_cast<long>(policy->network().input_size());
  if (inputs != observation_dim) {
    Fail(field, "expected a policy for the " + std::to_string(observation_dim) + "-value " + robot +
                    " observation (Eq. 3.6 with this encoder), got one for " +
                    std::to_string(inputs));
  }
  return policy;
}

PolicyFactory BuildUnheldLeaderPolicy(const Scenario& s, int latent_dim);

// `latent_dim`: the encoder's, which sets the size of the leader observation (6 + latent_dim).
PolicyFactory BuildLeaderPolicy(const Scenario& s, int latent_dim) {
  const int hold = s.leader_policy.hold_steps;
  PolicyFactory inner = BuildUnheldLeaderPolicy(s, latent_dim);
  if (hold == 0) return inner;
  return [inner, hold]() -> std::unique_ptr<Policy> {
    return std::make_unique<agents::HoldPolicy>(inner(), hold);
  };
}

PolicyFactory BuildUnheldLeaderPolicy(const Scenario& s, int latent_dim) {
  const LeaderPolicySpec& spec = s.leader_policy;
  switch (spec.kind) {
    case LeaderPolicySpec::Kind::kConstant:
      break;
    case LeaderPolicySpec::Kind::kGoToGoal:
      return [] { return std::make_unique<agents::GoToGoalController>(); };
    case LeaderPolicySpec::Kind::kApf:
      return [] { return std::make_unique<agents::ApfController>(); };
    case LeaderPolicySpec::Kind::kModel: {
      // The file is read once; every env copy gets its own copy of the network (ActorPolicy
      // keeps a workspace).
      const std::shared_ptr<const agents::ActorPolicy> prototype =
          LoadPolicyFor(spec.model, 6 + latent_dim, "leader_policy.model");
      return [prototype]() -> std::unique_ptr<Policy> {
        return std::make_unique<agents::ActorPolicy>(*prototype);
      };
    }
  }
  const Eigen::Vector2d action = spec.action;
  return [action] { return std::make_unique<ConstantPolicy>(action); };
}

// The rows the nearest-rows encoder keeps against the world's sensor (the section's own ranges are
// its schema's).
void CheckEncoderRows(const Scenario& s) {
  if (s.kind() == EnvKind::kNavigation || s.encoder.kind != EncoderSpec::Kind::kNearestRows) return;
  const int input_rows = s.world().sensor.max_rows;
  if (s.encoder.rows < 1 || s.encoder.rows > input_rows) {
    Fail("encoder.rows",
         "expected 1 <= rows <= input_rows (world.sensor.max_rows = " + std::to_string(input_rows) +
             "), got " + std::to_string(s.encoder.rows));
  }
}

// Each fixed start against the world (the section's own ranges are its schema's).
void CheckEvaluationStarts(const Scenario& s) {
  const EvaluationSpec& e = s.evaluation;
  if (e.starts.empty()) return;
  const WorldConfig& world = s.world();
  const double radius = world.robots.empty() ? 0.0 : world.robots[0].radius;
  for (std::size_t i = 0; i < e.starts.size(); ++i) {
    Under("evaluation.starts[" + std::to_string(i) + "]", "",
          [&] { CheckStartPose(world, radius, e.starts[i]); });
  }
}

}  // namespace

void CheckStartPose(const WorldConfig& world, double robot_radius, const Pose2& p) {
  const Eigen::Vector2d bound = world.workspace.half_extent;
  const auto pose = [&] {
    return "[" + Number(p.x) + ", " + Number(p.y) + ", " + Number(p.theta) + "]";
  };
  if (!(std::abs(p.x) < bound.x() && std::abs(p.y) < bound.y() && std::isfinite(p.theta))) {
    throw std::invalid_argument("expected a finite pose inside the workspace (|x| < " +
                                Number(bound.x()) + ", |y| < " + Number(bound.y()) + "), got " +
                                pose());
  }
  const Eigen::Vector2d q(p.x, p.y);
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const ObstacleConfig& o = world.obstacles[i];
    double distance = 0.0;  // from the robot's centre to the obstacle's outline (0 inside)
    if (o.shape == ObstacleShape::kCircle) {
      distance = std::max(0.0, (q - o.center).norm() - o.radius);
    } else {
      // The point in the box frame, then its distance to the axis-aligned half-size box.
      const Eigen::Vector2d d = q - o.center;
      const double c = std::cos(o.yaw), s = std::sin(o.yaw);
      const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      const Eigen::Vector2d out = (local.cwiseAbs() - 0.5 * o.size).cwiseMax(0.0);
      distance = out.norm();
    }
    if (distance <= robot_radius) {
      throw std::invalid_argument("expected a start clear of the obstacles, got " + pose() +
                                  ", which overlaps obstacles[" + std::to_string(i) +
                                  "] at t = 0 (robot radius " + Number(robot_radius) + " m)");
    }
  }
}

void Validate(const Scenario& s) {
  if (s.name.empty()) Fail("name", "expected a non-empty name");
  // Written into file names, metrics.json and metrics.md; a YAML file's are checked as it is read,
  // a name from the file's stem or from code here.
  for (const auto& [key, text] :
       {std::pair{"name", &s.name}, std::pair{"description", &s.description}}) {
    if (FindInvalidUtf8(*text) != std::string::npos) {
      Fail(key, "expected UTF-8 text, got " + QuoteExcerpt(*text));
    }
  }
  // Each section against its schema, then the rules across sections.
  const EnvKind kind = s.kind();
  ValidateConfig(s.evaluation, "evaluation.", kind);
  CheckEvaluationStarts(s);
  CheckEncoderRows(s);
  if (kind != EnvKind::kNavigation) ValidateConfig(s.encoder, "encoder.");
  ValidateConfig(s.agent, "agent.");
  ValidateConfig(s.training, "training.", kind);
  ValidateConfig(s.leader_policy, "leader_policy.");
  if (s.follower_shield.enabled) ValidateConfig(s.follower_shield, "follower_shield.");
  std::visit([](const auto& c) { ValidateConfig(c, "config."); }, s.config);
}

namespace {

BuiltScenario BuildValidated(const Scenario& s) {
  BuiltScenario built;
  const EnvKind kind = s.kind();
  if (kind != EnvKind::kNavigation) built.encoder = BuildEncoder(s);
  if (kind == EnvKind::kFollower || kind == EnvKind::kFormation) {
    built.leader_policy = BuildLeaderPolicy(s, built.encoder->latent_dim());
  }
  // The env constructors check their config again (for C++ callers); what only they can see (the
  // encoder's rows against the sensor's) is reported at the config's keys.
  const std::string tag(ToString(kind));
  Under("config.", tag, [&] {
    switch (kind) {
      case EnvKind::kNavigation:
        built.env = std::make_unique<NavigationEnv>(std::get<NavigationConfig>(s.config));
        break;
      case EnvKind::kLeader:
        built.env = std::make_unique<LeaderEnv>(std::get<LeaderConfig>(s.config), built.encoder);
        break;
      case EnvKind::kFollower:
        built.env = std::make_unique<FollowerEnv>(std::get<FollowerConfig>(s.config), built.encoder,
                                                  built.leader_policy);
        break;
      case EnvKind::kFormation:
        built.env = std::make_unique<FormationEnv>(std::get<FormationConfig>(s.config),
                                                   built.encoder, built.leader_policy);
        break;
    }
  });
  return built;
}

// The formation's single-agent training view: one follower learns per episode, the others act
// with the partner policy.
std::unique_ptr<Env> BuildTrainingView(const Scenario& s, BuiltScenario built) {
  const std::filesystem::path& file = s.training.partner_policy;
  if (file.empty()) {
    Fail("training.partner_policy",
         "expected the policy file that drives the followers not being trained (formation "
         "training trains one follower per episode among the others), got none");
  }
  const std::shared_ptr<const agents::ActorPolicy> prototype = LoadPolicyFor(
      file, built.env->observation_space().size(), "training.partner_policy", "follower");
  PolicyFactory partner = [prototype]() -> std::unique_ptr<Policy> {
    return std::make_unique<agents::ActorPolicy>(*prototype);
  };
  return std::make_unique<OneLearnerEnv>(std::move(built.env), std::move(partner));
}

// Reports what `build` throws at the key's file and line when `s` was loaded from a file.
template <class Result, class Function>
Result InLayers(const Scenario& s, Function build) {
  try {
    Validate(s);
    return build();
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    if (s.source == nullptr || s.source->layers.empty()) throw;
    internal::RethrowInLayers(e, s.source->layers);
  }
}

}  // namespace

std::unique_ptr<Env> BuiltScenario::TakeSingleAgentEnv() {
  if (!env) throw std::invalid_argument("built scenario: the env was taken already");
  if (env->single_agent() == nullptr) {
    throw std::invalid_argument("env '" + std::string(env->name()) + "' has " +
                                std::to_string(env->num_agents()) +
                                " agents: expected a single-agent env");
  }
  return std::unique_ptr<Env>(static_cast<Env*>(env.release()));
}

BuiltScenario Build(const Scenario& s) {
  return InLayers<BuiltScenario>(s, [&] { return BuildValidated(s); });
}

std::unique_ptr<Env> BuildTrainingEnv(const Scenario& s) {
  return InLayers<std::unique_ptr<Env>>(s, [&]() -> std::unique_ptr<Env> {
    BuiltScenario built = BuildValidated(s);
    if (built.env->single_agent() != nullptr) return built.TakeSingleAgentEnv();
    return BuildTrainingView(s, std::move(built));
  });
}

// --- where the package's data is found ---

namespace {

// The file of the binary this code is part of: librlnav_scenarios.so when built shared; as a
// static library, the executable or shared object it was linked into (the `rlnav` program, a
// user's program, the Python extension). Empty if the system does not say.
std::filesystem::path ThisBinary() {
  static const char anchor = 0;
  Dl_info info;
  link_map* map = nullptr;
  std::error_code ec;
  if (dladdr1(&anchor, &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0') {
    return std::filesystem::weakly_canonical(map->l_name, ec);
  }
  // The main program has no name in its link map (dladdr gives argv[0], perhaps a bare name).
  return std::filesystem::canonical("/proc/self/exe", ec);
}

// True if `file` is `dir` or inside it (both absolute and normal).
bool IsWithin(const std::filesystem::path& file, const std::filesystem::path& dir) {
  const std::filesystem::path relative = file.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != "..";
}

// A data directory of the package (`name`: scenarios or models) and every place looked for it.
struct DataDirectory {
  std::filesystem::path path;  // the first place that is a directory, else the first place
  bool found = false;          // whether `path` is a directory
  std::string looked_in;       // "'<place>' (<why>), ...", for error messages
};

// The one lookup of ScenarioDirectory() and ModelDirectory(), in this order: $`variable` if set
// (and then nothing else); share/rlnav/<name> relative to ThisBinary() as installed (from bin/ or
// lib/), so an install moved to another prefix still finds its data; for a binary inside the
// build tree, the source tree's <name>/; last the configured prefix's share/rlnav/<name>, for a
// user's program linking the static library from there.
DataDirectory FindDataDirectory(const char* variable, const char* name) {
  std::vector<std::pair<std::filesystem::path, std::string>> places;
  std::string looked_in;
  if (const char* dir = std::getenv(variable); dir != nullptr && *dir != '\0') {
    places.emplace_back(dir, std::string("$") + variable);
  } else {
    looked_in = std::string("$") + variable + " (not set), ";
    static const std::filesystem::path binary = ThisBinary();
    if (!binary.empty()) {
      for (const char* to_data : {RLNAV_BINDIR_TO_DATADIR, RLNAV_LIBDIR_TO_DATADIR}) {
        const std::filesystem::path place =
            (binary.parent_path() / to_data / "rlnav" / name).lexically_normal();
        if (places.empty() || places.back().first != place) {
          places.emplace_back(place, "installed beside " + Quote(binary.string()));
        }
      }
      static const std::filesystem::path build_tree = [] {
        std::error_code ec;
        return std::filesystem::weakly_canonical(RLNAV_BUILD_DIR, ec);
      }();
      if (IsWithin(binary, build_tree)) {
        places.emplace_back(std::filesystem::path(RLNAV_SOURCE_DIR) / name,
                            "the source tree, for a binary in the build tree");
      }
    }
    // Empty in a wheel build, whose data the package points the variables at (rlnav/_data.py).
    if (const std::string_view prefix = RLNAV_INSTALL_DATADIR; !prefix.empty()) {
      places.emplace_back(std::filesystem::path(prefix) / "rlnav" / name,
                          "the configured install prefix");
    }
  }
  DataDirectory result;
  result.path = places.front().first;
  for (std::size_t i = 0; i < places.size(); ++i) {
    if (i > 0) looked_in += ", ";
    looked_in += Quote(places[i].first.string()) + " (" + places[i].second + ")";
    std::error_code ec;
    if (!result.found && std::filesystem::is_directory(places[i].first, ec)) {
      result.path = places[i].first;
      result.found = true;
    }
  }
  result.looked_in = std::move(looked_in);
  return result;
}

DataDirectory FindScenarioDirectory() {
  return FindDataDirectory("RLNAV_SCENARIO_DIR", "scenarios");
}

DataDirectory FindModelDirectory() {
  return FindDataDirectory("RLNAV_MODEL_DIR", "models");
}

}  // namespace

// --- built-in scenarios ---

std::filesystem::path ScenarioDirectory() {
  return FindScenarioDirectory().path;
}

std::vector<std::string> BuiltinScenarioNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory(), ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml" &&
        !IsEncoderDatasetFile(entry.path())) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> BuiltinEncoderDatasetNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(ScenarioDirectory(), ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml" &&
        IsEncoderDatasetFile(entry.path())) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::filesystem::path ModelDirectory() {
  return FindModelDirectory().path;
}

std::filesystem::path ResolveModelPath(const std::string& model,
                                       const std::filesystem::path& scenario_dir,
                                       std::string_view base_what) {
  const std::filesystem::path path(model);
  std::error_code ec;
  if (path.is_absolute()) {
    if (std::filesystem::is_regular_file(path, ec)) return path.lexically_normal();
    throw std::invalid_argument(
        "no model file " + Quote(model) + ": " +
        (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
  }
  const std::filesystem::path base = scenario_dir.empty() ? "." : scenario_dir;
  const std::filesystem::path local = (base / path).lexically_normal();
  if (std::filesystem::is_regular_file(local, ec)) return local;
  const bool bare = model.find('/') == std::string::npos;
  const DataDirectory models = FindModelDirectory();
  const std::filesystem::path shipped = (models.path / path).lexically_normal();
  if (bare && std::filesystem::is_regular_file(shipped, ec)) return shipped;
  std::string message = "no model file " + Quote(model) + ": looked for " + Quote(local.string());
  message += " (relative to ";
  message += base_what;
  message += ")";
  if (bare && models.found) {
    message += " and " + Quote(shipped.string()) + " (the shipped models)";
  } else if (bare) {
    message +=
        " and among the shipped models, whose directory was looked for in " + models.looked_in;
  } else {
    message += "; a path with a directory is not looked up among the shipped models";
  }
  throw std::invalid_argument(message);
}

agents::TrainerConfig TrainerConfigFor(const Scenario& scenario, std::string_view algorithm) {
  const agents::TrainerConfig defaults = agents::DefaultTrainerConfig(algorithm);
  agents::TrainerConfig config = scenario.training.trainer;
  config.stop_score = defaults.stop_score;
  if (scenario.kind() == EnvKind::kLeader) config.stop_score = 1600.0;    // SPEC §7
  if (scenario.kind() == EnvKind::kFollower) config.stop_score = 4200.0;  // SPEC §7
  if (scenario.training.stop_score) config.stop_score = *scenario.training.stop_score;
  config.average_window = scenario.training.average_window.value_or(defaults.average_window);
  return config;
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
  const DataDirectory scenarios = FindScenarioDirectory();
  if (!scenarios.found) {
    message += "' (no built-in scenarios: looked for their directory in ";
    message += scenarios.looked_in;
    message += "; give the path of a .yaml file, or set RLNAV_SCENARIO_DIR)";
    throw std::invalid_argument(message);
  }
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

namespace rlnav {

std::vector<std::unique_ptr<agents::ContactShield>> MakeFollowerShields(
    const Scenario& scenario, const EnvBase& env, std::vector<std::unique_ptr<Policy>>* inners) {
  std::vector<std::unique_ptr<agents::ContactShield>> shields;
  if (!scenario.follower_shield.enabled) return shields;
  if (scenario.kind() != EnvKind::kFollower && scenario.kind() != EnvKind::kFormation) {
    throw std::invalid_argument("follower_shield: scenario '" + scenario.name +
                                "' has no followers");
  }
  const FollowerReward& reward = scenario.kind() == EnvKind::kFollower
                                     ? std::get<FollowerConfig>(scenario.config).reward
                                     : std::get<FormationConfig>(scenario.config).follower.reward;
  const EnvSpec& spec = env.spec();
  const int agents = env.num_agents();
  int followers = 0;
  for (int i = 0; i < agents; ++i)
    followers +=
        spec.robots[static_cast<std::size_t>(spec.AgentRobot(i))].role == RobotRole::kFollower;
  std::shared_ptr<agents::ShieldBoard> board;
  if (scenario.follower_shield.share_paths && followers > 1) {
    board = std::make_shared<agents::ShieldBoard>(followers);
  }
  if (inners != nullptr && inners->size() != static_cast<std::size_t>(agents)) {
    throw std::invalid_argument("MakeFollowerShields: expected one policy per agent (" +
                                std::to_string(agents) + "), got " +
                                std::to_string(inners->size()));
  }
  shields.resize(static_cast<std::size_t>(agents));
  int index = 0;
  for (int i = 0; i < agents; ++i) {
    if (spec.robots[static_cast<std::size_t>(spec.AgentRobot(i))].role != RobotRole::kFollower) {
      continue;
    }
    agents::ShieldedFollower model = agents::FollowerModel(env, i);
    model.obstacle_distance = reward.collision_distance;
    model.relative_bound = reward.relative_bound;
    auto& shield = shields[static_cast<std::size_t>(i)];
    std::unique_ptr<Policy> inner;
    if (inners != nullptr) inner = std::move((*inners)[static_cast<std::size_t>(i)]);
    shield = std::make_unique<agents::ContactShield>(std::move(inner),
                                                     scenario.follower_shield.config, model);
    if (board) shield->JoinBoard(board, index);
    ++index;
  }
  return shields;
}

}  // namespace rlnav
