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
#include <variant>
#include <vector>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/controllers.h"
#include "rlnav/encoder/frozen_encoder.h"
#include "rlnav/env/nearest_rows_encoder.h"
#include "rlnav/io/input_error.h"
#include "rlnav/scenarios/scenario.h"
#include "scenario_fields.h"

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

// Loads a policy file; `field` names it in messages. `observation_dim`: the size it must take.
std::unique_ptr<agents::ActorPolicy> LoadPolicyFor(const std::filesystem::path& path,
                                                   int observation_dim, const std::string& field) {
  std::unique_ptr<agents::ActorPolicy> policy;
  try {
    policy = agents::LoadPolicy(path);
  } catch (const std::exception& e) {
    Fail(field, "cannot load the policy '" + path.string() + "': " + e.what());
  }
  const long inputs = static_cast<long>(policy->network().input_size());
  if (inputs != observation_dim) {
    Fail(field, "expected a policy for the " + std::to_string(observation_dim) +
                    "-value leader observation (Eq. 3.6 with this encoder), got one for " +
                    std::to_string(inputs));
  }
  return policy;
}

PolicyFactory BuildUnheldLeaderPolicy(const Scenario& s, int latent_dim);

// `latent_dim`: the encoder's, which sets the size of the leader observation (6 + latent_dim).
PolicyFactory BuildLeaderPolicy(const Scenario& s, int latent_dim) {
  const int hold = s.leader_policy.hold_steps;
  if (hold < 0 || hold > 600) {
    Fail("leader_policy.hold_steps", "expected an integer in [0, 600], got " + std::to_string(hold));
  }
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
      const int observation_dim = 6 + latent_dim;
      LoadPolicyFor(spec.model, observation_dim, "leader_policy.model");
      const std::filesystem::path path = spec.model;
      // Every env copy gets its own network (ActorPolicy keeps a workspace).
      return [path, observation_dim]() -> std::unique_ptr<Policy> {
        return LoadPolicyFor(path, observation_dim, "leader_policy.model");
      };
    }
  }
  const Eigen::Vector2d action = spec.action;
  if (!(std::abs(action.x()) <= 1.0 && std::abs(action.y()) <= 1.0)) {
    Fail("leader_policy.action", "expected [a_F, a_T] each in [-1, 1], got [" + Number(action.x()) +
                                     ", " + Number(action.y()) + "]");
  }
  return [action] { return std::make_unique<ConstantPolicy>(action); };
}

PolicyFactory BuildLeaderPolicy(const Scenario& s) {
  return BuildLeaderPolicy(s, BuildEncoder(s)->latent_dim());
}

void CheckPositive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    Fail(field, "expected a finite value > 0, got " + Number(value));
  }
}

void CheckUnit(const std::string& field, double value) {
  if (!(value > 0.0 && value <= 1.0)) Fail(field, "expected 0 < value <= 1, got " + Number(value));
}

void CheckAtLeast(const std::string& field, long value, long minimum) {
  if (value < minimum) {
    Fail(field, "expected >= " + std::to_string(minimum) + ", got " + std::to_string(value));
  }
}

void CheckAtMost(const std::string& field, long value, long maximum) {
  if (value > maximum) {
    Fail(field, "expected <= " + std::to_string(maximum) + ", got " + std::to_string(value));
  }
}

// The fields every algorithm shares; `prefix` is e.g. "agent.sac.".
template <class C>
void CheckCommon(const C& c, const std::string& prefix) {
  if (c.hidden.empty()) Fail(prefix + "hidden", "expected at least one hidden layer, got none");
  for (std::size_t i = 0; i < c.hidden.size(); ++i) {
    CheckAtLeast(prefix + "hidden[" + std::to_string(i) + "]", c.hidden[i], 1);
    CheckAtMost(prefix + "hidden[" + std::to_string(i) + "]", c.hidden[i], kMaxHiddenSize);
  }
  CheckPositive(prefix + "actor_learning_rate", c.actor_learning_rate);
  CheckPositive(prefix + "critic_learning_rate", c.critic_learning_rate);
  CheckPositive(prefix + "gradient_threshold", c.gradient_threshold);
  CheckUnit(prefix + "tau", c.tau);
  CheckUnit(prefix + "gamma", c.gamma);
}

void CheckNonNegative(const std::string& field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    Fail(field, "expected a finite value >= 0, got " + Number(value));
  }
}

void CheckAgent(const AgentSpec& a) {
  if (a.algorithm != "sac" && a.algorithm != "td3" && a.algorithm != "ddpg") {
    Fail("agent.algorithm", "expected one of: sac, td3, ddpg, got '" + a.algorithm + "'");
  }
  const agents::SacConfig& sac = a.configs.sac;
  CheckCommon(sac, "agent.sac.");
  CheckPositive("agent.sac.initial_alpha", sac.initial_alpha);
  CheckPositive("agent.sac.alpha_learning_rate", sac.alpha_learning_rate);
  if (!std::isfinite(sac.target_entropy)) {
    Fail("agent.sac.target_entropy", "expected a finite value, got " + Number(sac.target_entropy));
  }
  if (!(std::isfinite(sac.log_std_min) && std::isfinite(sac.log_std_max) &&
        sac.log_std_min < sac.log_std_max)) {
    Fail("agent.sac.log_std_max", "expected a finite value > log_std_min (" +
                                      Number(sac.log_std_min) + "), got " +
                                      Number(sac.log_std_max));
  }
  const agents::Td3Config& td3 = a.configs.td3;
  CheckCommon(td3, "agent.td3.");
  CheckNonNegative("agent.td3.exploration.sigma", td3.exploration.sigma);
  CheckNonNegative("agent.td3.exploration.theta", td3.exploration.theta);
  CheckPositive("agent.td3.exploration.dt", td3.exploration.dt);
  if (!std::isfinite(td3.exploration.mean)) {
    Fail("agent.td3.exploration.mean",
         "expected a finite value, got " + Number(td3.exploration.mean));
  }
  CheckNonNegative("agent.td3.target_noise", td3.target_noise);
  CheckNonNegative("agent.td3.target_noise_clip", td3.target_noise_clip);
  CheckAtLeast("agent.td3.policy_delay", td3.policy_delay, 1);
  CheckCommon(a.configs.ddpg, "agent.ddpg.");
  CheckNonNegative("agent.ddpg.exploration_std", a.configs.ddpg.exploration_std);
}

void CheckTraining(const TrainingSpec& t) {
  const agents::TrainerConfig& c = t.trainer;
  CheckAtLeast("training.max_episodes", c.max_episodes, 1);
  CheckAtMost("training.max_episodes", c.max_episodes, kMaxTrainingEpisodes);
  CheckAtLeast("training.batch_size", c.batch_size, 1);
  CheckAtLeast("training.replay_capacity", static_cast<long>(c.replay_capacity), c.batch_size);
  CheckAtLeast("training.warmup_actions", c.warmup_actions, 0);
  CheckAtLeast("training.update_every", c.update_every, 1);
  CheckAtLeast("training.updates_per_round", c.updates_per_round, 1);
  CheckAtLeast("training.eval_every", c.eval_every, 0);
  CheckAtLeast("training.eval_episodes", c.eval_episodes, 1);
  CheckAtMost("training.eval_episodes", c.eval_episodes, kMaxEvaluationEpisodes);
  CheckAtLeast("training.checkpoint_every", c.checkpoint_every, 0);
  CheckNonNegative("training.max_wall_seconds", c.max_wall_seconds);
  CheckAtMost("training.replay_capacity", static_cast<long>(c.replay_capacity), kMaxReplayCapacity);
  if (c.update_threads != 1 && c.update_threads != 2) {
    Fail("training.update_threads", "expected 1 or 2, got " + std::to_string(c.update_threads));
  }
  CheckAtLeast("training.n_step", c.n_step, 1);
  CheckAtMost("training.n_step", c.n_step, 1000);
  CheckAtLeast("training.curriculum_episodes", c.curriculum_episodes, 0);
  // Its relation to the leader's start radius is checked where the curriculum is set up.
  CheckPositive("training.curriculum_start_radius", c.curriculum_start_radius);
  if (t.stop_score && !std::isfinite(*t.stop_score)) {
    Fail("training.stop_score", "expected a finite value, got " + Number(*t.stop_score));
  }
  if (t.average_window) CheckAtLeast("training.average_window", *t.average_window, 1);
}

void CheckRange(const std::string& field, double value, double low, double high,
                const std::string& what = "") {
  if (!(value >= low && value <= high)) {
    Fail(field, "expected " + Number(low) + " <= value <= " + Number(high) + what + ", got " +
                    Number(value));
  }
}

void CheckFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) Fail(field, "expected a finite value, got " + Number(value));
}

// Every number and 2-vector of a field table must be finite (a NaN reward weight turns every
// return into NaN, an infinite one every metric into inf); `prefix` is e.g. "config.reward.".
template <class S, std::size_t N>
void CheckFiniteFields(const std::array<internal::Field<S>, N>& fields, const S& value,
                       const std::string& prefix, std::size_t first = 0) {
  for (std::size_t i = first; i < N; ++i) {
    const std::string field = prefix + std::string(fields[i].key);
    std::visit(
        [&](auto member) {
          const auto& v = value.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            CheckFinite(field, v);
          } else if constexpr (std::is_same_v<T, Eigen::Vector2d>) {
            CheckFinite(field + "[0]", v.x());
            CheckFinite(field + "[1]", v.y());
          }
        },
        fields[i].member);
  }
}

double SmallerHalfExtent(const WorldConfig& world) {
  return std::min(world.workspace.half_extent.x(), world.workspace.half_extent.y());
}

// The start disc of navigation and leader is centred on the goal at the origin; it must lie
// inside the workspace or starts are drawn outside it (start_radius: 100 in a 2.5 m world).
void CheckStartDisc(const WorldConfig& world, double start_radius, double min_goal_distance,
                    const std::string& prefix) {
  const double bound = SmallerHalfExtent(world);
  if (!(start_radius > 0.0 && start_radius < bound)) {
    Fail(prefix + "start_radius",
         "expected 0 < value < " + Number(bound) +
             " (the smaller workspace.half_extent: starts are drawn in this disc), got " +
             Number(start_radius));
  }
  // (The env itself requires start_radius > start_min_goal_distance, reported at start_radius.)
  CheckNonNegative(prefix + "start_min_goal_distance", min_goal_distance);
}

void CheckMaxSteps(const std::string& field, int max_steps) {
  CheckAtLeast(field, max_steps, 1);
  CheckAtMost(field, max_steps, kMaxEpisodeSteps);
}

void CheckNavigation(const NavigationConfig& c) {
  CheckMaxSteps("config.max_steps", c.max_steps);
  CheckStartDisc(c.world, c.start_radius, c.start_min_goal_distance, "config.");
  CheckFiniteFields(internal::kNavigationRewardFields, c.reward, "config.reward.");
  CheckPositive("config.reward.goal_tolerance", c.reward.goal_tolerance);
}

// `prefix` is the path of the leader config ("config.", "config.leader.").
void CheckLeaderRanges(const LeaderConfig& c, const std::string& prefix) {
  CheckMaxSteps(prefix + "max_steps", c.max_steps);
  CheckStartDisc(c.world, c.start_radius, c.start_min_goal_distance, prefix);
  CheckNonNegative(prefix + "start_min_clearance", c.start_min_clearance);
  CheckRange(prefix + "obstacle_jitter", c.obstacle_jitter, 0.0, SmallerHalfExtent(c.world),
             " (the smaller workspace.half_extent)");
  const std::string r = prefix + "reward.";
  CheckFiniteFields(internal::kLeaderRewardFields, c.reward, r);
  CheckPositive(r + "goal_tolerance", c.reward.goal_tolerance);
  CheckPositive(r + "park_v", c.reward.park_v);
  CheckPositive(r + "park_omega", c.reward.park_omega);
  CheckNonNegative(r + "collision_distance", c.reward.collision_distance);
  CheckPositive(r + "proximity_sigma", c.reward.proximity_sigma);
  CheckNonNegative(r + "proximity_range", c.reward.proximity_range);
}

// `prefix`: "config." (follower) or "config.follower." (formation, which has no slot and step
// limit of its own here).
void CheckFollowerRanges(const FollowerConfig& c, const std::string& prefix, bool in_formation) {
  if (!in_formation) CheckMaxSteps(prefix + "max_steps", c.max_steps);
  CheckFiniteFields(internal::kFollowerFields, c, prefix,
                    in_formation ? internal::kFollowerFieldsNotInFormation : 0);
  const double bound = SmallerHalfExtent(c.leader.world);
  CheckRange(prefix + "spawn_radius", c.spawn_radius, 0.0, bound,
             " (the smaller workspace.half_extent)");
  CheckRange(prefix + "spawn_heading_spread", c.spawn_heading_spread, 0.0, 3.141592653589793,
             " (pi)");
  CheckNonNegative(prefix + "spawn_min_clearance", c.spawn_min_clearance);
  const std::string r = prefix + "reward.";
  CheckFiniteFields(internal::kFollowerRewardFields, c.reward, r);
  CheckPositive(r + "leader_tolerance", c.reward.leader_tolerance);
  CheckPositive(r + "slot_tolerance", c.reward.slot_tolerance);
  CheckPositive(r + "relative_bound", c.reward.relative_bound);
  CheckNonNegative(r + "collision_distance", c.reward.collision_distance);
  CheckPositive(r + "proximity_sigma", c.reward.proximity_sigma);
  CheckNonNegative(r + "proximity_range", c.reward.proximity_range);
  CheckNonNegative(r + "aligned_y", c.reward.aligned_y);
}

void CheckFormationRanges(const FormationConfig& c) {
  CheckMaxSteps("config.max_steps", c.max_steps);
  CheckFiniteFields(internal::kFormationFields, c, "config.");
  CheckNonNegative("config.thesis_spawn_behind", c.thesis_spawn_behind);
  CheckNonNegative("config.thesis_spawn_spacing", c.thesis_spawn_spacing);
  CheckRange("config.thesis_spawn_heading_spread", c.thesis_spawn_heading_spread, 0.0,
             3.141592653589793, " (pi)");
  for (std::size_t i = 0; i < c.slots.size(); ++i) {
    CheckFinite("config.slots[" + std::to_string(i) + "][0]", c.slots[i].x());
    CheckFinite("config.slots[" + std::to_string(i) + "][1]", c.slots[i].y());
  }
}

void CheckLeaderPart(const LeaderConfig& c, const std::string& prefix,
                     const std::shared_ptr<const ObservationEncoder>& encoder) {
  CheckWorld(c.world, prefix + "world");
  CheckLeaderRanges(c, prefix);
  Under(prefix, "leader", [&] { LeaderEnv env(c, encoder); });
}

void CheckEvaluation(const Scenario& s) {
  const EvaluationSpec& e = s.evaluation;
  if (e.episodes < 1)
    Fail("evaluation.episodes", "expected >= 1, got " + std::to_string(e.episodes));
  CheckAtMost("evaluation.episodes", e.episodes, kMaxEvaluationEpisodes);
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
  CheckEvaluation(s);
  CheckAgent(s.agent);
  CheckTraining(s.training);
  switch (s.kind) {
    case EnvKind::kNavigation:
      CheckWorld(s.navigation.world, "config.world");
      CheckNavigation(s.navigation);
      Under("config.", "navigation", [&] { NavigationEnv env(s.navigation); });
      return;
    case EnvKind::kLeader: {
      CheckWorld(s.leader.world, "config.world");
      CheckLeaderRanges(s.leader, "config.");
      const auto encoder = BuildEncoder(s);
      Under("config.", "leader", [&] { LeaderEnv env(s.leader, encoder); });
      return;
    }
    case EnvKind::kFollower: {
      CheckWorld(s.follower.leader.world, "config.leader.world");
      const auto encoder = BuildEncoder(s);
      CheckLeaderPart(s.follower.leader, "config.leader.", encoder);
      CheckBody(s.follower.leader.world, s.follower.follower, "config.follower");
      CheckFollowerRanges(s.follower, "config.", false);
      const PolicyFactory policy = BuildLeaderPolicy(s, encoder->latent_dim());
      Under("config.", "follower", [&] { FollowerEnv env(s.follower, encoder, policy); });
      return;
    }
    case EnvKind::kFormation: {
      const FollowerConfig& f = s.formation.follower;
      CheckWorld(f.leader.world, "config.follower.leader.world");
      const auto encoder = BuildEncoder(s);
      CheckLeaderPart(f.leader, "config.follower.leader.", encoder);
      CheckBody(f.leader.world, f.follower, "config.follower.follower");
      CheckFollowerRanges(f, "config.follower.", true);
      CheckFormationRanges(s.formation);
      const PolicyFactory policy = BuildLeaderPolicy(s, encoder->latent_dim());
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
  CheckWorld(scenario.world(), "config.world");
  return BuildLeaderPolicy(scenario);
}

std::unique_ptr<Env> MakeEnv(const Scenario& s) {
  Validate(s);
  switch (s.kind) {
    case EnvKind::kNavigation:
      return std::make_unique<NavigationEnv>(s.navigation);
    case EnvKind::kLeader:
      return std::make_unique<LeaderEnv>(s.leader, BuildEncoder(s));
    case EnvKind::kFollower: {
      const auto encoder = BuildEncoder(s);
      return std::make_unique<FollowerEnv>(s.follower, encoder,
                                           BuildLeaderPolicy(s, encoder->latent_dim()));
    }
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
  const auto encoder = BuildEncoder(s);
  return std::make_unique<FormationEnv>(s.formation, encoder,
                                        BuildLeaderPolicy(s, encoder->latent_dim()));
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
  if (const char* dir = std::getenv("RLNAV_MODEL_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  std::error_code ec;
  const std::filesystem::path source = RLNAV_MODELS_SOURCE_DIR;
  if (std::filesystem::is_directory(source, ec)) return source;
  return RLNAV_MODELS_INSTALL_DIR;
}

std::filesystem::path ResolveModelPath(const std::string& model,
                                       const std::filesystem::path& scenario_dir) {
  const std::filesystem::path path(model);
  std::error_code ec;
  if (path.is_absolute()) {
    if (std::filesystem::is_regular_file(path, ec)) return path.lexically_normal();
    throw std::invalid_argument("expected an existing model file, got '" + model + "'");
  }
  const std::filesystem::path local = (scenario_dir / path).lexically_normal();
  if (std::filesystem::is_regular_file(local, ec)) return local;
  const bool bare = model.find('/') == std::string::npos;
  if (bare && std::filesystem::is_regular_file(ModelDirectory() / path, ec)) {
    return (ModelDirectory() / path).lexically_normal();
  }
  std::string message = "expected a model file relative to the scenario's directory ('";
  message += scenario_dir.empty() ? "." : scenario_dir.string();
  message += "')";
  if (bare) {
    message += " or a shipped model in '";
    message += ModelDirectory().string();
    message += "'";
  }
  message += ", got '";
  message += model;
  message += "'";
  throw std::invalid_argument(message);
}

agents::TrainerConfig TrainerConfigFor(const Scenario& scenario, std::string_view algorithm) {
  const agents::TrainerConfig defaults = agents::DefaultTrainerConfig(algorithm);
  agents::TrainerConfig config = scenario.training.trainer;
  config.stop_score = defaults.stop_score;
  if (scenario.kind == EnvKind::kLeader) config.stop_score = 1600.0;    // SPEC §7
  if (scenario.kind == EnvKind::kFollower) config.stop_score = 4200.0;  // SPEC §7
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
