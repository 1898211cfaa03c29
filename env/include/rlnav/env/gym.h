// The gym contract shared by every rlnav environment (Gymnasium's reset/step API and PettingZoo's
// parallel one, SPEC §5): the spaces, the results, EnvSpec (an env described as data), EnvBase
// (every env) and Env (a single-agent env); and the interfaces that keep env free of neural
// networks: ObservationEncoder and Policy.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/config.h"
#include "rlnav/env/edge_sensor.h"

namespace rlnav {

class World;
class Env;

/// A box-shaped space: a vector of `size()` values, each within [low, high] (may be infinite).
struct Box {
  Eigen::VectorXd low;   ///< per-element lower bound
  Eigen::VectorXd high;  ///< per-element upper bound

  /// A box of `n` elements, all within [lo, hi].
  static Box Uniform(int n, double lo, double hi);
  int size() const { return static_cast<int>(low.size()); }
  /// Shape as Gymnasium reports it: {size()}.
  std::vector<int> shape() const { return {size()}; }
  /// True if `x` has the box's size and every element is finite-or-bounded and within bounds.
  bool Contains(const Eigen::Ref<const Eigen::VectorXd>& x) const;
};

/// Why an episode ended (SPEC §5). `kNone` while it goes on.
enum class TerminationReason {
  kNone,
  kSuccess,       ///< terminated: the goal condition held
  kCollision,     ///< terminated: d_min <= the collision distance, or robot-robot contact
  kBoundary,      ///< terminated: outside the workspace (or the follower's relative bound)
  kTimeLimit,     ///< truncated: the step limit
  kLeaderFailed,  ///< truncated: the follower env's leader collided or left the workspace
  kNumerical,     ///< truncated: the physics state became non-finite
};

/// "none", "success", "collision", "boundary", "time_limit", "leader_failed", "numerical".
std::string_view ToString(TerminationReason reason);
/// Inverse of ToString; throws std::invalid_argument on an unknown name.
TerminationReason ParseTerminationReason(std::string_view name);

/// What an env reports besides the observation and reward. Preallocated by the env: reading it
/// does not allocate.
struct Info {
  /// Reward term names in the thesis's notation (e.g. "r_s", "r_c", "r_p"), fixed per env.
  std::span<const std::string> term_names;
  /// Reward term values of the last step, parallel to term_names; their sum is the reward.
  Eigen::VectorXd terms;
  double d_min = 0.0;   ///< m, smallest edge distance to an obstacle (+inf without obstacles)
  double d_goal = 0.0;  ///< m, distance to the goal (the origin, or the follower's slot)
  TerminationReason reason = TerminationReason::kNone;
  double time = 0.0;  ///< s since reset
  long step = 0;      ///< control steps since reset

  /// Value of the term called `name`; throws std::invalid_argument if there is none.
  double term(std::string_view name) const;
};

/// What Reset returns.
struct ResetResult {
  Eigen::VectorXd observation;
  Info info;
};

/// What Step returns.
struct StepResult {
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;  ///< success, collision or boundary
  bool truncated = false;   ///< step limit, leader failure or numerical failure
  Info info;
};

/// What a robot is in its env.
enum class RobotRole {
  kRobot,     ///< a lone agent (navigation)
  kLeader,    ///< the leader of a formation (an agent in `leader`, driven by the env in `follower`)
  kFollower,  ///< a follower holding a slot in its leader's frame
};

/// "robot", "leader", "follower".
std::string_view ToString(RobotRole role);
/// Inverse of ToString; throws std::invalid_argument on an unknown name.
RobotRole ParseRobotRole(std::string_view name);

/// One robot of an env's world.
struct RobotSpec {
  std::string name;  ///< the robot's name in the world ("robot", "leader", "follower_1", ...)
  RobotRole role = RobotRole::kRobot;
  /// Index of the agent this robot is (its observation, action column and Info), or -1 for a
  /// robot the env drives itself (the leader of `follower` and `formation`).
  int agent = 0;
  int leader = -1;  ///< followers: world index of the leader whose frame holds the slot
  Eigen::Vector2d slot{-1.0, 0.0};  ///< m, followers: slot offset in the leader frame
};

/// An env described as data: everything a vectoriser, a recorder, an episode runner or a language
/// binding needs to drive an env without knowing its type. Fixed when the env is built.
struct EnvSpec {
  std::string name;  ///< the env kind: "navigation", "leader", "follower", "formation"
  /// Of every agent when all agents observe alike (`agent_observation_spaces` empty); in an env
  /// whose agents differ, the followers' (see ObservationSpaceOf).
  Box observation_space;
  Box action_space;               ///< of one agent: [a_F, a_T] in [-1, 1]^2 for rlnav's envs
  std::vector<RobotSpec> robots;  ///< every robot of the world, in world order
  /// Every agent's reward term names (Info::term_names), e.g. "r_s", "r_c", "r_p"; in an env
  /// whose agents differ, the followers' (see RewardTermsOf).
  std::vector<std::string> reward_terms;
  /// One space per agent, in agent order, when the agents observe differently (a formation
  /// whose leader is an agent: Eq. 3.6 for the leader, Eq. 4.18 for the followers); empty when
  /// every agent observes `observation_space`.
  std::vector<Box> agent_observation_spaces{};
  /// One list of term names per agent, in agent order, when the agents are rewarded differently;
  /// empty when every agent's terms are `reward_terms`.
  std::vector<std::vector<std::string>> agent_reward_terms{};
  int max_steps = 0;            ///< control steps after which an episode truncates (time_limit)
  double control_period = 0.1;  ///< s of simulated time per Step (WorldConfig physics.control_dt)

  /// The robots that are agents.
  int num_agents() const;
  /// World index of agent `agent`'s robot; throws std::out_of_range if there is no such agent.
  int AgentRobot(int agent) const;
  /// True when every agent observes `observation_space` (agent_observation_spaces is empty).
  bool observations_alike() const { return agent_observation_spaces.empty(); }
  /// Agent `agent`'s observation space; throws std::out_of_range if there is no such agent.
  const Box& ObservationSpaceOf(int agent) const;
  /// Agent `agent`'s reward term names; throws std::out_of_range if there is no such agent.
  const std::vector<std::string>& RewardTermsOf(int agent) const;
};

/// What every env is, single- or multi-agent: its spec, its world and sensor readings for
/// observers, fixed start poses, and the parallel (PettingZoo-style) reset and step of all its
/// agents. A vectoriser, a recorder, an episode runner or a binding needs nothing else.
class EnvBase {
 public:
  virtual ~EnvBase() = default;

  /// The env as data; the same object for the env's lifetime.
  virtual const EnvSpec& spec() const = 0;
  std::string_view name() const { return spec().name; }
  /// Of every agent when they observe alike, else the followers' (spec().ObservationSpaceOf).
  const Box& observation_space() const { return spec().observation_space; }
  const Box& action_space() const { return spec().action_space; }  ///< per agent
  int num_agents() const { return spec().num_agents(); }

  /// The physics world, read-only (rendering and records; robot i is spec().robots[i]), or
  /// nullptr for an env without one (the default, e.g. a test double).
  virtual const World* world() const { return nullptr; }
  /// Agent `agent`'s latest edge reading: what a classical controller reads besides the
  /// observation (PolicyInput::edges). nullptr if the env keeps none for it (the default;
  /// `navigation` has no obstacles).
  virtual const EdgeReading* edges(int agent) const;
  /// The next reset starts the robots at `poses`, one per world robot in spec().robots order,
  /// instead of drawing them (obstacles are still drawn). Throws std::invalid_argument unless
  /// there is one pose per robot; the default throws std::logic_error (no fixed starts).
  virtual void SetNextStart(std::span<const Pose2> poses);
  /// The 0-based index of the training episode the next reset starts (the trainer calls it
  /// before each of its resets, and again when a resumed run replays its unfinished episode), for
  /// an env whose config has a training schedule (the leader's start curriculum,
  /// LeaderConfig::curriculum). An env that is never told, such as the trainer's evaluation env
  /// and every env of `rlnav run` and `eval`, keeps its config's own starts. The default ignores
  /// it; a clone starts untold.
  virtual void SetTrainingEpisode(long episode) { (void)episode; }

  /// Starts an episode of every agent; `out` gets one ResetResult per agent (no allocation once
  /// `out` has been used). With a seed the episode is bit-reproducible; without, the env's RNG
  /// continues.
  virtual void ResetAgentsInto(std::optional<std::uint64_t> seed,
                               std::vector<ResetResult>* out) = 0;
  /// Advances one control step: `actions` is (action size x num_agents()), column i for agent i;
  /// `out` gets one StepResult per agent. An agent that is done (terminated or truncated) keeps
  /// reporting its last observation, its flags and reason with reward 0, and its column is
  /// ignored. The episode is over once every agent is done; stepping then throws
  /// std::logic_error until the next reset. Throws std::invalid_argument for a wrong shape or a
  /// non-finite action of an agent that acts.
  virtual void StepAgentsInto(const Eigen::Ref<const Eigen::MatrixXd>& actions,
                              std::vector<StepResult>* out) = 0;

  /// Convenience forms of ResetAgentsInto and StepAgentsInto that return fresh results.
  std::vector<ResetResult> ResetAgents(std::optional<std::uint64_t> seed = std::nullopt);
  std::vector<StepResult> StepAgents(const Eigen::Ref<const Eigen::MatrixXd>& actions);

  /// A new env with the same configuration, encoder and leader policy, in the state after
  /// construction (its RNG unseeded-default): what VectorEnv and OneLearnerEnv make their
  /// copies with. Env::Clone gives the same copy typed as an Env.
  std::unique_ptr<EnvBase> Clone() const { return CloneBase(); }

  /// This env as a single-agent Env, or nullptr if it is multi-agent (a FormationEnv): how a
  /// caller that needs the Gymnasium form (a trainer, the Python `Env`) asks for it.
  virtual Env* single_agent() { return nullptr; }
  virtual const Env* single_agent() const { return nullptr; }

 protected:
  /// Clone's implementation (Env implements it with its own Clone).
  virtual std::unique_ptr<EnvBase> CloneBase() const = 0;
};

/// A single-agent environment with the Gymnasium contract. Reset without a seed continues the
/// env's own RNG; with a seed it is bit-reproducible. Step throws std::invalid_argument on an
/// action of the wrong size or with a non-finite value, and clips finite values to the action
/// space. Stepping after the episode ended without a Reset throws std::logic_error. Its spec has
/// exactly one agent; the parallel form of EnvBase is this one agent's reset and step.
class Env : public EnvBase {
 public:
  /// Starts an episode; writes into `out` (no allocation once `out` has been used).
  virtual void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) = 0;
  /// Advances one control step; writes into `out` (no allocation once `out` has been used).
  virtual void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) = 0;

  /// Convenience forms of ResetInto and StepInto that return fresh results.
  ResetResult Reset(std::optional<std::uint64_t> seed = std::nullopt);
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action);

  /// EnvBase::Clone typed as an Env (it hides EnvBase::Clone; both make the same copy).
  virtual std::unique_ptr<Env> Clone() const = 0;
  Env* single_agent() final { return this; }
  const Env* single_agent() const final { return this; }

  /// ResetInto for the one agent.
  void ResetAgentsInto(std::optional<std::uint64_t> seed, std::vector<ResetResult>* out) final;
  /// StepInto with column 0 of `actions`, which must have one column.
  void StepAgentsInto(const Eigen::Ref<const Eigen::MatrixXd>& actions,
                      std::vector<StepResult>* out) final;

 protected:
  std::unique_ptr<EnvBase> CloneBase() const final { return Clone(); }
};

/// Maps the (N_max x 3) edge matrix of SPEC §4 to a latent vector z (Eq. 3.6). Implementations
/// must be const-thread-safe: one encoder is shared by all copies of an env in a VectorEnv.
class ObservationEncoder {
 public:
  virtual ~ObservationEncoder() = default;
  /// Length of z.
  virtual int latent_dim() const = 0;
  /// Rows the encoder expects (N_max).
  virtual int input_rows() const = 0;
  /// Writes z (latent_dim values) for `edges` ((input_rows x 3), nearest last).
  virtual void Encode(const EdgeMatrix& edges, Eigen::Ref<Eigen::VectorXd> z) const = 0;
};

/// What a policy sees: the observation, and for classical controllers the raw edge reading and
/// the robot's true state.
struct PolicyInput {
  Eigen::Ref<const Eigen::VectorXd> observation;
  const EdgeReading* edges = nullptr;  ///< the robot's sensor reading, if the env has one
};

/// Maps an observation to a normalised action in [-1, 1]^2 ([a_F, a_T], Eq. 3.7).
class Policy {
 public:
  virtual ~Policy() = default;
  /// Writes the action for `input` into `action` (size 2). Called once per control step.
  virtual void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) = 0;
  /// Called at the start of every episode (controllers with memory reset it here).
  virtual void Reset() {}
};

}  // namespace rlnav
