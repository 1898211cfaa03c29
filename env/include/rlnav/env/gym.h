// The gym contract shared by every rlnav environment (Gymnasium's reset/step API, SPEC §5), and the
// interfaces that keep env free of neural networks: ObservationEncoder and Policy.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/edge_sensor.h"

namespace rlnav {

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

/// A single-agent environment with the Gymnasium contract. Reset without a seed continues the
/// env's own RNG; with a seed it is bit-reproducible. Step throws std::invalid_argument on an
/// action of the wrong size or with a non-finite value, and clips finite values to the action
/// space. Stepping after the episode ended without a Reset throws std::logic_error.
class Env {
 public:
  virtual ~Env() = default;

  virtual const Box& observation_space() const = 0;
  virtual const Box& action_space() const = 0;
  /// Name of the env kind: "navigation", "leader", "follower".
  virtual std::string_view name() const = 0;

  /// Starts an episode; writes into `out` (no allocation once `out` has been used).
  virtual void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) = 0;
  /// Advances one control step; writes into `out` (no allocation once `out` has been used).
  virtual void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) = 0;

  /// Convenience forms of ResetInto and StepInto that return fresh results.
  ResetResult Reset(std::optional<std::uint64_t> seed = std::nullopt);
  StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action);

  /// A new env with the same configuration and encoder, in the state after construction (its
  /// RNG unseeded-default): what VectorEnv uses to make its copies.
  virtual std::unique_ptr<Env> Clone() const = 0;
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
