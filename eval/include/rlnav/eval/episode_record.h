// Episode records: every robot and obstacle at every control step of one episode (t = 0 after
// reset included), with the reward and every named reward term per agent, and the episode's
// outcome. Recorded without allocating per step, written to and read from a directory of three
// CSV files that round-trip exactly (docs/records.md).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/config.h"
#include "rlnav/env/gym.h"
#include "rlnav/env/world.h"

namespace rlnav {

/// One robot at one recorded step. Row k is the state after k control steps; its action and
/// reward are those of the step that led to it (row 0: action 0, reward 0).
struct RobotSample {
  double x = 0.0;         ///< m
  double y = 0.0;         ///< m
  double theta = 0.0;     ///< rad, (-pi, pi]
  double v = 0.0;         ///< m/s, signed speed along the heading
  double omega = 0.0;     ///< rad/s
  double a_force = 0.0;   ///< normalised force action applied in the step, clipped to [-1, 1]
  double a_torque = 0.0;  ///< normalised torque action applied in the step, clipped to [-1, 1]
  double d_min = 0.0;     ///< m, smallest edge distance to an obstacle (+inf without obstacles)
  double d_goal = 0.0;    ///< m, distance to the robot's goal (the origin, or a follower's slot)
  /// m, slot position in the follower frame, forward (Eq. 3.16); NaN unless a follower
  double x_rel = 0.0;
  double y_rel = 0.0;      ///< m, slot position in the follower frame, left; NaN unless a follower
  double theta_rel = 0.0;  ///< rad, wrap(theta_L - theta_F); NaN unless a follower
  double reward = 0.0;     ///< reward of the step (sum of the terms); NaN for a non-agent robot
  /// Why this robot's episode ended, at the step it ended (and after); kNone before
  TerminationReason reason = TerminationReason::kNone;
};

/// One robot over one episode.
struct RobotTrack {
  std::string name;  ///< the robot's name in the world
  RobotRole role = RobotRole::kRobot;
  double radius = 0.1;  ///< m, collision disc
  /// True if an env reports this robot's reward (it is one of the env's agents); a scripted
  /// leader is not an agent and has no reward and no terms.
  bool agent = true;
  std::vector<std::string> term_names;  ///< reward term names, e.g. "r_s", "r_p"
  std::vector<RobotSample> samples;     ///< one per recorded step
  /// (samples.size() x term_names.size()) term values, row-major: terms[k * n + j]
  std::vector<double> terms;

  int num_terms() const { return static_cast<int>(term_names.size()); }
  /// Value of term `j` at step `k`.
  double term(int k, int j) const {
    return terms[static_cast<std::size_t>(k) * term_names.size() + static_cast<std::size_t>(j)];
  }
};

/// One obstacle at one recorded step.
struct ObstacleSample {
  Eigen::Vector2d center{0.0, 0.0};    ///< m, world frame
  Eigen::Vector2d velocity{0.0, 0.0};  ///< m/s, world frame
  double radius = 0.0;                 ///< m, circles (0 for boxes)
  Eigen::Vector2d size{0.0, 0.0};      ///< m, box width and height (0 for circles)
  double yaw = 0.0;                    ///< rad, box orientation (0 for circles)
};

/// One obstacle over one episode.
struct ObstacleTrack {
  ObstacleShape shape = ObstacleShape::kCircle;
  std::vector<ObstacleSample> samples;  ///< one per recorded step
};

/// Everything recorded about one episode. Every track has one sample per entry of `times`.
struct EpisodeRecord {
  std::string env;                          ///< env name: "navigation", "leader", "follower", ...
  std::optional<std::uint64_t> seed;        ///< seed of the reset; empty if the reset was unseeded
  double dt = 0.1;                          ///< s, control step
  Eigen::Vector2d half_extent{10.0, 10.0};  ///< m, workspace bounds
  /// Why the episode ended (kNone if it was cut short by the caller)
  TerminationReason reason = TerminationReason::kNone;
  bool success = false;                  ///< the episode's goal (all agents) was reached
  std::vector<double> times;             ///< s since reset, one per recorded step
  std::vector<RobotTrack> robots;        ///< in world order
  std::vector<ObstacleTrack> obstacles;  ///< in world order

  int num_steps() const { return static_cast<int>(times.size()); }
  /// Index of the robot called `name`, or -1.
  int FindRobot(std::string_view name) const;
};

/// Builds an EpisodeRecord step by step from an env (its world, spec and results) or from a World
/// and Infos. After Reserve(max_steps) and one episode of that length, recording further episodes
/// of the same world does not allocate (Begin reuses the buffers):
///
///   recorder.Reserve(env.spec().max_steps);
///   env.ResetAgentsInto(seed, &resets);
///   recorder.Begin(env, resets, seed);
///   while (!done) { env.StepAgentsInto(actions, &steps); recorder.Append(env, steps, actions); }
class EpisodeRecorder {
 public:
  /// Reserves room for episodes of up to `max_steps` control steps (max_steps + 1 rows).
  void Reserve(int max_steps);

  /// Starts a record of `env`'s episode right after its reset: the robots as env.spec().robots
  /// says, one ResetResult per agent. Throws std::invalid_argument if the env has no world.
  void Begin(const EnvBase& env, std::span<const ResetResult> resets,
             std::optional<std::uint64_t> seed);
  /// Records the state after one step of `env`: one StepResult per agent, `actions` as given to
  /// the env ((2 x agents); recorded clipped to [-1, 1]).
  void Append(const EnvBase& env, std::span<const StepResult> steps,
              const Eigen::Ref<const Eigen::MatrixXd>& actions);

  /// Starts a record from the state right after a reset and records row 0. `robots` has one
  /// entry per world robot (its role, the agent it is or -1, a follower's leader and slot; the
  /// names come from the world); `reset_infos` one Info per agent (its term names are copied).
  /// Throws std::invalid_argument for robots that do not fit the world or the infos.
  void Begin(const World& world, std::span<const RobotSpec> robots,
             std::span<const Info> reset_infos, std::string_view env,
             std::optional<std::uint64_t> seed);
  /// Single-agent form: robot 0 is the agent with `role`; any other robot is a non-agent.
  void Begin(const World& world, const Info& reset_info, std::string_view env,
             std::optional<std::uint64_t> seed, RobotRole role = RobotRole::kRobot);

  /// Records the state after one control step. `actions` is (2 x agents), column i the action
  /// agent i was given (clipped to [-1, 1] as the env applies it). An agent's reward is the sum of
  /// its Info's terms. The episode's reason becomes kSuccess once every agent has ended with
  /// success, else the first other reason an agent ended with.
  void Append(const World& world, std::span<const Info> infos,
              const Eigen::Ref<const Eigen::MatrixXd>& actions);
  /// Single-agent form: `action` of size 2.
  void Append(const World& world, const Info& info,
              const Eigen::Ref<const Eigen::VectorXd>& action);

  /// Overrides the episode outcome Append derives (e.g. a formation's own success flag).
  void SetOutcome(TerminationReason reason, bool success);

  const EpisodeRecord& record() const { return record_; }
  /// Moves the record out; the next Begin allocates afresh.
  EpisodeRecord Take() { return std::move(record_); }

 private:
  void Start(const World& world, std::span<const Info> reset_infos, std::string_view env,
             std::optional<std::uint64_t> seed);
  // Records the world's current state; `actions` is ignored (all zero) when `reset_row`.
  void AppendRow(const World& world, std::span<const Info> infos,
                 const Eigen::Ref<const Eigen::MatrixXd>& actions, bool reset_row);
  void ReserveTracks();

  EpisodeRecord record_;
  std::vector<RobotSpec> bindings_;
  std::vector<Info> infos_;  // Begin/Append(env, ...): the results' infos, gathered
  std::vector<TerminationReason> agent_reasons_;
  EdgeReading reading_;
  int max_steps_ = 0;
  bool outcome_set_ = false;  // SetOutcome was called in this episode
};

/// The env names a record may hold: the EnvSpec::name of every env kind.
inline constexpr std::array<std::string_view, 4> kRecordEnvNames{"navigation", "leader", "follower",
                                                                 "formation"};

/// The values ReadEpisodeRecord accepts beyond "a number" (docs/records.md, "Value checks"): far
/// beyond what an env writes, so that only a damaged or hand-made file is refused.
/// Lengths (x, y, d_min, d_goal, x_rel, y_rel, radii, sizes): |v| <= 1e7 m, ten times the largest
/// workspace half extent rlnav::Validate(WorldConfig) accepts (1e6 m).
inline constexpr double kMaxRecordLength = 1e7;
/// Speeds (v, omega, an obstacle's vx, vy): |v| <= 1e6 m/s or rad/s.
inline constexpr double kMaxRecordSpeed = 1e6;
/// An obstacle's yaw, which a world may give unwrapped: |yaw| <= 1e6 rad.
inline constexpr double kMaxRecordYaw = 1e6;
/// A step's reward and each reward term: |v| <= 1e12 (the thesis's largest term is 2500; a sum
/// over the longest episode, 10^5 steps, stays finite).
inline constexpr double kMaxRecordReward = 1e12;
/// Time since reset: 0 <= t <= 1e7 s (the longest episode is 10^5 steps of at most 1 s).
inline constexpr double kMaxRecordTime = 1e7;

/// File names inside a record directory.
inline constexpr std::string_view kEpisodeCsv = "episode.csv";
inline constexpr std::string_view kRobotsCsv = "robots.csv";
inline constexpr std::string_view kObstaclesCsv = "obstacles.csv";
/// Written beside them by `rlnav eval --observations` (each step's observation of the agent);
/// not part of the record: its readers ignore it.
inline constexpr std::string_view kObservationsCsv = "observations.csv";

/// The text of a record's three files, as WriteEpisodeRecord writes them.
struct EpisodeRecordFiles {
  std::string episode_csv;
  std::string robots_csv;
  std::string obstacles_csv;
};

/// The files of `record` (layout in docs/records.md), byte for byte what WriteEpisodeRecord
/// writes; throws as WriteEpisodeRecord for an inconsistent record. What rlnav.distributed's
/// actors send instead of writing files of their own.
EpisodeRecordFiles FormatEpisodeRecord(const EpisodeRecord& record);

/// Writes `record` into directory `dir` (created if missing) as episode.csv, robots.csv and
/// obstacles.csv (layout in docs/records.md), each atomically, numbers with %.17g. Throws
/// std::invalid_argument if the record is inconsistent (a track length differs from times, `env`
/// is not one of kRecordEnvNames, `success` disagrees with `reason`).
void WriteEpisodeRecord(const EpisodeRecord& record, const std::filesystem::path& dir);

/// Reads a record directory written by WriteEpisodeRecord; bit-exact inverse. Throws InputError
/// ("robots.csv:12: x: expected a number, got 'abc'") for a malformed file, and for a value its
/// column cannot hold ("robots.csv:12: x: expected a finite number in [-1e+07, 1e+07] (m), got
/// 'nan'"; the bounds above, docs/records.md): an `env` that is not an env kind, `success`
/// disagreeing with `reason`, a non-finite or absurd number. Only the last step of a record in
/// which a robot ended with reason `numerical` may hold non-finite or absurd states, rewards and
/// terms: the world's state became non-finite there, and the recorder wrote it as it was.
EpisodeRecord ReadEpisodeRecord(const std::filesystem::path& dir);

}  // namespace rlnav
