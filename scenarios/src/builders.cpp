// The builders: a scenario's encoder, leader policy and env, once (Build); the env `rlnav train`
// trains (BuildTrainingEnv); a scenario's follower shields (MakeFollowerShields).
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "messages.h"
#include "rlnav/agents/agent.h"
#include "rlnav/agents/controllers.h"
#include "rlnav/encoder/frozen_encoder.h"
#include "rlnav/env/nearest_rows_encoder.h"
#include "rlnav/env/one_learner_env.h"
#include "rlnav/io/input_error.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/build.h"
#include "scenario_source.h"

namespace rlnav {
namespace {

using internal::Fail;
using internal::Number;
using internal::Under;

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

}  // namespace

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
      case EnvKind::kLeader: {
        // The training schedule of its starts is the env's (LeaderConfig::curriculum), set from
        // the training keys; only a trainer's env follows it (EnvBase::SetTrainingEpisode).
        LeaderConfig config = std::get<LeaderConfig>(s.config);
        config.curriculum.episodes = s.training.trainer.curriculum_episodes;
        config.curriculum.start_radius = s.training.trainer.curriculum_start_radius;
        built.env = std::make_unique<LeaderEnv>(config, built.encoder);
        break;
      }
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
