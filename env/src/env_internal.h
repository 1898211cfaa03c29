// Pieces shared by the gym environments (not installed).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/edge_sensor.h"
#include "rlnav/env/gym.h"

namespace rlnav::internal {

/// Seed of an env's RNG before its first seeded reset.
constexpr std::uint64_t kDefaultSeed = 0x5eed5eedULL;
/// Attempts to draw a valid start before giving up with std::runtime_error.
constexpr int kMaxStartAttempts = 10000;

/// The state and the step bookkeeping every rlnav env shares; each env's Impl derives from it.
struct EnvCore {
  EnvSpec spec;
  std::mt19937_64 rng{kDefaultSeed};
  std::optional<std::vector<Pose2>> next_start;  // one pose per robot, from SetNextStart
  bool over = true;                              // the episode ended (or never started)

  /// Reseeds the RNG if a seed is given (a reset without one continues the RNG).
  void Seed(std::optional<std::uint64_t> seed) {
    if (seed) rng.seed(*seed);
  }
  /// Stores `poses` for the next reset; throws std::invalid_argument unless one per robot.
  void SetNextStart(std::span<const Pose2> poses);
  /// Throws std::logic_error if the episode is over ("<env>: Step called on a finished
  /// episode; call Reset").
  void CheckRunning() const;
  /// Starts a step's Info: the env's term names, zeroed terms, the world's step count and time.
  void BeginInfo(std::span<const std::string> term_names, long step, double time, Info* info) const;
};

/// Ends a step as a numerical truncation (STYLE tier 3: never throw from the hot loop): reward 0,
/// truncated, reason kNumerical; the observation keeps its last finite value.
void EndNumerical(StepResult* out);

/// What ends an agent's episode at a step. The reason is the first that holds, in this order
/// (SPEC §5): collision, boundary and success terminate; a failed leader and the step limit
/// truncate.
struct Ending {
  bool collision = false;
  bool boundary = false;
  bool success = false;
  bool leader_failed = false;
  bool time_up = false;

  bool terminates() const { return collision || boundary || success; }
  bool truncates() const { return !terminates() && (leader_failed || time_up); }
  /// The first condition that holds, kNone if none does.
  TerminationReason reason() const;
};

/// Writes terminated, truncated and info.reason from `ending`.
void Finish(const Ending& ending, StepResult* out);

/// Throws std::invalid_argument unless `action` has `dim` finite values; returns it clipped to
/// [-1, 1].
Eigen::Vector2d CheckedAction(const Eigen::Ref<const Eigen::VectorXd>& action, const char* env);

/// Uniform point in the disc of `radius` around the origin.
Eigen::Vector2d SampleDisc(std::mt19937_64& rng, double radius);
/// Uniform angle in [-pi, pi).
double SampleAngle(std::mt19937_64& rng);
double SampleUniform(std::mt19937_64& rng, double lo, double hi);

/// Eq. 4.16: gain exp(-d^2 / 2 sigma^2) within `range`, else 0.
inline double Proximity(double d_min, double gain, double sigma, double range) {
  return d_min <= range ? gain * std::exp(-d_min * d_min / (2.0 * sigma * sigma)) : 0.0;
}

/// Copies `base` with every obstacle's start centre shifted by U(-jitter, jitter) per axis
/// (bouncing obstacles are kept inside their bounds).
void JitterObstacles(const std::vector<ObstacleConfig>& base, double jitter,
                     const WorkspaceConfig& workspace, std::mt19937_64& rng,
                     std::vector<ObstacleConfig>* out);

/// Sets `sensor`'s obstacles to `obstacles` at t = 0.
void PlaceObstacles(const std::vector<ObstacleConfig>& obstacles, EdgeSensor* sensor);

/// Smallest edge distance from `p` to the sensor's obstacles (+inf if none).
double Clearance(const EdgeSensor& sensor, const Eigen::Vector2d& p);

/// Fills `info` with the term names and a zeroed term vector.
void InitInfo(std::span<const std::string> names, Info* info);

/// A box of size n with every bound infinite, except the ranges listed (index, lo, hi).
Box ObservationBox(int n, std::initializer_list<std::tuple<int, double, double>> bounded);

}  // namespace rlnav::internal

#include "rlnav/env/follower_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/schema.h"

namespace rlnav::internal {

/// ValidateConfig(c), its message prefixed with the env's name ("leader: max_steps: ...").
template <class Config>
void CheckConfig(const Config& c, const char* env) {
  try {
    ValidateConfig(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(env) + ": " + e.what());
  }
}

/// A leader start per Section 4.2.2: uniform in the start disc, away from the goal and from the
/// obstacles of `sensor` (placed at t = 0), heading uniform.
Pose2 DrawLeaderStart(const LeaderScene& c, const EdgeSensor& sensor, std::mt19937_64& rng);
/// The same with the start disc of radius `start_radius` instead of c.start_radius (a curriculum).
Pose2 DrawLeaderStart(const LeaderScene& c, double start_radius, const EdgeSensor& sensor,
                      std::mt19937_64& rng);

/// Writes the leader observation of Eq. 3.6 for `s` and `edges` into `obs` (6 + latent values).
void LeaderObservation(const RobotState& s, const EdgeReading& edges,
                       const ObservationEncoder& encoder, Eigen::VectorXd* obs);

/// Observation box of a leader (Eq. 3.6) with a `latent`-dimensional z.
Box LeaderObservationBox(int latent);

/// Names of the leader's reward terms (Eq. 4.8), in the order of LeaderTerms: r_s, r_c, r_p, r_d,
/// r_v, r_w, r_e, r_prox, r_step.
std::span<const std::string> LeaderTermNames();

/// What the leader's reward and ending depend on after a step.
struct LeaderSituation {
  RobotState state;                   ///< the leader after the step
  double d_min = 0;                   ///< m, its obstacle clearance after the step
  double d_prev = 0;                  ///< m, its goal distance before the step (Eq. 4.11)
  Eigen::Vector2d prev_action{0, 0};  ///< the previous step's clipped action (Eq. 4.15)
  Eigen::Vector2d bound{0, 0};        ///< m, the workspace's half extent
};

/// Outcome flags of LeaderTerms.
struct LeaderOutcome {
  double d_goal = 0;       ///< m, goal distance after the step
  bool at_goal = false;    ///< d <= goal_tolerance
  bool parked = false;     ///< at_goal with |v| < park_v and |w| < park_omega: success
  bool collision = false;  ///< d_min <= collision_distance
  bool boundary = false;   ///< outside the workspace
};

/// Eq. 4.9-4.17 into `terms` (9 values, LeaderTermNames order).
LeaderOutcome LeaderTerms(const LeaderReward& r, const LeaderSituation& s, Eigen::VectorXd* terms);

/// Names of the follower's reward terms (Eq. 4.19), in the order of FollowerTerms.
std::span<const std::string> FollowerTermNames();

/// One follower's situation after a step.
struct FollowerSituation {
  RobotState leader;
  RobotState follower;
  SlotError error;           ///< current local slot error
  double leader_d_goal = 0;  ///< m
  double d_min = 0;          ///< m, follower's obstacle clearance
  bool robot_contact = false;
  double d_prev = 0;  ///< m, slot distance of the previous step
  /// The leader's (dv/dt, dw/dt) over the last step (observe_leader_acceleration)
  Eigen::Vector2d leader_acceleration{0.0, 0.0};
};

/// Outcome flags of FollowerTerms.
struct FollowerOutcome {
  bool collision = false;
  bool boundary = false;
  bool joint_success = false;
  bool in_slot = false;  ///< d_t <= slot_tolerance
};

/// Eq. 4.20-4.29 into `terms` (11 values, FollowerTermNames order).
FollowerOutcome FollowerTerms(const FollowerReward& r, const FollowerSituation& s,
                              Eigen::VectorXd* terms);

/// Eq. 4.18: [x_g,t-1, y_g,t-1, v_F, w_F, sin th_rel, cos th_rel, X_L, Y_L, v_L, w_L, z], then
/// s.leader_acceleration with `leader_acceleration` (FollowerPart::observe_leader_acceleration).
void FollowerObservation(const Eigen::Vector2d& prev_error, const FollowerSituation& s,
                         const EdgeReading& edges, const ObservationEncoder& encoder,
                         bool leader_acceleration, Eigen::VectorXd* obs);

/// Observation box of a follower with a `latent`-dimensional z (and the two acceleration values).
Box FollowerObservationBox(int latent, bool leader_acceleration);

/// The leader's (dv/dt, dw/dt) from `before` to `now` over `dt` seconds.
Eigen::Vector2d LeaderAcceleration(const RobotState& before, const RobotState& now, double dt);

/// A follower start: uniform within spawn_radius of `slot_world`, heading = leader's +- spread,
/// clear of obstacles (`sensor`) and of the robots listed in `others` (centre, radius) by
/// spawn_min_clearance, inside the workspace less that clearance. Returns nullopt after
/// `attempts` failures.
std::optional<Pose2> DrawFollowerStart(const FollowerPart& c, const Eigen::Vector2d& slot_world,
                                       double leader_theta, double follower_radius,
                                       const EdgeSensor& sensor,
                                       std::span<const Eigen::Vector3d> others, int attempts,
                                       std::mt19937_64& rng);

/// World position of `slot` (leader frame) for a leader in state `leader`.
Eigen::Vector2d SlotInWorld(const RobotState& leader, const Eigen::Vector2d& slot);

}  // namespace rlnav::internal
