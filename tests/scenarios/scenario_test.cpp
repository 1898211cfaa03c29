#include "rlnav/scenarios/build.h"
#include "rlnav/scenarios/encoder_dataset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/agents/agent.h"
#include "rlnav/agents/factory.h"
#include "rlnav/encoder/frozen_encoder.h"
#include "rlnav/eval/check_env.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/io/file_io.h"
#include "rlnav/scenarios/world_yaml.h"

namespace rlnav {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(RLNAV_SOURCE_DIR) / "scenarios";

std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("rlnav_scenario_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void Write(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text);
}

std::string LoadError(const std::filesystem::path& path) {
  try {
    LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// The error of loading `text` and building it (what only building shows, such as a model file of
// the wrong size, Build reports, at the same file:line:column).
std::string ParseError(const std::string& text) {
  try {
    Build(ParseScenario(text, "s.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

NavigationConfig& Nav(Scenario& s) {
  return std::get<NavigationConfig>(s.config);
}
LeaderConfig& Lead(Scenario& s) {
  return std::get<LeaderConfig>(s.config);
}
FollowerConfig& Fol(Scenario& s) {
  return std::get<FollowerConfig>(s.config);
}
FormationConfig& Form(Scenario& s) {
  return std::get<FormationConfig>(s.config);
}
const NavigationConfig& Nav(const Scenario& s) {
  return std::get<NavigationConfig>(s.config);
}
const LeaderConfig& Lead(const Scenario& s) {
  return std::get<LeaderConfig>(s.config);
}
const FollowerConfig& Fol(const Scenario& s) {
  return std::get<FollowerConfig>(s.config);
}
const FormationConfig& Form(const Scenario& s) {
  return std::get<FormationConfig>(s.config);
}

// A SAC policy file for the leader observation of the default encoder (6 + 15 values) whose
// weights are all zero, so that its action is tanh(force_bias) forward and no torque, whatever it
// observes.
std::filesystem::path LeaderPolicyFile(float force_bias = 0.5f) {
  const std::filesystem::path path = TempDir("leader_policy_file") / "leader.policy";
  std::mt19937_64 rng(3);
  std::unique_ptr<agents::Agent> agent =
      agents::MakeAgent("sac", 21, 2, agents::AgentConfigs{}, rng);
  for (nn::Parameter<float>* p : agent->actor().parameters())
    p->value.setZero();
  agent->actor().parameters().back()->value(0, 0) = force_bias;  // mean of a_F
  agent->SavePolicy(path);
  return path;
}

std::unique_ptr<Env> BuildEnv(const Scenario& s) {
  return Build(s).TakeSingleAgentEnv();
}

// --- every shipped scenario ---

TEST(ScenarioFilesTest, EveryFileLoadsBuildsItsEnvAndPassesCheckEnv) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().stem().string());
  }
  std::sort(files.begin(), files.end());
  // Every file is a scenario or an encoder dataset file (tested below), and each is listed once.
  std::vector<std::string> listed = BuiltinScenarioNames();
  const std::vector<std::string> datasets = BuiltinEncoderDatasetNames();
  EXPECT_EQ(datasets, std::vector<std::string>{"encoder_dataset"});
  listed.insert(listed.end(), datasets.begin(), datasets.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(files, listed);
  ASSERT_GE(BuiltinScenarioNames().size(), 9u);
  for (const std::string& name : BuiltinScenarioNames()) {
    SCOPED_TRACE(name);
    const Scenario s = BuiltinScenario(name);
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.description.empty());
    if (s.kind() == EnvKind::kFormation) {
      const std::unique_ptr<EnvBase> env = Build(s).TakeEnv();
      const std::vector<ResetResult> r = env->ResetAgents(1);
      ASSERT_EQ(static_cast<int>(r.size()), env->num_agents());
      EXPECT_EQ(env->name(), ToString(s.kind()));
      const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2, env->num_agents());
      const std::vector<StepResult> step = env->StepAgents(zero);
      EXPECT_EQ(step.size(), r.size());
      EXPECT_TRUE(std::isfinite(step[0].reward));
      continue;
    }
    std::unique_ptr<Env> env = BuildEnv(s);
    EXPECT_EQ(env->name(), ToString(s.kind()));
    const ResetResult r = env->Reset(s.evaluation.SeedOf(0));
    EXPECT_TRUE(env->observation_space().Contains(r.observation));
    const StepResult step = env->Step(Eigen::Vector2d(0.5, 0.1));
    EXPECT_TRUE(std::isfinite(step.reward));
    EXPECT_TRUE(env->observation_space().Contains(step.observation));
    CheckEnvOptions options;
    options.random_steps = 600;
    options.trajectory_steps = 100;
    const CheckEnvReport report = CheckEnv(*env, options);
    EXPECT_TRUE(report.passed()) << report.Summary();
  }
}

// The scenario files of experiments/ (many of them `scenario.yaml` files `rlnav run` wrote before
// the configs lost their unused fields) load as they are, and save and load back.
TEST(ScenarioFilesTest, EveryExperimentFileLoads) {
  const std::filesystem::path root = std::filesystem::path(RLNAV_SOURCE_DIR) / "experiments";
  const std::filesystem::path dir = TempDir("experiments");
  int loaded = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml" || IsEncoderDatasetFile(entry.path())) continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = LoadScenario(entry.path());
    SaveScenario(s, dir / "back.yaml");
    EXPECT_EQ(EmitScenario(LoadScenario(dir / "back.yaml")), EmitScenario(s));
    ++loaded;
  }
  EXPECT_GE(loaded, 20);
}

// follower_shield: a map turns it on with the ContactShield defaults for the keys it omits; a
// child's map replaces its base's whole, and `enabled: false` turns a base's shield off.
TEST(ScenarioFilesTest, FollowerShieldLayers) {
  const std::filesystem::path dir = TempDir("shield");
  Write(dir / "base.yaml", "env: follower\nfollower_shield: {margin: 0.25, range: 2}\n");
  Write(dir / "same.yaml", "base: base.yaml\n");
  Write(dir / "other.yaml", "base: base.yaml\nfollower_shield: {horizon: 1.5}\n");
  Write(dir / "off.yaml", "base: base.yaml\nfollower_shield: {enabled: false}\n");
  const Scenario base = LoadScenario(dir / "same.yaml");
  EXPECT_TRUE(base.follower_shield.enabled);
  EXPECT_EQ(base.follower_shield.config.margin, 0.25);
  EXPECT_EQ(base.follower_shield.config.range, 2.0);
  EXPECT_EQ(base.follower_shield.config.horizon, 1.0);
  EXPECT_EQ(base.follower_shield.config.rollout_dt, 0.05);
  const Scenario other = LoadScenario(dir / "other.yaml");
  EXPECT_TRUE(other.follower_shield.enabled);
  EXPECT_EQ(other.follower_shield.config.margin, 0.1);
  EXPECT_EQ(other.follower_shield.config.horizon, 1.5);
  EXPECT_FALSE(LoadScenario(dir / "off.yaml").follower_shield.enabled);
  EXPECT_EQ(EmitScenario(LoadScenario(dir / "off.yaml")).find("follower_shield"),
            std::string::npos);
}

TEST(ScenarioFilesTest, ThesisValuesOfTheBuiltins) {
  const Scenario nav = BuiltinScenario("navigation");
  EXPECT_EQ(nav.kind(), EnvKind::kNavigation);
  EXPECT_EQ(Nav(nav).world.workspace.half_extent, Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(Nav(nav).max_steps, 300);
  EXPECT_EQ(Nav(nav).reward.success, 500.0);
  ASSERT_EQ(nav.evaluation.starts.size(), 10u);  // Table 5.1: 10 trials
  EXPECT_EQ(nav.evaluation.starts[2].y, 1.8);

  const Scenario leader = BuiltinScenario("leader_train");
  ASSERT_EQ(Lead(leader).world.obstacles.size(), 5u);  // Table 4.7
  EXPECT_EQ(Lead(leader).world.obstacles[0].velocity, Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(Lead(leader).world.obstacles[4].radius, 0.8);
  EXPECT_EQ(Lead(leader).obstacle_jitter, 1.0);
  EXPECT_EQ(Lead(leader).reward.park, 2000.0);

  const Scenario thesis = BuiltinScenario("triangle_thesis");
  EXPECT_EQ(thesis.kind(), EnvKind::kFormation);
  EXPECT_EQ(Form(thesis).spawn, FormationSpawn::kThesis);
  ASSERT_EQ(Form(thesis).slots.size(), 2u);
  EXPECT_EQ(Form(thesis).slots[0], Eigen::Vector2d(-1.0, 0.75));
  EXPECT_EQ(Form(thesis).slots[1], Eigen::Vector2d(-1.0, -0.75));
  EXPECT_EQ(Form(BuiltinScenario("triangle_near_slots")).spawn, FormationSpawn::kNearSlots);
  EXPECT_EQ(Form(thesis).thesis_spawn_behind, 4.5);
  EXPECT_FALSE(Form(thesis).stop_on_failure);

  // SPEC §2: every robot of the leader, follower and formation scenarios is speed-limited
  // (2 m/s, 4 rad/s); navigation is not (Table 5.1 is reproduced without limits).
  for (const char* name : {"leader_train", "leader_deploy", "follower_train", "follower_deploy",
                           "triangle_near_slots", "triangle_thesis"}) {
    const Scenario s = BuiltinScenario(name);
    const WorldConfig& world = s.world();
    const RobotBody& body = s.kind() == EnvKind::kFollower    ? Fol(s).follower
                            : s.kind() == EnvKind::kFormation ? Form(s).follower.follower
                                                              : world.robots[0];
    for (const RobotBody* r : {static_cast<const RobotBody*>(&world.robots[0]), &body}) {
      EXPECT_EQ(r->v_max, 2.0) << name;
      EXPECT_EQ(r->omega_max, 4.0) << name;
    }
    if (s.kind() != EnvKind::kFormation) {
      EXPECT_EQ(s.training.trainer.max_episodes, 15000) << name;
    }
  }
  // `navigation` too since SPEC §2's Dec 24, 2026 amendment: the file's robot and the env's
  // default.
  EXPECT_EQ(Nav(BuiltinScenario("navigation")).world.robots[0].v_max, 2.0);
  EXPECT_EQ(Nav(BuiltinScenario("navigation")).world.robots[0].omega_max, 4.0);
  EXPECT_EQ(NavigationConfig{}.world.robots[0].v_max, 2.0);
  EXPECT_EQ(NavigationConfig{}.world.robots[0].omega_max, 4.0);

  const Scenario dense = BuiltinScenario("dense_moving");
  int moving = 0;
  for (const ObstacleConfig& o : Lead(dense).world.obstacles)
    moving += o.motion != ObstacleMotion::kStatic;
  EXPECT_GE(moving, 10);
  EXPECT_GT(static_cast<int>(Lead(dense).world.obstacles.size()),
            Lead(dense).world.sensor.max_rows);
  int boxes = 0;
  const Scenario corridor = BuiltinScenario("corridor_boxes");
  for (const ObstacleConfig& o : Lead(corridor).world.obstacles)
    boxes += o.shape == ObstacleShape::kBox;
  EXPECT_EQ(boxes, 5);
}

// Two leader configs, compared through their emitted text (which writes every key).
std::string ConfigText(Scenario s) {
  s.name = "x";
  s.description.clear();
  s.evaluation = {};
  return EmitScenario(s);
}

TEST(ScenarioFilesTest, LeaderDeployDiffersFromTrainExactlyAsSpec5) {
  const Scenario train = BuiltinScenario("leader_train");
  Scenario deploy = BuiltinScenario("leader_deploy");
  EXPECT_EQ(deploy.kind(), EnvKind::kLeader);
  EXPECT_EQ(deploy.evaluation.episodes, 20);  // Table 5.2
  std::vector<ObstacleConfig>& obstacles = Lead(deploy).world.obstacles;
  ASSERT_EQ(obstacles.size(), 4u);
  // Obstacle 1 at 0.75 m/s (was 0.50), obstacle 3 removed.
  EXPECT_EQ(obstacles[0].velocity, Eigen::Vector2d(0.75, 0.0));
  EXPECT_EQ(obstacles[2].center, Eigen::Vector2d(-4.0, -2.0));
  // Undo exactly those two changes: what is left must equal the training scenario.
  obstacles[0].velocity = {0.5, 0.0};
  obstacles.insert(obstacles.begin() + 2, Lead(train).world.obstacles[2]);
  EXPECT_EQ(ConfigText(deploy), ConfigText(train));
}

TEST(ScenarioFilesTest, FollowerDeployDiffersFromTrainExactlyAsSpec5) {
  const Scenario train = BuiltinScenario("follower_train");
  Scenario deploy = BuiltinScenario("follower_deploy");
  EXPECT_EQ(deploy.evaluation.episodes, 20);  // Table 5.3
  std::vector<ObstacleConfig>& obstacles = Fol(deploy).leader.world.obstacles;
  ASSERT_EQ(obstacles.size(), 5u);
  // Obstacle 2 at 0.40 m/s (was 0.25), obstacle 5 radius 0.60 (was 0.80).
  EXPECT_EQ(obstacles[1].velocity, Eigen::Vector2d(0.0, 0.40));
  EXPECT_EQ(obstacles[4].radius, 0.60);
  obstacles[1].velocity = {0.0, 0.25};
  obstacles[4].radius = 0.80;
  // And the deployment's follower shield (rlnav run and eval only), with margin 0.1 m over 1 s.
  EXPECT_TRUE(deploy.follower_shield.enabled);
  EXPECT_EQ(deploy.follower_shield.config.margin, 0.1);
  EXPECT_EQ(deploy.follower_shield.config.horizon, 1.0);
  EXPECT_FALSE(train.follower_shield.enabled);
  deploy.follower_shield = {};
  EXPECT_EQ(ConfigText(deploy), ConfigText(train));
  // The follower's own settings are inherited from the train file.
  EXPECT_EQ(Fol(deploy).max_steps, 600);
  EXPECT_EQ(Fol(deploy).slot, Eigen::Vector2d(-1.0, 0.0));
}

TEST(ScenarioFilesTest, NamesAndPaths) {
  EXPECT_EQ(ScenarioPath("navigation"), ScenarioDirectory() / "navigation.yaml");
  EXPECT_EQ(Lead(LoadScenarioByName("leader_deploy")).world.obstacles.size(), 4u);
  EXPECT_EQ(LoadScenarioByName((kScenarios / "leader_deploy.yaml").string()).name, "leader_deploy");
  try {
    ScenarioPath("no_such_scenario");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario 'no_such_scenario' (built-in: "),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("leader_train"), std::string::npos) << e.what();
  }
  // Build returns one env of either kind; only a single-agent one is an Env.
  EXPECT_EQ(Build(BuiltinScenario("triangle_thesis")).env->single_agent(), nullptr);
  EXPECT_EQ(Build(BuiltinScenario("triangle_thesis")).env->num_agents(), 2);
  EXPECT_NE(Build(BuiltinScenario("navigation")).env->single_agent(), nullptr);
  try {
    Build(BuiltinScenario("triangle_thesis")).TakeSingleAgentEnv();
    ADD_FAILURE() << "a formation was taken as a single-agent env";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env 'formation' has 2 agents"), std::string::npos)
        << e.what();
  }
}

// --- encoder, leader policy, agent and training bindings ---

TEST(ScenarioBindingsTest, LstmEncoderIsTheShippedFrozenModel) {
  const Scenario s = BuiltinScenario("leader_deploy");
  ASSERT_EQ(s.encoder.kind, EncoderSpec::Kind::kLstm);
  EXPECT_EQ(s.encoder.model, (ModelDirectory() / "encoder.rlnn").lexically_normal());
  std::unique_ptr<Env> env = BuildEnv(s);
  EXPECT_EQ(env->observation_space().size(), 6 + 16);  // Eq. 3.6 with z in R^16
  ASSERT_EQ(env->name(), "leader");
  const ResetResult r = env->Reset(4);
  // The observation's z is the frozen encoder of the env's own edge matrix.
  const auto encoder = LoadEncoder(ModelDirectory() / "encoder.rlnn");
  Eigen::VectorXd z(16);
  encoder->Encode(env->edges(0)->rows, z);
  EXPECT_EQ(r.observation.tail(16), z);
  EXPECT_GT(z.cwiseAbs().maxCoeff(), 0.0);
  // The follower sees it too: Eq. 4.18 is 10 + 16 values.
  EXPECT_EQ(BuildEnv(BuiltinScenario("follower_deploy"))->observation_space().size(), 26);
}

TEST(ScenarioBindingsTest, ModelPathsAreRelativeToTheFileThenTheShippedModels) {
  const std::filesystem::path dir = TempDir("model_paths");
  std::filesystem::copy_file(ModelDirectory() / "encoder_thesis.rlnn", dir / "mine.rlnn");
  Write(dir / "local.yaml", "env: leader\nencoder: {kind: lstm, model: mine.rlnn}\n");
  EXPECT_EQ(LoadScenario(dir / "local.yaml").encoder.model, dir / "mine.rlnn");
  // A file beside the scenario wins over a shipped model of the same name.
  std::filesystem::copy_file(ModelDirectory() / "encoder_thesis.rlnn", dir / "encoder.rlnn");
  Write(dir / "shadow.yaml", "env: leader\nencoder: {kind: lstm, model: encoder.rlnn}\n");
  EXPECT_EQ(LoadScenario(dir / "shadow.yaml").encoder.model, dir / "encoder.rlnn");
  // Saved absolute, so that the copy loads the same model from anywhere.
  const std::string text = EmitScenario(LoadScenario(dir / "local.yaml"));
  EXPECT_NE(text.find("model: " + (dir / "mine.rlnn").string()), std::string::npos) << text;
  // A shipped model is saved by its name.
  EXPECT_NE(EmitScenario(BuiltinScenario("leader_train")).find("model: encoder.rlnn"),
            std::string::npos);
}

TEST(ScenarioBindingsTest, AModelPathALaterLayerReplacesIsNeverLookedUp) {
  // The base names model files that exist nowhere; each child replaces them with its own.
  const std::filesystem::path dir = TempDir("replaced_models");
  std::filesystem::create_directories(dir / "base");
  Write(dir / "base" / "leader.yaml",
        "env: leader\nencoder: {kind: lstm, model: nowhere_encoder.rlnn}\n");
  std::filesystem::copy_file(ModelDirectory() / "encoder_thesis.rlnn", dir / "mine.rlnn");
  Write(dir / "child.yaml", "base: base/leader.yaml\nencoder: {model: mine.rlnn}\n");
  EXPECT_EQ(LoadScenario(dir / "child.yaml").encoder.model, dir / "mine.rlnn");
  // Without the replacement the base's missing file is the error, at the base's line.
  Write(dir / "plain.yaml", "base: base/leader.yaml\nconfig: {max_steps: 50}\n");
  try {
    LoadScenario(dir / "plain.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("leader.yaml:2:"), std::string::npos) << what;
    EXPECT_NE(what.find("nowhere_encoder.rlnn"), std::string::npos) << what;
  }
  // A leader_policy map replaces its base's whole, model and all.
  Write(dir / "base" / "follower.yaml",
        "env: follower\nleader_policy: {kind: model, model: nowhere_leader.policy}\n");
  Write(dir / "scripted.yaml", "base: base/follower.yaml\nleader_policy: {kind: go-to-goal}\n");
  const Scenario scripted = LoadScenario(dir / "scripted.yaml");
  EXPECT_EQ(scripted.leader_policy.kind, LeaderPolicySpec::Kind::kGoToGoal);
  EXPECT_TRUE(scripted.leader_policy.model.empty());
  // And the same relative name in two layers is the child's file.
  std::filesystem::copy_file(ModelDirectory() / "encoder_thesis.rlnn",
                             dir / "nowhere_encoder.rlnn");
  Write(dir / "same_name.yaml",
        "base: base/leader.yaml\nencoder: {kind: lstm, model: nowhere_encoder.rlnn}\n");
  EXPECT_EQ(LoadScenario(dir / "same_name.yaml").encoder.model, dir / "nowhere_encoder.rlnn");
}

// The leader of a follower scenario after `steps` steps with the follower at rest.
RobotState LeaderAfter(const std::string& policy, int steps) {
  Scenario s = ParseScenario("env: follower\nleader_policy: " + policy + "\n");
  std::unique_ptr<Env> env = BuildEnv(s);
  const Pose2 start[] = {{3.0, 0.5, 2.0}, {4.0, 0.5, 2.0}};  // leader, follower
  env->SetNextStart(start);
  env->Reset(1);
  for (int i = 0; i < steps; ++i) {
    const StepResult r = env->Step(Eigen::Vector2d::Zero());
    if (r.terminated || r.truncated) break;
  }
  return env->world()->robot_state(0);
}

TEST(ScenarioBindingsTest, LeaderPolicyKindsDriveTheLeader) {
  // Open loop: a constant full forward force from rest along theta = 2 for 1 s covers ~0.5 m.
  const RobotState constant = LeaderAfter("{kind: constant, action: [1, 0]}", 10);
  EXPECT_NEAR(std::hypot(constant.x - 3.0, constant.y - 0.5), 0.5, 0.06);
  EXPECT_NEAR(constant.theta, 2.0, 1e-9);
  // The controllers turn towards the goal at the origin and close in on it.
  for (const char* kind : {"{kind: go-to-goal}", "{kind: apf}"}) {
    SCOPED_TRACE(kind);
    const RobotState s = LeaderAfter(kind, 100);
    EXPECT_LT(std::hypot(s.x, s.y), 1.0);
  }
  // A model leader acts as its policy file: this one always outputs [tanh(0.5), 0], so the leader
  // moves exactly as a constant leader with that action.
  const std::filesystem::path file = LeaderPolicyFile();
  std::unique_ptr<agents::ActorPolicy> policy = agents::LoadPolicy(file);
  Eigen::VectorXd obs = Eigen::VectorXd::LinSpaced(21, -2.0, 3.0), action(2);
  policy->Act(PolicyInput{obs, nullptr}, action);
  EXPECT_NEAR(action[0], std::tanh(0.5), 1e-6);
  EXPECT_EQ(action[1], 0.0);
  char text[96];
  std::snprintf(text, sizeof text, "{kind: constant, action: [%.17g, 0]}", action[0]);
  const RobotState model = LeaderAfter("{kind: model, model: " + file.string() + "}", 20);
  const RobotState same = LeaderAfter(text, 20);
  EXPECT_EQ(model.x, same.x);
  EXPECT_EQ(model.y, same.y);
  EXPECT_GT(std::hypot(model.x - 3.0, model.y - 0.5), 0.5);  // it moved: 2 s at ~0.46 m/s^2
}

TEST(ScenarioBindingsTest, TrainerConfigForUsesTheFileThenTable44) {
  const Scenario nav = ParseScenario("env: navigation\ntraining: {batch_size: 64, seed: 9}\n");
  EXPECT_EQ(TrainerConfigFor(nav, "sac").stop_score, 505.0);  // Table 4.4
  EXPECT_EQ(TrainerConfigFor(nav, "td3").stop_score, 495.0);
  EXPECT_EQ(TrainerConfigFor(nav, "ddpg").average_window, 50);
  EXPECT_EQ(TrainerConfigFor(nav, "sac").average_window, 100);
  EXPECT_EQ(TrainerConfigFor(nav, "sac").batch_size, 64);
  EXPECT_EQ(TrainerConfigFor(nav, "sac").seed, 9u);
  EXPECT_EQ(TrainerConfigFor(ParseScenario("env: leader\n"), "sac").stop_score, 1600.0);
  EXPECT_EQ(TrainerConfigFor(ParseScenario("env: follower\n"), "sac").stop_score, 4200.0);
  const Scenario set =
      ParseScenario("env: leader\ntraining: {stop_score: 10, average_window: 7}\n");
  EXPECT_EQ(TrainerConfigFor(set, "td3").stop_score, 10.0);
  EXPECT_EQ(TrainerConfigFor(set, "td3").average_window, 7);
  EXPECT_THROW(TrainerConfigFor(nav, "ppo"), std::invalid_argument);
}

// What `rlnav train --resume` compares: the task and the training dynamics, not the name, the
// evaluation protocol or the limits that only end or checkpoint a run.
TEST(ScenarioBindingsTest, TrainingScenarioTextChangesWithTheTaskOnly) {
  const std::string base = "env: navigation\n";
  const auto text = [&](const std::string& extra, std::string_view algorithm = "sac") {
    return TrainingScenarioText(ParseScenario(base + extra, "a.yaml"), algorithm);
  };
  const std::string plain = text("");
  EXPECT_NE(plain.find("success: 500"), std::string::npos) << plain;  // the reward is in it
  for (const char* same :
       {"name: other\ndescription: renamed\n", "evaluation: {episodes: 3, seed: 9}\n",
        "training: {max_episodes: 3, max_wall_seconds: 60, checkpoint_every: 7, "
        "checkpoint_replay: false, update_threads: 2, seed: 5, stop_score: 10}\n",
        "agent: {td3: {actor_learning_rate: 0.5}}\n"}) {
    EXPECT_EQ(text(same), plain) << same;
  }
  for (const char* other : {"config: {reward: {success: 600}}\n", "training: {batch_size: 64}\n",
                            "agent: {sac: {actor_learning_rate: 0.5}}\n",
                            "config: {world: {workspace: {half_extent: [3, 3]}}}\n"}) {
    EXPECT_NE(text(other), plain) << other;
  }
  EXPECT_NE(text("", "td3"), plain);  // --algo
  // The text is a scenario: it loads back as one.
  EXPECT_EQ(TrainingScenarioText(ParseScenario(plain, "t.yaml"), "sac"), plain);
}

// An episode record's env must be an env kind (ReadEpisodeRecord): eval's list is this one.
TEST(ScenarioBindingsTest, EveryEnvKindIsARecordEnvName) {
  const std::vector<std::string_view> names(kRecordEnvNames.begin(), kRecordEnvNames.end());
  std::vector<std::string_view> kinds;
  for (EnvKind kind :
       {EnvKind::kNavigation, EnvKind::kLeader, EnvKind::kFollower, EnvKind::kFormation})
    kinds.push_back(ToString(kind));
  EXPECT_EQ(names, kinds);
}

TEST(ScenarioBindingsTest, BuiltinTrainingSettingsAreTheThesisTables) {
  const Scenario nav = BuiltinScenario("navigation");
  EXPECT_EQ(nav.agent.algorithm, "sac");
  for (const auto* c : {&nav.agent.configs.sac.hidden, &nav.agent.configs.td3.hidden,
                        &nav.agent.configs.ddpg.hidden})
    EXPECT_EQ(*c, (std::vector<int>{128, 128, 128}));  // Table 4.3
  EXPECT_EQ(nav.agent.configs.sac.actor_learning_rate, 1e-4);
  EXPECT_EQ(nav.agent.configs.td3.critic_learning_rate, 1e-3);
  EXPECT_EQ(nav.agent.configs.td3.policy_delay, 2);
  EXPECT_EQ(nav.training.trainer.batch_size, 512);
  EXPECT_EQ(nav.training.trainer.replay_capacity, 1'000'000);
  EXPECT_EQ(TrainerConfigFor(nav, "sac").stop_score, 505.0);
  EXPECT_EQ(TrainerConfigFor(BuiltinScenario("leader_deploy"), "sac").stop_score, 1600.0);
  EXPECT_EQ(TrainerConfigFor(BuiltinScenario("follower_train"), "sac").stop_score, 4200.0);
}

// --- encoder dataset files ---

TEST(EncoderDatasetFileTest, TheBuiltinIsTheThesisDataset) {
  EXPECT_EQ(BuiltinEncoderDatasetNames(), std::vector<std::string>{"encoder_dataset"});
  const EncoderDatasetSpec spec = LoadEncoderDatasetByName("encoder_dataset");
  const CollisionDatasetConfig thesis;  // SPEC §6 / Table 4.5 defaults
  EXPECT_EQ(spec.name, "encoder_dataset");
  EXPECT_FALSE(spec.description.empty());
  EXPECT_EQ(spec.dataset.num_samples, 20000);
  EXPECT_EQ(spec.dataset.workspace_size, thesis.workspace_size);
  EXPECT_EQ(spec.dataset.max_obstacles, 10);
  EXPECT_EQ(spec.dataset.d_safe, 0.25);
  EXPECT_EQ(spec.dataset.horizon, 2.0);
  EXPECT_EQ(spec.dataset.sensor.max_rows, 10);
  // It draws the same data as the config struct it stands for.
  CollisionDatasetConfig small = spec.dataset;
  small.num_samples = 40;
  CollisionDatasetConfig reference = thesis;
  reference.num_samples = 40;
  EXPECT_EQ(GenerateCollisionDataset(small, spec.seed).inputs,
            GenerateCollisionDataset(reference, spec.seed).inputs);
  // Not a scenario.
  EXPECT_THROW(BuiltinScenario("encoder_dataset"), InputError);
}

// An unknown name lists the built-in dataset files; with none, it says where it looked (it said
// "built-in: ;" before).
TEST(EncoderDatasetFileTest, AnUnknownNameSaysWhatThereIsOrWhereItLooked) {
  try {
    LoadEncoderDatasetByName("no_such_dataset");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "unknown encoder dataset 'no_such_dataset' (built-in: encoder_dataset; or give the "
              "path of a .yaml file)");
  }
  const std::filesystem::path empty =
      std::filesystem::path(::testing::TempDir()) / "rlnav_no_datasets";
  std::filesystem::create_directories(empty);
  const char* set = std::getenv("RLNAV_SCENARIO_DIR");
  const std::string before = set != nullptr ? set : "";
  setenv("RLNAV_SCENARIO_DIR", empty.c_str(), 1);
  std::string message;
  try {
    LoadEncoderDatasetByName("encoder_dataset");
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  if (set != nullptr) {
    setenv("RLNAV_SCENARIO_DIR", before.c_str(), 1);
  } else {
    unsetenv("RLNAV_SCENARIO_DIR");
  }
  std::filesystem::remove_all(empty);
  EXPECT_EQ(message,
            "unknown encoder dataset 'encoder_dataset' (no built-in encoder dataset files "
            "in '" +
                empty.string() + "'; give the path of a .yaml file, or set RLNAV_SCENARIO_DIR)");
}

TEST(EncoderDatasetFileTest, StrictLoadingAndRoundTrip) {
  const auto error = [](const std::string& text) {
    try {
      ParseEncoderDataset(text, "d.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error("dataset: {samples: 3}\n").find("d.yaml:1:11: dataset.samples: unknown key"),
            std::string::npos)
      << error("dataset: {samples: 3}\n");
  EXPECT_NE(
      error("dataset: {max_obstacles: 11}\n")
          .find("d.yaml:1:26: dataset.max_obstacles: expected <= sensor.max_rows (10), got 11"),
      std::string::npos)
      << error("dataset: {max_obstacles: 11}\n");
  EXPECT_NE(error("dataset: {min_radius: -1}\n")
                .find("d.yaml:1:23: dataset.min_radius: expected a finite value > 0, got -1"),
            std::string::npos)
      << error("dataset: {min_radius: -1}\n");
  EXPECT_NE(error("seed: 3\n").find("d.yaml:1:1: dataset: missing required key"), std::string::npos)
      << error("seed: 3\n");
  EXPECT_NE(error("env: leader\n").find("d.yaml:1:1: env: this is a scenario key"),
            std::string::npos);
  EncoderDatasetSpec spec = ParseEncoderDataset(
      "dataset: {num_samples: 500, v_sim: 0.75, sensor: {pad_distance: 8}}\nseed: 12\n", "x.yaml");
  EXPECT_EQ(spec.name, "x");
  EXPECT_EQ(spec.seed, 12u);
  EXPECT_EQ(spec.dataset.v_sim, 0.75);
  EXPECT_EQ(spec.dataset.sensor.pad_distance, 8.0);
  const std::string text = EmitEncoderDataset(spec);
  const EncoderDatasetSpec back = ParseEncoderDataset(text, "x.yaml");
  EXPECT_EQ(EmitEncoderDataset(back), text);
  EXPECT_EQ(back.dataset.num_samples, 500);
  EXPECT_EQ(back.dataset.sensor.pad_distance, 8.0);
}

// --- defaults and inheritance ---

TEST(ScenarioTest, KeysLeftOutKeepTheStructDefaults) {
  const Scenario s = ParseScenario("env: leader\n", "dir/minimal.yaml");
  EXPECT_EQ(s.name, "minimal");  // the file's stem
  const LeaderConfig defaults;
  EXPECT_EQ(ConfigText(s), [&] {
    Scenario d;
    d.config = defaults;
    return ConfigText(d);
  }());
  EXPECT_EQ(Lead(s).world.obstacles.size(), 5u);  // LeaderConfig's default world: Table 4.7
  EXPECT_EQ(s.encoder.rows, 5);
  EXPECT_EQ(s.evaluation.episodes, 10);
  EXPECT_EQ(s.evaluation.SeedOf(3), 4u);  // seed 1 + 3

  // A partial world overrides the default world key by key: the robot and obstacles stay.
  const Scenario n = ParseScenario("env: navigation\nconfig: {world: {sensor: {range: 3}}}\n");
  EXPECT_EQ(Nav(n).world.workspace.half_extent, Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(Nav(n).world.robots.size(), 1u);
  EXPECT_EQ(Nav(n).world.sensor.range, 3.0);
}

TEST(ScenarioTest, BaseOverridesNestedKeysAndReplacesLists) {
  const std::filesystem::path dir = TempDir("inherit");
  std::filesystem::create_directories(dir / "sub");
  Write(dir / "base.yaml",
        "env: leader\n"
        "description: the base\n"
        "config:\n"
        "  max_steps: 123\n"
        "  reward: {park: 1.0, step: -2.0}\n"
        "  world:\n"
        "    sensor: {range: 4.0}\n"
        "    obstacles:\n"
        "      - {center: [1, 1], radius: 0.3}\n"
        "      - {center: [2, 2], radius: 0.4}\n"
        "encoder: {rows: 3}\n"
        "evaluation: {episodes: 2, seeds: [7, 8]}\n");
  Write(dir / "sub/derived.yaml",
        "base: ../base.yaml\n"
        "config:\n"
        "  reward: {step: -3.0}\n"
        "  world:\n"
        "    obstacles:\n"
        "      - {center: [5, 5], radius: 0.6}\n");
  const Scenario s = LoadScenario(dir / "sub/derived.yaml");
  EXPECT_EQ(s.kind(), EnvKind::kLeader);          // inherited
  EXPECT_EQ(s.name, "derived");                   // not inherited
  EXPECT_EQ(s.description, "");                   // not inherited
  EXPECT_EQ(Lead(s).max_steps, 123);              // inherited scalar
  EXPECT_EQ(Lead(s).reward.park, 1.0);            // sibling of an overridden key, kept
  EXPECT_EQ(Lead(s).reward.step, -3.0);           // nested key overridden
  EXPECT_EQ(Lead(s).reward.progress, 40.0);       // default
  EXPECT_EQ(Lead(s).world.sensor.range, 4.0);     // nested map merged
  ASSERT_EQ(Lead(s).world.obstacles.size(), 1u);  // list replaced, not appended
  EXPECT_EQ(Lead(s).world.obstacles[0].radius, 0.6);
  EXPECT_EQ(s.encoder.rows, 3);
  EXPECT_EQ(s.evaluation.SeedOf(1), 8u);
}

TEST(ScenarioTest, ErrorsNameTheFileThatHasTheValue) {
  const std::filesystem::path dir = TempDir("layers");
  Write(dir / "base.yaml",
        "env: leader\n"
        "config:\n"
        "  world:\n"
        "    obstacles:\n"
        "      - {center: [1, 1], radius: -0.3}\n");
  Write(dir / "derived.yaml", "base: base.yaml\nconfig: {max_steps: 50}\n");
  // The bad radius is only in the base file: reported there, at its line.
  EXPECT_NE(LoadError(dir / "derived.yaml")
                .find("base.yaml:5:34: config.world.obstacles[0].radius: expected"),
            std::string::npos)
      << LoadError(dir / "derived.yaml");

  // The derived file replaces the list with a bad one: reported in the derived file.
  Write(dir / "derived2.yaml",
        "base: base.yaml\n"
        "config:\n"
        "  world:\n"
        "    obstacles: [{center: [1, 1], radius: -2}]\n");
  EXPECT_NE(LoadError(dir / "derived2.yaml")
                .find("derived2.yaml:4:42: config.world.obstacles[0].radius: expected"),
            std::string::npos)
      << LoadError(dir / "derived2.yaml");

  // A bad value set by the derived file over a good base value.
  Write(dir / "good.yaml", "env: navigation\nconfig: {max_steps: 10}\n");
  Write(dir / "derived3.yaml", "base: good.yaml\nconfig:\n  max_steps: 0\n");
  EXPECT_NE(LoadError(dir / "derived3.yaml").find("derived3.yaml:3:14: config.max_steps: expected"),
            std::string::npos)
      << LoadError(dir / "derived3.yaml");

  // A syntax error inside the base is reported in the base.
  Write(dir / "broken.yaml", "env: leader\nconfig: [\n");
  Write(dir / "derived4.yaml", "base: broken.yaml\n");
  EXPECT_NE(LoadError(dir / "derived4.yaml").find("broken.yaml:3:1: YAML syntax error"),
            std::string::npos)
      << LoadError(dir / "derived4.yaml");
}

// --- malformed files ---

struct BadScenario {
  const char* name;
  std::string text;
  std::string message;  // expected substring, with file:line:column
};

class MalformedScenarioTest : public ::testing::TestWithParam<BadScenario> {};

TEST_P(MalformedScenarioTest, GivesItsSpecificMessage) {
  EXPECT_NE(ParseError(GetParam().text).find(GetParam().message), std::string::npos)
      << "got: " << ParseError(GetParam().text);
}

std::string ManyObstacles(int n) {
  std::string text = "env: leader\nconfig:\n  world:\n    obstacles:\n";
  for (int i = 0; i < n; ++i) {
    text += "      - {center: [" + std::to_string(-9.0 + 0.18 * i) + ", 5], radius: 0.05}\n";
  }
  return text;
}

// A formation of `n` slots in a row behind the leader.
std::string ManySlots(int n) {
  std::string text = "env: formation\nconfig: {slots: [";
  for (int i = 0; i < n; ++i)
    text += (i > 0 ? ", [-1, " : "[-1, ") + std::to_string(0.25 * i) + "]";
  return text + "]}\n";
}

INSTANTIATE_TEST_SUITE_P(
    Table, MalformedScenarioTest,
    ::testing::Values(
        BadScenario{
            "UnknownTopLevelKey", "env: leader\npolicy: sac\n",
            "s.yaml:2:1: policy: unknown key (expected one of: name, description, base, "
            "env, config, encoder, leader_policy, follower_shield, agent, training, evaluation)"},
        BadScenario{"UnknownNestedKey", "env: leader\nconfig:\n  reward: {parking: 1}\n",
                    "s.yaml:3:12: config.reward.parking: unknown key (expected one of: park,"},
        BadScenario{"UnknownEnv", "env: racing\n",
                    "s.yaml:1:6: env: expected one of: navigation, leader, follower, formation, "
                    "got 'racing'"},
        BadScenario{"MissingEnv", "name: x\n", "s.yaml:1:1: env: missing required key"},
        BadScenario{"WrongType", "env: leader\nconfig: {max_steps: many}\n",
                    "s.yaml:2:21: config.max_steps: expected an integer, got 'many'"},
        BadScenario{"QuotedNumber", "env: navigation\nconfig: {start_radius: \"2\"}\n",
                    "s.yaml:2:24: config.start_radius: expected a number, got a quoted string '2'"},
        BadScenario{"NegativeRadius",
                    "env: leader\nconfig:\n  world:\n    obstacles:\n"
                    "      - {center: [1, 1], radius: -0.5}\n",
                    "s.yaml:5:34: config.world.obstacles[0].radius: expected 0.001 <= value <= "
                    "10000000 (m), got -0.5"},
        BadScenario{"TooManyObstacles", ManyObstacles(kMaxScenarioObstacles + 1),
                    "s.yaml:4:5: config.world.obstacles: expected at most 100 obstacles, got "
                    "101"},
        // Issue 29: a body of 1e-300 kg m^2 passed and gave a reward of -inf; a formation of 1,000
        // followers passed and ran for minutes.
        BadScenario{
            "InertiaTiny",
            "env: navigation\nconfig:\n  world:\n    robots:\n"
            "      - {name: robot, pose: [0, 0, 0], inertia: 1e-300}\n",
            "s.yaml:5:49: config.world.robots[0].inertia: expected 1e-12 <= value <= 1000000000 "
            "(kg m^2), got 1e-300"},
        BadScenario{"FollowerRadiusHuge", "env: follower\nconfig:\n  follower: {radius: 100}\n",
                    "s.yaml:3:22: config.follower.radius: expected 0.001 <= value <= 10 (m), got "
                    "100"},
        BadScenario{"TooManySlots", ManySlots(kMaxFormationFollowers + 1),
                    "s.yaml:2:10: config.slots: expected at most 16 slots (one follower each), got "
                    "17"},
        BadScenario{"NameNotUtf8", "env: navigation\nname: \"bad\xff\xfename\"\n",
                    "s.yaml:2:7: name: expected UTF-8 text, got 'bad\\xff\\xfename' (byte 4 is "
                    "not UTF-8)"},
        BadScenario{"MissingRobot", "env: navigation\nconfig:\n  world: {robots: []}\n",
                    "s.yaml:3:11: config.world.robots: expected at least one robot, got 0"},
        BadScenario{"RobotWithoutPose",
                    "env: navigation\nconfig:\n  world:\n    robots:\n"
                    "      - {name: r}\n",
                    "s.yaml:5:9: config.world.robots[0].pose: missing required key"},
        BadScenario{"EnvRangeCheck", "env: leader\nconfig:\n  obstacle_jitter: -1\n",
                    "s.yaml:3:20: config.obstacle_jitter: expected 0 <= value <= 10 (the smaller "
                    "workspace.half_extent), got -1"},
        BadScenario{"StartRadius", "env: navigation\nconfig: {start_radius: 0.5}\n",
                    "s.yaml:2:24: config.start_radius: expected > start_min_goal_distance"},
        BadScenario{
            "FollowerBody",
            "env: follower\nleader_policy: {kind: constant, action: [0, "
            "0]}\nconfig:\n  follower: {mass: -1}\n",
            "s.yaml:4:20: config.follower.mass: expected 1e-06 <= value <= 1000000 (kg), got -1"},
        BadScenario{"FollowerLeaderPart", "env: follower\nconfig:\n  leader: {start_radius: 0}\n",
                    "s.yaml:3:26: config.leader.start_radius: expected 0 < value < 10"},
        // The leader of a follower has no step limit or reward of its own: older files list them
        // at their defaults (accepted), any other value would be ignored (refused).
        BadScenario{"FollowerLeaderMaxSteps", "env: follower\nconfig:\n  leader: {max_steps: 0}\n",
                    "s.yaml:3:23: config.leader.max_steps: key has no effect in this env (the "
                    "follower's own max_steps applies); expected it left out or 300 as older "
                    "files write it, got 0"},
        BadScenario{"FollowerLeaderReward",
                    "env: follower\nconfig:\n  leader: {reward: {park: 1, collision: -1000}}\n",
                    "s.yaml:3:27: config.leader.reward.park: key has no effect in this env (the "
                    "follower and formation envs pay no leader reward); expected it left out or "
                    "2000 as older files write it, got 1"},
        BadScenario{"FormationFollowerName",
                    "env: formation\nconfig:\n  follower: {follower: {name: f}}\n",
                    "s.yaml:3:31: config.follower.follower.name: key has no effect in this env"},
        BadScenario{"FollowerBodyPose", "env: follower\nconfig:\n  follower: {pose: [1, 0, 0]}\n",
                    "s.yaml:3:14: config.follower.pose: key has no effect in this env (the env "
                    "places the follower at every reset)"},
        BadScenario{"FormationSlotKey", "env: formation\nconfig:\n  follower: {slot: [1, 2]}\n",
                    "s.yaml:3:14: config.follower.slot: unknown key (expected one of: leader, "
                    "follower, spawn_radius, spawn_heading_spread, spawn_min_clearance, "
                    "observe_leader_acceleration, reward)"},
        BadScenario{"FormationNoSlots", "env: formation\nconfig: {slots: []}\n",
                    "s.yaml:2:10: config.slots: expected at least one"},
        BadScenario{"FormationSpawn", "env: formation\nconfig: {spawn: far}\n",
                    "s.yaml:2:17: config.spawn: expected one of: near_slots, thesis, got 'far'"},
        BadScenario{"EncoderRows", "env: leader\nencoder: {rows: 11}\n",
                    "s.yaml:2:17: encoder.rows: expected 1 <= rows <= input_rows"},
        BadScenario{"EncoderOnNavigation", "env: navigation\nencoder: {rows: 2}\n",
                    "s.yaml:2:1: encoder: key does not apply to env 'navigation'"},
        BadScenario{"LeaderPolicyOnLeader",
                    "env: leader\nleader_policy: {kind: constant, action: [0, 0]}\n",
                    "s.yaml:2:1: leader_policy: key does not apply to env 'leader'"},
        BadScenario{"LeaderPolicyAction",
                    "env: follower\nleader_policy: {kind: constant, action: [2, 0]}\n",
                    "s.yaml:2:42: leader_policy.action[0]: expected -1 <= value <= 1, got 2"},
        BadScenario{"FollowerShieldOnNavigation", "env: navigation\nfollower_shield: {}\n",
                    "s.yaml:2:1: follower_shield: key does not apply to env 'navigation' (only "
                    "follower and formation have followers)"},
        BadScenario{"FollowerShieldMargin", "env: follower\nfollower_shield: {margin: -0.5}\n",
                    "s.yaml:2:27: follower_shield.margin: expected a finite value >= 0, got -0.5"},
        BadScenario{"FollowerShieldRolloutStep",
                    "env: formation\nfollower_shield:\n  horizon: 0.5\n  rollout_dt: 0.75\n",
                    "s.yaml:4:15: follower_shield.rollout_dt: expected 0 < value <= 0.5 (horizon), "
                    "got 0.75"},
        BadScenario{"FollowerShieldKey", "env: follower\nfollower_shield: {margin: 0.1, gap: 2}\n",
                    "s.yaml:2:32: follower_shield.gap: unknown key (expected one of: enabled, "
                    "margin, horizon, rollout_dt, range, avoid_obstacles, obstacle_margin, "
                    "bound_margin, share_paths)"},
        BadScenario{"EncoderKind", "env: leader\nencoder: {kind: cnn}\n",
                    "s.yaml:2:17: encoder.kind: expected one of: nearest_rows, lstm, got 'cnn'"},
        BadScenario{"EncoderLstmRows",
                    "env: leader\nencoder: {kind: lstm, model: encoder.rlnn, rows: 3}\n",
                    "s.yaml:2:44: encoder.rows: key does not apply to encoder kind 'lstm'"},
        BadScenario{"EncoderLstmWithoutModel", "env: leader\nencoder: {kind: lstm}\n",
                    "s.yaml:2:1: encoder.model: missing required key"},
        BadScenario{
            "EncoderModelOnNearestRows", "env: leader\nencoder: {model: encoder.rlnn}\n",
            "s.yaml:2:11: encoder.model: key does not apply to encoder kind 'nearest_rows'"},
        BadScenario{"EncoderModelMissing",
                    "env: leader\nencoder: {kind: lstm, model: nowhere.rlnn}\n",
                    "s.yaml:2:30: encoder.model: no model file 'nowhere.rlnn': looked for "
                    "'nowhere.rlnn' (relative to the scenario's directory) and '"},
        BadScenario{"EncoderModelNotAnEncoder",
                    "env: leader\nencoder: {kind: lstm, model: navigation_sac.policy}\n",
                    "s.yaml:2:30: encoder.model: cannot load the encoder model '"},
        BadScenario{"LeaderPolicyKind", "env: follower\nleader_policy: {kind: teleport}\n",
                    "s.yaml:2:23: leader_policy.kind: expected one of: constant, go-to-goal, apf, "
                    "model, got 'teleport'"},
        BadScenario{"LeaderPolicyActionOnApf",
                    "env: follower\nleader_policy: {kind: apf, action: [0, 0]}\n",
                    "s.yaml:2:28: leader_policy.action: key does not apply to leader_policy kind "
                    "'apf'"},
        BadScenario{"LeaderPolicyModelWithoutFile", "env: follower\nleader_policy: {kind: model}\n",
                    "s.yaml:2:1: leader_policy.model: missing required key"},
        BadScenario{"LeaderPolicyModelOfTheWrongSize",
                    "env: follower\nleader_policy: {kind: model, model: navigation_sac.policy}\n",
                    "s.yaml:2:37: leader_policy.model: expected a policy for the 21-value leader "
                    "observation (Eq. 3.6 with this encoder), got one for 6"},
        BadScenario{"PartnerPolicyOutsideAFormation",
                    "env: leader\ntraining: {partner_policy: follower_sac.policy}\n",
                    "s.yaml:2:12: training.partner_policy: key does not apply to env 'leader' "
                    "(partners are the untrained followers of formation)"},
        BadScenario{"PartnerPolicyMissingFile",
                    "env: formation\ntraining: {partner_policy: no_such.policy}\n",
                    "s.yaml:2:28: training.partner_policy: "},
        BadScenario{"AgentAlgorithm", "env: leader\nagent: {algorithm: ppo}\n",
                    "s.yaml:2:20: agent.algorithm: expected one of: sac, td3, ddpg, got 'ppo'"},
        BadScenario{"AgentUnknownKey", "env: leader\nagent: {sac: {learning_rate: 1}}\n",
                    "s.yaml:2:15: agent.sac.learning_rate: unknown key (expected one of: "
                    "hidden, actor_learning_rate,"},
        BadScenario{"AgentNegativeLearningRate",
                    "env: leader\nagent: {sac: {actor_learning_rate: -1}}\n",
                    "s.yaml:2:36: agent.sac.actor_learning_rate: expected a finite value > 0, got "
                    "-1"},
        BadScenario{"AgentNoHiddenLayer", "env: leader\nagent: {td3: {hidden: []}}\n",
                    "s.yaml:2:15: agent.td3.hidden: expected at least one hidden layer, got none"},
        BadScenario{"AgentHiddenNotAnInteger", "env: leader\nagent: {td3: {hidden: [128, 1.5]}}\n",
                    "s.yaml:2:29: agent.td3.hidden[1]: expected an integer, got '1.5'"},
        BadScenario{"AgentTau", "env: leader\nagent: {ddpg: {tau: 2}}\n",
                    "s.yaml:2:21: agent.ddpg.tau: expected 0 < value <= 1, got 2"},
        BadScenario{"AgentPolicyDelay", "env: leader\nagent: {td3: {policy_delay: 0}}\n",
                    "s.yaml:2:29: agent.td3.policy_delay: expected >= 1, got 0"},
        BadScenario{"AgentNoiseSigma", "env: leader\nagent: {td3: {exploration: {sigma: -0.1}}}\n",
                    "s.yaml:2:36: agent.td3.exploration.sigma: expected a finite value > 0, got "
                    "-0.1"},
        // 0 passed the loader before and then failed when the agent was built (OU noise needs it
        // > 0).
        BadScenario{"AgentNoiseThetaZero", "env: leader\nagent: {td3: {exploration: {theta: 0}}}\n",
                    "s.yaml:2:36: agent.td3.exploration.theta: expected a finite value > 0, got 0"},
        BadScenario{"TrainingBatch", "env: leader\ntraining: {batch_size: 0}\n",
                    "s.yaml:2:24: training.batch_size: expected >= 1, got 0"},
        BadScenario{"TrainingReplaySmallerThanABatch",
                    "env: leader\ntraining: {batch_size: 512, replay_capacity: 100}\n",
                    "s.yaml:2:46: training.replay_capacity: expected >= 512, got 100"},
        BadScenario{"TrainingUnknownKey", "env: leader\ntraining: {episodes: 10}\n",
                    "s.yaml:2:12: training.episodes: unknown key (expected one of: max_episodes,"},
        BadScenario{"TrainingNegativeSeed", "env: leader\ntraining: {seed: -1}\n",
                    "s.yaml:2:18: training.seed: expected an integer >= 0, got '-1'"},
        BadScenario{"TrainingStopScore", "env: leader\ntraining: {stop_score: .nan}\n",
                    "s.yaml:2:24: training.stop_score: expected a finite value, got nan"},
        BadScenario{"EncoderDatasetFile", "dataset: {num_samples: 3}\n",
                    "s.yaml:1:1: dataset: this is an encoder dataset file, not a scenario"},
        BadScenario{"NegativeSeed", "env: leader\nevaluation: {seed: -4}\n",
                    "s.yaml:2:20: evaluation.seed: expected an integer >= 0, got '-4'"},
        BadScenario{"SeedsPerEpisode", "env: leader\nevaluation: {episodes: 3, seeds: [1, 2]}\n",
                    "s.yaml:2:27: evaluation.seeds: expected one seed per episode (episodes: 3), "
                    "got 2"},
        BadScenario{"StartOutside",
                    "env: navigation\nevaluation:\n  episodes: 1\n  starts: [[3, 0, 0]]\n",
                    "s.yaml:4:12: evaluation.starts[0]: expected a finite pose inside the "
                    "workspace (|x| < 2.5, |y| < 2.5), got [3, 0, 0]"},
        BadScenario{"StartsOnFollower",
                    "env: follower\nevaluation:\n  episodes: 1\n  starts: [[0, 0, 0]]\n",
                    "s.yaml:4:3: evaluation.starts: key does not apply to env 'follower'"},
        // Issue 14 items 5, 6, 8: nonsense that loaded and misbehaved at run time.
        BadScenario{"RewardNan", "env: navigation\nconfig:\n  reward: {success: .nan}\n",
                    "s.yaml:3:21: config.reward.success: expected a finite value, got nan"},
        BadScenario{"RewardInfinite", "env: leader\nconfig:\n  reward: {step: -.inf}\n",
                    "s.yaml:3:18: config.reward.step: expected a finite value, got -inf"},
        BadScenario{"NegativeGoalTolerance",
                    "env: navigation\nconfig:\n  reward: {goal_tolerance: -0.1}\n",
                    "s.yaml:3:28: config.reward.goal_tolerance: expected a finite value > 0, got "
                    "-0.1"},
        BadScenario{
            "FollowerSlotTolerance", "env: follower\nconfig:\n  reward: {slot_tolerance: 0}\n",
            "s.yaml:3:28: config.reward.slot_tolerance: expected a finite value > 0, got 0"},
        BadScenario{"StartRadiusBeyondTheWorkspace",
                    "env: navigation\nconfig: {start_radius: 100}\n",
                    "s.yaml:2:24: config.start_radius: expected 0 < value < 2.5 (the smaller "
                    "workspace.half_extent: starts are drawn in this disc), got 100"},
        BadScenario{"StartRadiusInfinite", "env: leader\nconfig: {start_radius: .inf}\n",
                    "s.yaml:2:24: config.start_radius: expected 0 < value < 10 (the smaller "
                    "workspace.half_extent: starts are drawn in this disc), got inf"},
        BadScenario{"ObstacleJitterInfinite", "env: leader\nconfig: {obstacle_jitter: .inf}\n",
                    "s.yaml:2:27: config.obstacle_jitter: expected 0 <= value <= 10 (the smaller "
                    "workspace.half_extent), got inf"},
        BadScenario{"SpawnRadiusNan", "env: follower\nconfig: {spawn_radius: .nan}\n",
                    "s.yaml:2:24: config.spawn_radius: expected 0 <= value <= 10 (the smaller "
                    "workspace.half_extent), got nan"},
        BadScenario{"FormationSlotNan", "env: formation\nconfig: {slots: [[-1, .nan]]}\n",
                    "s.yaml:2:23: config.slots[0][1]: expected a finite value, got nan"},
        BadScenario{"MaxStepsHuge", "env: navigation\nconfig: {max_steps: 2000000000}\n",
                    "s.yaml:2:21: config.max_steps: expected <= 100000, got 2000000000"},
        BadScenario{
            "ControlDtHuge", "env: navigation\nconfig:\n  world: {physics: {control_dt: 1e6}}\n",
            "s.yaml:3:33: config.world.physics.control_dt: expected 0.0001 <= value <= 1 (s), "
            "got 1000000"},
        BadScenario{"SubstepsHuge",
                    "env: navigation\nconfig:\n  world: {physics: {substeps: 100000000}}\n",
                    "s.yaml:3:31: config.world.physics.substeps: expected <= 1000, got "
                    "100000000"},
        BadScenario{"SensorRowsHuge",
                    "env: navigation\nconfig:\n  world: {sensor: {max_rows: 100000000}}\n",
                    "s.yaml:3:30: config.world.sensor.max_rows: expected <= 100, got "
                    "100000000"},
        BadScenario{"TooManyEvaluationEpisodes", "env: navigation\nevaluation: {episodes: 20000}\n",
                    "s.yaml:2:24: evaluation.episodes: expected <= 10000, got 20000"},
        BadScenario{"HiddenLayerHuge", "env: leader\nagent: {sac: {hidden: [100000000]}}\n",
                    "s.yaml:2:24: agent.sac.hidden[0]: expected <= 4096, got 100000000"},
        BadScenario{"TooManyTrainingEpisodes", "env: leader\ntraining: {max_episodes: 2000000}\n",
                    "s.yaml:2:26: training.max_episodes: expected <= 1000000, got 2000000"},
        BadScenario{"TooManyTrainerEvaluationEpisodes",
                    "env: leader\ntraining: {eval_episodes: 10001}\n",
                    "s.yaml:2:27: training.eval_episodes: expected <= 10000, got 10001"},
        BadScenario{"WorkspaceHuge",
                    "env: navigation\nconfig:\n  world: {workspace: {half_extent: [5, 1e9]}}\n",
                    "s.yaml:3:40: config.world.workspace.half_extent[1]: expected 0 < value <= "
                    "1000000 (m), got 1000000000"},
        BadScenario{"UpdateThreads", "env: leader\ntraining: {update_threads: 3}\n",
                    "s.yaml:2:28: training.update_threads: expected <= 2, got 3"},
        BadScenario{"NStep", "env: leader\ntraining: {n_step: 0}\n",
                    "s.yaml:2:20: training.n_step: expected >= 1, got 0"},
        BadScenario{"CurriculumOnAFollower", "env: follower\ntraining: {curriculum_episodes: 10}\n",
                    "s.yaml:2:33: training.curriculum_episodes: the start curriculum is for env "
                    "'leader', this scenario's env is 'follower'"},
        BadScenario{
            "CurriculumBeyondTheStartDisc",
            "env: leader\ntraining: {curriculum_episodes: 10, curriculum_start_radius: 9.5}\n",
            "training.curriculum_start_radius: expected in (config.start_min_goal_distance, "
            "config.start_radius] = (1, 9] while curriculum_episodes > 0, got 9.5"},
        BadScenario{"CurriculumEpisodes", "env: leader\ntraining: {curriculum_episodes: -1}\n",
                    "s.yaml:2:33: training.curriculum_episodes: expected >= 0, got -1"},
        BadScenario{"CurriculumStartRadius",
                    "env: leader\ntraining: {curriculum_start_radius: .nan}\n",
                    "s.yaml:2:37: training.curriculum_start_radius: expected a finite value > 0, "
                    "got nan"},
        BadScenario{"StartInsideAnObstacle",
                    "env: navigation\nconfig:\n  world:\n    obstacles: [{center: [1, 0], radius: "
                    "0.5}]\nevaluation:\n  episodes: 1\n  starts: [[1.2, 0, 0]]\n",
                    "s.yaml:7:12: evaluation.starts[0]: expected a start clear of the obstacles, "
                    "got [1.2, 0, 0], which overlaps obstacles[0] at t = 0 (robot radius 0.1 m)"},
        BadScenario{"StartInsideARotatedBox",
                    "env: leader\nconfig:\n  world:\n    obstacles: [{shape: box, center: [3, 3], "
                    "size: [2, 0.2], yaw: 0.7853981634}]\nevaluation:\n  episodes: 1\n  starts: "
                    "[[3.6, 3.6, 0]]\n",
                    "evaluation.starts[0]: expected a start clear of the obstacles, got [3.6, 3.6, "
                    "0], which overlaps obstacles[0]"},
        BadScenario{"TopLevelList", "- env: leader\n",
                    "s.yaml:1:1: expected a map (a scenario file), got a list of 1 item"},
        BadScenario{"BaseNotAString", "base: [a]\nenv: leader\n",
                    "s.yaml:1:1: base: expected a string, got a list of 1 item"}),
    [](const ::testing::TestParamInfo<BadScenario>& info) { return std::string(info.param.name); });

TEST(MalformedScenarioFilesTest, UnreadableFileBadBaseAndCycles) {
  const std::filesystem::path dir = TempDir("bad_files");
  EXPECT_NE(LoadError(dir / "missing.yaml").find("missing.yaml: cannot read file"),
            std::string::npos)
      << LoadError(dir / "missing.yaml");
  // Unreadable even for root (CI runs as root, so a chmod 000 file would still be read).
  std::filesystem::create_directories(dir / "folder.yaml");
  EXPECT_NE(LoadError(dir / "folder.yaml").find("folder.yaml: cannot read file: is a directory"),
            std::string::npos)
      << LoadError(dir / "folder.yaml");

  Write(dir / "bad_base.yaml", "env: leader\nbase: nowhere.yaml\n");
  EXPECT_NE(LoadError(dir / "bad_base.yaml")
                .find("bad_base.yaml:2:7: base: cannot read base scenario: " +
                      (dir / "nowhere.yaml").lexically_normal().string() +
                      ": cannot read file: No such file or directory"),
            std::string::npos)
      << LoadError(dir / "bad_base.yaml");

  Write(dir / "a.yaml", "base: b.yaml\nenv: leader\n");
  Write(dir / "b.yaml", "base: a.yaml\n");
  EXPECT_NE(LoadError(dir / "a.yaml")
                .find("b.yaml:1:7: base: base cycle: a.yaml -> b.yaml -> "
                      "a.yaml"),
            std::string::npos)
      << LoadError(dir / "a.yaml");

  Write(dir / "self.yaml", "base: self.yaml\nenv: leader\n");
  EXPECT_NE(LoadError(dir / "self.yaml")
                .find("self.yaml:1:7: base: base cycle: self.yaml -> "
                      "self.yaml"),
            std::string::npos)
      << LoadError(dir / "self.yaml");

  Write(dir / "kind_base.yaml", "env: leader\n");
  Write(dir / "kind.yaml", "base: kind_base.yaml\nenv: navigation\n");
  EXPECT_NE(LoadError(dir / "kind.yaml")
                .find("kind.yaml:2:6: env: expected 'leader' (the env of "
                      "the base"),
            std::string::npos)
      << LoadError(dir / "kind.yaml");
}

// Issue 29: `rlnav check /dev/zero` and `base: /dev/zero` read until an allocation failed, and a
// 9 MB scenario took 710 MB. Every file of the chain is read by ReadTextFile with the YAML limit.
TEST(MalformedScenarioFilesTest, DevicesAndFilesLargerThanTheYamlLimitAreRefusedNamingThem) {
  const std::filesystem::path dir = TempDir("memory");
  // /dev/null first: read as a file it is an empty base (another error), and the assertion ends
  // the test before /dev/zero, which would be read until the memory runs out.
  Write(dir / "null_base.yaml", "base: /dev/null\nenv: leader\n");
  ASSERT_EQ(LoadError(dir / "null_base.yaml"),
            (dir / "null_base.yaml").string() +
                ":1:7: base: cannot read base scenario: /dev/null: cannot read file: is a "
                "character device, not a regular file");
  Write(dir / "zero_base.yaml", "base: /dev/zero\nenv: leader\n");
  EXPECT_EQ(LoadError(dir / "zero_base.yaml"),
            (dir / "zero_base.yaml").string() +
                ":1:7: base: cannot read base scenario: /dev/zero: cannot read file: is a "
                "character device, not a regular file");
  EXPECT_EQ(LoadError("/dev/zero"),
            "/dev/zero: cannot read file: is a character device, not a regular file");

  // A comment, so that the file would be cheap to parse if it were read: the size decides.
  const std::string nine_mb = "#" + std::string(9 * 1024 * 1024 - 2, ' ') + "\n";
  Write(dir / "big.yaml", nine_mb);
  EXPECT_EQ(LoadError(dir / "big.yaml"), (dir / "big.yaml").string() +
                                             ": 9437184 bytes, more than the 1 MiB a YAML file "
                                             "may have");
  Write(dir / "big_base.yaml", "base: big.yaml\nenv: leader\n");
  EXPECT_EQ(LoadError(dir / "big_base.yaml"),
            (dir / "big_base.yaml").string() +
                ":1:7: base: cannot read base scenario: " + (dir / "big.yaml").string() +
                ": 9437184 bytes, more than the 1 MiB a YAML file may have");
  EXPECT_NE(ParseError(nine_mb).find(
                "s.yaml: 9437184 bytes, more than the 1 MiB a YAML document may have"),
            std::string::npos);
}

// --- round trip ---

TEST(ScenarioRoundTripTest, EveryBuiltinSavesAndLoadsBack) {
  const std::filesystem::path dir = TempDir("round_trip");
  for (const std::string& name : BuiltinScenarioNames()) {
    SCOPED_TRACE(name);
    const Scenario s = BuiltinScenario(name);
    const std::string text = EmitScenario(s);
    SaveScenario(s, dir / (name + ".yaml"));
    const Scenario back = LoadScenario(dir / (name + ".yaml"));
    EXPECT_EQ(EmitScenario(back), text);
    EXPECT_EQ(back.name, s.name);
    EXPECT_EQ(back.description, s.description);
    EXPECT_EQ(back.kind(), s.kind());
    EXPECT_EQ(EmitWorldYaml(back.world()), EmitWorldYaml(s.world()));
  }
}

// Each field of each config struct, changed on its own, must survive save -> load; a field the
// emitter forgot would come back as its default and one the reader forgot would too.
struct Perturbation {
  const char* field;
  EnvKind kind;
  std::function<void(Scenario&)> apply;
};

std::vector<Perturbation> Perturbations() {
  using K = EnvKind;
  auto nav = [](auto f) { return [f](Scenario& s) { f(Nav(s)); }; };
  auto lead = [](auto f) { return [f](Scenario& s) { f(Lead(s)); }; };
  auto fol = [](auto f) { return [f](Scenario& s) { f(Fol(s)); }; };
  auto form = [](auto f) { return [f](Scenario& s) { f(Form(s)); }; };
  std::vector<Perturbation> p = {
      {"navigation.max_steps", K::kNavigation, nav([](NavigationConfig& c) { c.max_steps = 77; })},
      {"navigation.start_radius", K::kNavigation,
       nav([](NavigationConfig& c) { c.start_radius = 1.75; })},
      {"navigation.start_min_goal_distance", K::kNavigation,
       nav([](NavigationConfig& c) { c.start_min_goal_distance = 0.3; })},
      {"navigation.world", K::kNavigation,
       nav([](NavigationConfig& c) { c.world.physics.obstacle_substep_sync = true; })},
      {"leader.max_steps", K::kLeader, lead([](LeaderConfig& c) { c.max_steps = 301; })},
      {"leader.start_radius", K::kLeader, lead([](LeaderConfig& c) { c.start_radius = 8.5; })},
      {"leader.start_min_goal_distance", K::kLeader,
       lead([](LeaderConfig& c) { c.start_min_goal_distance = 1.5; })},
      {"leader.start_min_clearance", K::kLeader,
       lead([](LeaderConfig& c) { c.start_min_clearance = 0.25; })},
      {"leader.obstacle_jitter", K::kLeader,
       lead([](LeaderConfig& c) { c.obstacle_jitter = 0.1; })},
      {"leader.world", K::kLeader, lead([](LeaderConfig& c) { c.world.obstacles.pop_back(); })},
      {"follower.slot", K::kFollower, fol([](FollowerConfig& c) {
         c.slot = {-1.5, 0.25};
       })},
      {"follower.max_steps", K::kFollower, fol([](FollowerConfig& c) { c.max_steps = 601; })},
      {"follower.spawn_radius", K::kFollower, fol([](FollowerConfig& c) { c.spawn_radius = 1.5; })},
      {"follower.spawn_heading_spread", K::kFollower,
       fol([](FollowerConfig& c) { c.spawn_heading_spread = 0.5; })},
      {"follower.spawn_min_clearance", K::kFollower,
       fol([](FollowerConfig& c) { c.spawn_min_clearance = 0.4; })},
      {"follower.follower", K::kFollower, fol([](FollowerConfig& c) { c.follower.mass = 1.25; })},
      {"follower.leader", K::kFollower,
       fol([](FollowerConfig& c) { c.leader.start_min_clearance = 0.25; })},
      {"follower.leader.reward", K::kFollower,
       fol([](FollowerConfig& c) { c.leader.reward.collision_distance = 0.2; })},
      {"follower.slot_choices", K::kFollower, fol([](FollowerConfig& c) {
         c.slot_choices = {{-1.0, 0.75}, {-1.0, -0.75}};
       })},
      {"follower.follower_name", K::kFollower,
       fol([](FollowerConfig& c) { c.follower_name = "tracker"; })},
      {"formation.slots", K::kFormation, form([](FormationConfig& c) {
         c.slots.push_back({-2.0, 0.0});
       })},
      {"formation.spawn", K::kFormation,
       form([](FormationConfig& c) { c.spawn = FormationSpawn::kThesis; })},
      {"formation.thesis_spawn_behind", K::kFormation,
       form([](FormationConfig& c) { c.thesis_spawn_behind = 4.0; })},
      {"formation.thesis_spawn_heading_spread", K::kFormation,
       form([](FormationConfig& c) { c.thesis_spawn_heading_spread = 0.2; })},
      {"formation.stop_on_failure", K::kFormation,
       form([](FormationConfig& c) { c.stop_on_failure = true; })},
      {"formation.thesis_spawn_spacing", K::kFormation,
       form([](FormationConfig& c) { c.thesis_spawn_spacing = 0.8; })},
      {"formation.max_steps", K::kFormation, form([](FormationConfig& c) { c.max_steps = 500; })},
      {"formation.leader_wait_max_steps", K::kFormation,
       form([](FormationConfig& c) { c.leader_wait_max_steps = 150; })},
      {"formation.leader_wait_slot_error", K::kFormation,
       form([](FormationConfig& c) { c.leader_wait_slot_error = 0.3; })},
      {"formation.leader_agent", K::kFormation,
       form([](FormationConfig& c) { c.leader_agent = true; })},
      {"formation.leader_reward", K::kFormation,
       form([](FormationConfig& c) { c.leader_reward.park = 1500.0; })},
      {"formation.follower", K::kFormation,
       form([](FormationConfig& c) { c.follower.spawn_radius = 1.0; })},
      {"encoder.rows", K::kLeader, [](Scenario& s) { s.encoder.rows = 2; }},
      {"encoder.scale", K::kLeader, [](Scenario& s) { s.encoder.scale = 2.5; }},
      {"leader_policy.hold_steps", K::kFollower,
       [](Scenario& s) { s.leader_policy.hold_steps = 30; }},
      {"leader_policy.action", K::kFollower,
       [](Scenario& s) {
         s.leader_policy.action = {0.25, -0.5};
       }},
      {"evaluation.episodes", K::kLeader, [](Scenario& s) { s.evaluation.episodes = 3; }},
      {"evaluation.seed", K::kLeader, [](Scenario& s) { s.evaluation.seed = 18446744073709551u; }},
      {"evaluation.seeds", K::kLeader,
       [](Scenario& s) { s.evaluation.seeds = std::vector<std::uint64_t>(10, 9u); }},
      {"evaluation.starts", K::kNavigation,
       [](Scenario& s) {
         s.evaluation.starts = std::vector<Pose2>(10, Pose2{0.1, 1.0 / 3, -2});
       }},
  };
  // The LSTM encoder and the leader policies (a model leader: a policy file written here).
  p.push_back({"encoder.lstm", K::kLeader, [](Scenario& s) {
                 s.encoder.kind = EncoderSpec::Kind::kLstm;
                 s.encoder.model = ModelDirectory() / "encoder_thesis.rlnn";
               }});
  p.push_back({"leader_policy.go-to-goal", K::kFollower,
               [](Scenario& s) { s.leader_policy.kind = LeaderPolicySpec::Kind::kGoToGoal; }});
  p.push_back({"leader_policy.apf", K::kFollower,
               [](Scenario& s) { s.leader_policy.kind = LeaderPolicySpec::Kind::kApf; }});
  p.push_back({"leader_policy.model", K::kFollower, [](Scenario& s) {
                 s.leader_policy.kind = LeaderPolicySpec::Kind::kModel;
                 s.leader_policy.model = LeaderPolicyFile();
               }});
  // The follower shield: on with its defaults, and each of its values changed.
  p.push_back(
      {"follower_shield", K::kFollower, [](Scenario& s) { s.follower_shield.enabled = true; }});
  for (double agents::ContactShieldConfig::*m :
       {&agents::ContactShieldConfig::margin, &agents::ContactShieldConfig::horizon,
        &agents::ContactShieldConfig::rollout_dt, &agents::ContactShieldConfig::range,
        &agents::ContactShieldConfig::obstacle_margin,
        &agents::ContactShieldConfig::bound_margin}) {
    p.push_back({"follower_shield.value", K::kFormation, [m](Scenario& s) {
                   s.follower_shield.enabled = true;
                   s.follower_shield.config.*m *= 0.75;
                 }});
  }
  p.push_back({"follower_shield.share_paths", K::kFormation, [](Scenario& s) {
                 s.follower_shield.enabled = true;
                 s.follower_shield.share_paths = false;
               }});
  p.push_back({"follower_shield.avoid_obstacles", K::kFollower, [](Scenario& s) {
                 s.follower_shield.enabled = true;
                 s.follower_shield.config.avoid_obstacles = false;
               }});
  // The agent's and the trainer's keys: a changed value of each field on its own.
  const auto changed = [](double v) { return v == 0.0 ? 0.25 : 0.5 * v; };
  p.push_back({"agent.algorithm", K::kLeader, [](Scenario& s) { s.agent.algorithm = "td3"; }});
  p.push_back({"agent.sac.hidden", K::kLeader, [](Scenario& s) {
                 s.agent.configs.sac.hidden = {64, 32};
               }});
  p.push_back(
      {"agent.td3.hidden", K::kLeader, [](Scenario& s) { s.agent.configs.td3.hidden = {16}; }});
  p.push_back({"agent.ddpg.hidden", K::kLeader, [](Scenario& s) {
                 s.agent.configs.ddpg.hidden = {128, 128};
               }});
  p.push_back({"agent.td3.policy_delay", K::kLeader,
               [](Scenario& s) { s.agent.configs.td3.policy_delay = 3; }});
  for (double agents::SacConfig::*m : std::initializer_list<double agents::SacConfig::*>{
           &agents::SacConfig::actor_learning_rate, &agents::SacConfig::critic_learning_rate,
           &agents::SacConfig::gradient_threshold, &agents::SacConfig::tau,
           &agents::SacConfig::gamma, &agents::SacConfig::initial_alpha,
           &agents::SacConfig::alpha_learning_rate, &agents::SacConfig::target_entropy,
           &agents::SacConfig::log_std_min, &agents::SacConfig::log_std_max}) {
    p.push_back({"agent.sac", K::kLeader, [m, changed](Scenario& s) {
                   s.agent.configs.sac.*m = changed(s.agent.configs.sac.*m);
                 }});
  }
  for (double agents::Td3Config::*m : std::initializer_list<double agents::Td3Config::*>{
           &agents::Td3Config::actor_learning_rate, &agents::Td3Config::critic_learning_rate,
           &agents::Td3Config::gradient_threshold, &agents::Td3Config::tau,
           &agents::Td3Config::gamma, &agents::Td3Config::target_noise,
           &agents::Td3Config::target_noise_clip}) {
    p.push_back({"agent.td3", K::kLeader, [m, changed](Scenario& s) {
                   s.agent.configs.td3.*m = changed(s.agent.configs.td3.*m);
                 }});
  }
  for (double agents::OrnsteinUhlenbeckConfig::*m :
       {&agents::OrnsteinUhlenbeckConfig::mean, &agents::OrnsteinUhlenbeckConfig::sigma,
        &agents::OrnsteinUhlenbeckConfig::theta, &agents::OrnsteinUhlenbeckConfig::dt}) {
    p.push_back({"agent.td3.exploration", K::kLeader, [m, changed](Scenario& s) {
                   s.agent.configs.td3.exploration.*m = changed(s.agent.configs.td3.exploration.*m);
                 }});
  }
  for (double agents::DdpgConfig::*m : std::initializer_list<double agents::DdpgConfig::*>{
           &agents::DdpgConfig::actor_learning_rate, &agents::DdpgConfig::critic_learning_rate,
           &agents::DdpgConfig::gradient_threshold, &agents::DdpgConfig::tau,
           &agents::DdpgConfig::gamma, &agents::DdpgConfig::exploration_std}) {
    p.push_back({"agent.ddpg", K::kLeader, [m, changed](Scenario& s) {
                   s.agent.configs.ddpg.*m = changed(s.agent.configs.ddpg.*m);
                 }});
  }
  for (int agents::TrainerConfig::*m :
       {&agents::TrainerConfig::max_episodes, &agents::TrainerConfig::batch_size,
        &agents::TrainerConfig::warmup_actions, &agents::TrainerConfig::update_every,
        &agents::TrainerConfig::updates_per_round, &agents::TrainerConfig::eval_every,
        &agents::TrainerConfig::eval_episodes, &agents::TrainerConfig::checkpoint_every,
        &agents::TrainerConfig::update_threads, &agents::TrainerConfig::curriculum_episodes,
        &agents::TrainerConfig::n_step}) {
    p.push_back({"training", K::kLeader, [m](Scenario& s) { s.training.trainer.*m += 1; }});
  }
  p.push_back({"training.checkpoint_replay", K::kLeader,
               [](Scenario& s) { s.training.trainer.checkpoint_replay = false; }});
  p.push_back({"training.curriculum_start_radius", K::kLeader,
               [](Scenario& s) { s.training.trainer.curriculum_start_radius = 3.5; }});
  p.push_back({"training.max_wall_seconds", K::kLeader,
               [](Scenario& s) { s.training.trainer.max_wall_seconds = 90.5; }});
  p.push_back({"training.replay_capacity", K::kLeader,
               [](Scenario& s) { s.training.trainer.replay_capacity = 4096; }});
  p.push_back({"training.seed", K::kLeader, [](Scenario& s) { s.training.trainer.seed = 7; }});
  p.push_back(
      {"training.eval_seed", K::kLeader, [](Scenario& s) { s.training.trainer.eval_seed = 8; }});
  p.push_back(
      {"training.stop_score", K::kLeader, [](Scenario& s) { s.training.stop_score = 1650.5; }});
  p.push_back(
      {"training.average_window", K::kLeader, [](Scenario& s) { s.training.average_window = 20; }});
  p.push_back({"training.update_after", K::kLeader,
               [](Scenario& s) { s.training.trainer.update_after = 4000; }});
  p.push_back({"training.partner_policy", K::kFormation, [](Scenario& s) {
                 s.training.partner_policy = ModelDirectory() / "follower_sac.policy";
               }});
  // Every reward weight, through pointers to the reward structs' doubles.
  for (double NavigationReward::*m :
       {&NavigationReward::success, &NavigationReward::goal_tolerance, &NavigationReward::boundary,
        &NavigationReward::progress, &NavigationReward::distance, &NavigationReward::velocity,
        &NavigationReward::angular}) {
    p.push_back(
        {"navigation.reward", K::kNavigation, [m](Scenario& s) { Nav(s).reward.*m += 0.125; }});
  }
  for (double LeaderReward::*m :
       {&LeaderReward::park, &LeaderReward::near_goal, &LeaderReward::goal_tolerance,
        &LeaderReward::park_v, &LeaderReward::park_omega, &LeaderReward::collision,
        &LeaderReward::collision_distance, &LeaderReward::progress, &LeaderReward::distance,
        &LeaderReward::velocity, &LeaderReward::angular, &LeaderReward::effort,
        // The shared ProximityReward part, as members of LeaderReward.
        static_cast<double LeaderReward::*>(&LeaderReward::proximity),
        static_cast<double LeaderReward::*>(&LeaderReward::proximity_sigma),
        static_cast<double LeaderReward::*>(&LeaderReward::proximity_range), &LeaderReward::step}) {
    p.push_back({"leader.reward", K::kLeader, [m](Scenario& s) { Lead(s).reward.*m += 0.125; }});
  }
  for (double FollowerReward::*m :
       {&FollowerReward::joint_success,
        &FollowerReward::leader_tolerance,
        &FollowerReward::slot_tolerance,
        &FollowerReward::boundary,
        &FollowerReward::relative_bound,
        &FollowerReward::collision,
        &FollowerReward::collision_distance,
        &FollowerReward::velocity_match_v,
        &FollowerReward::velocity_match_omega,
        &FollowerReward::progress,
        &FollowerReward::distance,
        &FollowerReward::lateral,
        &FollowerReward::in_zone,
        &FollowerReward::aligned,
        &FollowerReward::aligned_y,
        static_cast<double FollowerReward::*>(&FollowerReward::proximity),
        static_cast<double FollowerReward::*>(&FollowerReward::proximity_sigma),
        static_cast<double FollowerReward::*>(&FollowerReward::proximity_range),
        &FollowerReward::orientation,
        &FollowerReward::velocity,
        &FollowerReward::angular}) {
    p.push_back({"follower.reward", K::kFollower, [m](Scenario& s) { Fol(s).reward.*m += 0.125; }});
  }
  return p;
}

TEST(ScenarioRoundTripTest, EveryFieldSurvivesSaveAndLoad) {
  const std::filesystem::path dir = TempDir("fields");
  int index = 0;
  for (const Perturbation& p : Perturbations()) {
    SCOPED_TRACE(std::string(p.field) + " #" + std::to_string(index));
    Scenario base;
    base.name = "fields";
    base.config = DefaultEnvConfig(p.kind);
    Scenario changed = base;
    p.apply(changed);
    const std::string text = EmitScenario(changed);
    EXPECT_NE(text, EmitScenario(base));  // the field is written
    const std::filesystem::path file = dir / (std::to_string(index++) + ".yaml");
    SaveScenario(changed, file);
    EXPECT_EQ(EmitScenario(LoadScenario(file)), text);  // and read back
  }
  // 40 env, encoder, policy and evaluation fields, 4 encoder and leader policy kinds, 9 follower
  // shield cases, 5 agent keys by hand and 27 through pointers, 21 training keys, 7 + 16 + 21
  // reward weights.
  EXPECT_EQ(index, 40 + 4 + 5 + 9 + 27 + 21 + 7 + 16 + 21);
}

TEST(ScenarioRoundTripTest, EmitRejectsAnInvalidScenario) {
  Scenario s;
  s.name = "bad";
  Nav(s).max_steps = 0;
  try {
    EmitScenario(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "config.max_steps: expected >= 1, got 0");
  }
}

}  // namespace
}  // namespace rlnav

namespace rlnav {
namespace {

// The options added after checkpoints were written (the MATLAB defaults of DDPG) are written only
// when set: a default scenario's text, which a checkpoint stores and --resume compares, is the
// same as before they existed; a set one is written and read back.
TEST(EmitScenarioTest, KeysAddedLaterAreWrittenOnlyWhenSet) {
  Scenario s = BuiltinScenario("navigation");
  const std::string plain = EmitScenario(s);
  for (const char* key : {"l2_regularization", "gradient_threshold_per_parameter", "glorot_init",
                          "exploration_ou", "exploration_std_decay_rate"}) {
    EXPECT_EQ(plain.find(key), std::string::npos) << key;
  }
  s.agent.configs.ddpg.l2_regularization = 1e-4;
  s.agent.configs.sac.glorot_init = true;
  const std::string set = EmitScenario(s);
  EXPECT_NE(set.find("l2_regularization:"), std::string::npos) << set;
  EXPECT_NE(set.find("glorot_init: true"), std::string::npos) << set;
  const Scenario back = ParseScenario(set);
  EXPECT_EQ(back.agent.configs.ddpg.l2_regularization, 1e-4);
  EXPECT_TRUE(back.agent.configs.sac.glorot_init);
  EXPECT_FALSE(back.agent.configs.td3.glorot_init);
}

}  // namespace
}  // namespace rlnav
