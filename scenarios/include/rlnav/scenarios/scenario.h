// Scenario files: one experiment as a YAML file (keys, units, defaults and inheritance in
// docs/scenarios.md). A scenario names the env kind and holds its whole config (the env structs of
// rlnav::env, every field a key, the struct defaults for keys left out), the encoder the envs
// observe obstacles through, the leader's policy for the follower and formation envs, the agent's
// hyper-parameters and the training settings, and the evaluation protocol. Loading is strict:
// unknown keys, wrong types, missing required keys and out-of-range values are InputErrors
// "file:line:column: key.path: expected ..., got ...".
//
// The env config's keys, ranges and order are its struct's schema (its Serialize,
// rlnav/env/schema.h): the loader, the emitter and docs/scenarios.md's key tables follow it.
//
// A light header: loading, validating and writing a scenario (the rlnav::scenario_files library)
// need neither the agents nor the encoder nor the networks. Building one (rlnav/scenarios/build.h,
// the rlnav::scenarios library) does:
//
//   const Scenario s = LoadScenarioByName("leader_deploy");  // scenarios/leader_deploy.yaml
//   BuiltScenario built = Build(s);                          // built.env: the LeaderEnv
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "rlnav/agents/configs.h"
#include "rlnav/env/follower_env.h"
#include "rlnav/env/formation_env.h"
#include "rlnav/env/gym.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/env/schema.h"

namespace rlnav {

/// The env a scenario builds (SPEC §5).
enum class EnvKind { kNavigation, kLeader, kFollower, kFormation };

/// "navigation", "leader", "follower", "formation".
std::string_view ToString(EnvKind kind);

/// The most obstacles a scenario world may hold: the worlds' own limit (rlnav/env/config.h).
inline constexpr int kMaxScenarioObstacles = kMaxWorldObstacles;

/// The config of the env a scenario builds; the alternative is the env kind (EnvKind's order).
using EnvConfig = std::variant<NavigationConfig, LeaderConfig, FollowerConfig, FormationConfig>;

/// The default config of `kind` (the struct defaults: the thesis values).
EnvConfig DefaultEnvConfig(EnvKind kind);

/// The ObservationEncoder the leader, follower and formation envs map the edge matrix with.
struct EncoderSpec {
  enum class Kind {
    kNearestRows,  ///< rlnav::NearestRowsEncoder (learning-free; latent_dim = 3 * rows)
    kLstm,         ///< the trained LSTM encoder of `model` (rlnav::FrozenEncoder, latent_dim 16)
  };
  Kind kind = Kind::kNearestRows;
  int rows = 5;         ///< nearest_rows: rows kept, 1 <= rows <= world.sensor.max_rows
  double scale = 10.0;  ///< m, nearest_rows: every value is divided by this (> 0)
  /// lstm: the model file (rlnav encoder train), as resolved by ResolveModelPath
  std::filesystem::path model;

  static constexpr std::array<Choice<Kind>, 2> kKinds = {
      {{Kind::kNearestRows, "nearest_rows"}, {Kind::kLstm, "lstm"}}};

  /// rows <= world.sensor.max_rows is the scenario's rule (Validate), the world being elsewhere.
  template <class A>
  void Serialize(A* a) {
    a->VisitChoice("kind", &kind, kKinds);
    const bool lstm = kind == Kind::kLstm;
    constexpr std::string_view kSized =
        "key does not apply to encoder kind 'lstm' (its size is the model's)";
    if (a->Applies("rows", !lstm, kSized)) a->Visit("rows", &rows, IntRange::AtLeast(1));
    if (a->Applies("scale", !lstm, kSized)) a->Visit("scale", &scale, Range::Positive());
    if (a->Applies("model", lstm,
                   "key does not apply to encoder kind 'nearest_rows' (use kind: lstm)")) {
      a->VisitModel("model", &model);
      a->Require("model", model.empty());
    }
  }
};

/// The Policy that drives the leader of the follower and formation envs.
struct LeaderPolicySpec {
  enum class Kind {
    kConstant,  ///< the same action [a_F, a_T] at every step (an open-loop leader)
    kGoToGoal,  ///< rlnav::agents::GoToGoalController (default gains)
    kApf,       ///< rlnav::agents::ApfController (default gains), steering around obstacles
    kModel,     ///< a trained leader policy file (`rlnav train` on a leader scenario)
  };
  Kind kind = Kind::kConstant;
  Eigen::Vector2d action{0.0, 0.0};  ///< constant: [a_F, a_T], each in [-1, 1]
  /// model: the policy file, as resolved by ResolveModelPath
  std::filesystem::path model;
  /// Control steps the leader stands still at the start of every episode (any kind; a formation
  /// schedule, agents::HoldPolicy), 0..600.
  int hold_steps = 0;

  static constexpr std::array<Choice<Kind>, 4> kKinds = {{{Kind::kConstant, "constant"},
                                                          {Kind::kGoToGoal, "go-to-goal"},
                                                          {Kind::kApf, "apf"},
                                                          {Kind::kModel, "model"}}};

  /// A file's leader_policy map replaces the base's whole and must name its kind.
  template <class A>
  void Serialize(A* a) {
    a->Require("kind", true);
    a->VisitChoice("kind", &kind, kKinds);
    std::string why = "key does not apply to leader_policy kind '";
    for (const Choice<Kind>& c : kKinds) {
      if (c.value == kind) why += c.name;
    }
    why += "'";
    if (a->Applies("action", kind == Kind::kConstant, why)) {
      a->Require("action", true);
      a->Visit("action", &action, Range::Closed(-1.0, 1.0));
    }
    if (a->Applies("model", kind == Kind::kModel, why)) {
      a->Require("model", true);
      a->VisitModel("model", &model);
    }
    if (a->WrittenIf("hold_steps", hold_steps != 0)) {
      a->Visit("hold_steps", &hold_steps, IntRange::Between(0, 600));
    }
  }
};

/// The safety layer `rlnav run` and `rlnav eval` put around every follower agent's policy
/// (agents::ContactShield, which keeps a follower off its leader); off unless a scenario sets
/// `follower_shield`. A deployment aid: `rlnav train` and its in-training evaluations do not use
/// it, the Python envs only through rlnav.FollowerShield (rlnav.evaluate does, as `rlnav eval`),
/// and `--no-shield` turns it off for a run.
struct FollowerShieldSpec {
  bool enabled = false;
  agents::ContactShieldConfig config;  ///< margin, horizon, rollout_dt, range, obstacles
  /// A formation's followers share their planned paths (agents::ShieldBoard), so that each
  /// shield keeps off the other followers, which its observation does not show.
  bool share_paths = true;

  /// A file's follower_shield map replaces the base's whole and turns the shield on unless it
  /// sets `enabled: false`; a scenario writes the map only when the shield is on.
  template <class A>
  void Serialize(A* a) {
    if (a->WrittenIf("enabled", !enabled)) a->Visit("enabled", &enabled);
    config.Serialize(a);
    a->Visit("share_paths", &share_paths);
  }
};

/// The agent `rlnav train` trains (Section 3.3, Table 4.3): the algorithm and the hyper-parameters
/// of every algorithm (each algorithm reads its own struct).
struct AgentSpec {
  std::string algorithm = "sac";  ///< "sac", "td3" or "ddpg"
  agents::AgentConfigs configs;   ///< Table 4.3 defaults

  static constexpr std::array<std::string_view, 3> kAlgorithms = {"sac", "td3", "ddpg"};

  template <class A>
  void Serialize(A* a) {
    a->VisitChoice("algorithm", &algorithm, kAlgorithms);
    a->VisitPart("sac", &configs.sac);
    a->VisitPart("td3", &configs.td3);
    a->VisitPart("ddpg", &configs.ddpg);
    for (const auto& [key, hidden] : {std::pair{"sac.hidden", &configs.sac.hidden},
                                      std::pair{"td3.hidden", &configs.td3.hidden},
                                      std::pair{"ddpg.hidden", &configs.ddpg.hidden}}) {
      a->Rule(key, !hidden->empty(), "at least one hidden layer", "none");
    }
  }
};

/// Training management (Table 4.4) of `rlnav train`. `trainer` holds every TrainerConfig field
/// except the stop threshold and the running-average window, whose defaults depend on the
/// algorithm and the env (TrainerConfigFor); they are set here only if the file sets them.
struct TrainingSpec {
  agents::TrainerConfig trainer;      ///< stop_score and average_window ignored (below)
  std::optional<double> stop_score;   ///< evaluation mean that stops training
  std::optional<int> average_window;  ///< episodes in the running average of the log
  /// formation only: the policy file that drives the followers `rlnav train` does not train
  /// (each episode one follower learns and the others act with this frozen policy,
  /// rlnav::OneLearnerEnv), as resolved by ResolveModelPath; empty: not set (formation training
  /// then refuses to start).
  std::filesystem::path partner_policy;

  /// `kind`: the scenario's env (partner_policy is formation's only).
  template <class A>
  void Serialize(A* a, EnvKind kind) {
    trainer.Serialize(a);
    a->Visit("stop_score", &stop_score, Range::Finite());
    a->Visit("average_window", &average_window, IntRange::AtLeast(1));
    if (a->Applies("partner_policy", kind == EnvKind::kFormation,
                   "key does not apply to env '" + std::string(ToString(kind)) +
                       "' (partners are the untrained followers of formation)")) {
      a->VisitModel("partner_policy", &partner_policy);
    }
  }
};

// kMaxEvaluationEpisodes, kMaxTrainingEpisodes, kMaxReplayCapacity, kMaxHiddenSize: the
// agents' and trainer's schema (rlnav/agents/configs.h).

/// How a scenario is evaluated: `episodes` episodes, episode i reset with seed seeds[i] if
/// `seeds` is given and seed + i otherwise, and, for navigation and leader, started from
/// starts[i] if `starts` is given (Table 5.1's fixed unseen starts).
struct EvaluationSpec {
  int episodes = 10;       ///< 1..kMaxEvaluationEpisodes (Table 4.4: 10 evaluation episodes)
  std::uint64_t seed = 1;  ///< first seed when `seeds` is empty
  std::vector<std::uint64_t> seeds;  ///< empty, or one per episode
  std::vector<Pose2> starts;         ///< empty, or one per episode: [x, y, theta] in m, m, rad

  /// The reset seed of episode `episode` (0-based).
  std::uint64_t SeedOf(int episode) const;

  /// `kind`: the scenario's env (fixed starts are navigation's and leader's). Whether each start
  /// fits the world is the scenario's rule (Validate, CheckStartPose).
  template <class A>
  void Serialize(A* a, EnvKind kind) {
    a->Visit("episodes", &episodes, IntRange::Between(1, kMaxEvaluationEpisodes));
    a->Visit("seed", &seed);
    a->Visit("seeds", &seeds);
    const std::string per_episode = " (episodes: " + std::to_string(episodes) + ")";
    a->Rule("seeds", seeds.empty() || seeds.size() == static_cast<std::size_t>(episodes),
            "one seed per episode" + per_episode, static_cast<double>(seeds.size()));
    if (a->Applies("starts", kind == EnvKind::kNavigation || kind == EnvKind::kLeader,
                   "key does not apply to env '" + std::string(ToString(kind)) +
                       "' (fixed starts are for navigation and leader)")) {
      a->Visit("starts", &starts);
      a->Rule("starts", starts.empty() || starts.size() == static_cast<std::size_t>(episodes),
              "one start per episode" + per_episode, static_cast<double>(starts.size()));
    }
  }
};

/// Where the keys of a loaded scenario are in its files (opaque; see Scenario::source).
struct ScenarioSource;

/// One experiment.
struct Scenario {
  std::string name;                    ///< defaults to the file's stem
  std::string description;             ///< free text, may be empty
  EnvConfig config;                    ///< the env's config; its alternative is the env kind
  EncoderSpec encoder;                 ///< leader, follower, formation
  LeaderPolicySpec leader_policy;      ///< follower, formation
  FollowerShieldSpec follower_shield;  ///< follower, formation
  AgentSpec agent;
  TrainingSpec training;
  EvaluationSpec evaluation;
  /// The file it was loaded from (empty if built in code or parsed from text); informative only.
  std::filesystem::path file;
  /// Set by the loader: the documents of its `base:` chain, so that Build reports an error at the
  /// line of the key that holds the value. Null for a scenario made in code.
  std::shared_ptr<const ScenarioSource> source;

  EnvKind kind() const { return static_cast<EnvKind>(config.index()); }
  /// The world of the config (for follower and formation: the leader's world, to which the envs
  /// add the follower robots).
  const WorldConfig& world() const;
};

/// Throws std::invalid_argument "<key path>: <detail>" (the path as in the file, e.g.
/// "config.world.obstacles[2].radius: expected a finite value > 0, got -1") if a value is out of
/// its range: the env config against its schema (the ranges the env constructor checks), the
/// agent, training and evaluation settings. Reads no file and builds nothing; what only building
/// shows (a model file that does not load or fit, an encoder of the wrong size) Build reports.
void Validate(const Scenario& scenario);

/// Throws std::invalid_argument "expected a finite pose inside the workspace (|x| < 2.5, |y| <
/// 2.5) and clear of the obstacles, got [x, y, theta] (...)" unless a robot of radius
/// `robot_radius` can start at `pose` in `world`: strictly inside the workspace bounds and not
/// overlapping any obstacle at t = 0. What evaluation.starts and `rlnav eval --seeds` are held to.
void CheckStartPose(const WorldConfig& world, double robot_radius, const Pose2& pose);

/// Parses scenario text; `file` names it in messages, and relative paths in it (`base`) are
/// resolved against the directory of `file`.
Scenario ParseScenario(std::string_view text, std::string file = "<string>");

/// Loads the scenario file at `path`, following `base:` chains.
Scenario LoadScenario(const std::filesystem::path& path);

/// The YAML text of `scenario`: every key of its kind written explicitly (no `base`), numbers in
/// shortest round-trip form, so that ParseScenario(EmitScenario(s)) gives s back. Throws
/// std::invalid_argument if `scenario` does not pass Validate.
std::string EmitScenario(const Scenario& scenario);

/// Writes EmitScenario(scenario) to `path` atomically.
void SaveScenario(const Scenario& scenario, const std::filesystem::path& path);

/// The training settings of `scenario` for `algorithm`: training.trainer, with the stop
/// threshold and window the file sets, else SPEC §7 / Table 4.4: leader 1600, follower 4200,
/// otherwise DDPG/TD3 495 and SAC 505; window DDPG/TD3 50, SAC 100. Throws
/// std::invalid_argument for an unknown algorithm.
agents::TrainerConfig TrainerConfigFor(const Scenario& scenario, std::string_view algorithm);

/// What a training run of `scenario` with `algorithm` depends on, as canonical text: EmitScenario
/// of a copy with `algorithm` as agent.algorithm and, set to their defaults, what does not change
/// the task or the training dynamics — the name, description, evaluation and follower_shield
/// sections, the other algorithms' agent settings, and the training keys that only end or
/// checkpoint a run (max_episodes, max_wall_seconds, stop_score, checkpoint_every,
/// checkpoint_replay), update_threads (bit-identical results) and seed (Trainer::Resume checks it
/// on its own). `rlnav train` keeps it in every checkpoint and resumes only a checkpoint of the
/// same text (Trainer::SetScenario; docs/agents.md, "Checkpoint format"). Throws as EmitScenario.
std::string TrainingScenarioText(const Scenario& scenario, std::string_view algorithm);

/// Where the `model:` of an encoder or leader policy is found: an absolute path as is; a
/// relative one against `scenario_dir` if that file exists, else, for a bare file name, in
/// ModelDirectory(). Throws std::invalid_argument naming each path looked at if there is none;
/// `base_what` says what `scenario_dir` is ("the current directory" for a path a user typed).
std::filesystem::path ResolveModelPath(const std::string& model,
                                       const std::filesystem::path& scenario_dir,
                                       std::string_view base_what = "the scenario's directory");

/// The directory of the shipped models (encoder.rlnn, navigation_sac.policy, ...), looked for as
/// ScenarioDirectory() looks for the scenarios: $RLNAV_MODEL_DIR if set; else share/rlnav/models
/// of the install this library runs from (found from the running binary, so a moved install
/// works); else, for a binary inside the build tree, the source tree's models/; else the
/// configured install prefix's share/rlnav/models. If none exists, the first of these
/// (ResolveModelPath's error names them all).
std::filesystem::path ModelDirectory();

// --- named scenarios ---

/// True if the YAML file at `path` is an encoder dataset file (its top-level map has `dataset`).
bool IsEncoderDatasetFile(const std::filesystem::path& path);

/// The directory the built-in scenarios are read from, the first that exists of:
/// $RLNAV_SCENARIO_DIR if set (and then only that); share/rlnav/scenarios of the install this
/// library runs from, found from the running binary (the shared library, or the program or Python
/// extension the static library is linked into, in bin/ or lib/ beside share/), so a moved install
/// works; for a binary inside the build tree, the source tree's scenarios/; the configured install
/// prefix's share/rlnav/scenarios (a user's program linking the static library, which is not
/// installed beside it). If none exists, the first of these (ScenarioPath's error names them all).
std::filesystem::path ScenarioDirectory();

/// Names (file stems) of the built-in scenarios, sorted (encoder dataset files are not scenarios
/// and are left out: BuiltinEncoderDatasetNames).
std::vector<std::string> BuiltinScenarioNames();

/// The file of the built-in scenario `name`, e.g. "leader_deploy". Throws std::invalid_argument
/// listing the built-in names if there is none, or every place ScenarioDirectory() looked in if
/// no directory of built-in scenarios exists.
std::filesystem::path ScenarioPath(std::string_view name);

/// LoadScenario(ScenarioPath(name)).
Scenario BuiltinScenario(std::string_view name);

/// A path (anything containing '/' or ending in .yaml or .yml) is loaded as a file, anything else
/// as a built-in name: what `rlnav check SCENARIO` accepts.
Scenario LoadScenarioByName(std::string_view path_or_name);

// --- warnings ---

/// What `scenario` is valid with but most likely does not mean, one message per finding,
/// "<file>: <what>: <why>. <what to do>" (the file as loaded; else the name it was parsed as;
/// else "scenario '<name>'"). Today one rule: a navigation scenario with obstacles, whose agent
/// does not observe them (Eq. 3.5) and whose metrics do not count them ("nav.yaml: 1 obstacle:
/// the navigation env's agent does not observe obstacles ..."). Empty for every built-in
/// scenario. ParseScenario and LoadScenario print each to stderr as "warning: <message>", once
/// per load (so every command and the Python binding show them); a caller that wants them as
/// data (a Python warning, a report) takes them from here.
std::vector<std::string> ScenarioWarnings(const Scenario& scenario);

}  // namespace rlnav
