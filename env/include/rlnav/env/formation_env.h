// `formation`: a leader driven by a Policy and K learned followers holding slots in the leader
// frame (Section 5.4's triangle), with a parallel multi-agent API.
#pragma once

#include <array>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include "rlnav/env/follower_env.h"

namespace rlnav {

/// How the followers start.
enum class FormationSpawn {
  kNearSlots,  ///< each follower as in `follower`: within spawn_radius of its slot
  /// Section 5.4: side by side, thesis_spawn_spacing apart, each on its own slot's side (ordered
  /// by the slots' lateral offset), thesis_spawn_behind behind the slots in the leader frame.
  kThesis,
};

/// The spelling of FormationSpawn in files.
inline constexpr std::array<Choice<FormationSpawn>, 2> kFormationSpawnNames{{
    {FormationSpawn::kNearSlots, "near_slots"},
    {FormationSpawn::kThesis, "thesis"},
}};

/// Configuration of `formation`.
struct FormationConfig {
  /// Leader, follower body, rewards, spawn radius and thresholds, shared with `follower`.
  FollowerPart follower;
  /// m, one slot per follower in the leader frame; default: the triangle of Section 5.4.
  std::vector<Eigen::Vector2d> slots{{-1.0, 0.75}, {-1.0, -0.75}};
  FormationSpawn spawn = FormationSpawn::kNearSlots;
  /// m, `thesis` spawn: the followers' row lies this far behind the slots' mean position in the
  /// leader frame (4.5 m puts them ~5.5 m from the leader, the thesis's "about 6 m", while the
  /// slot error, <= hypot(4.5, lateral), stays inside the +-5 m relative bound).
  double thesis_spawn_behind = 4.5;
  double thesis_spawn_spacing = 0.6;  ///< m, `thesis` spawn: between neighbouring followers
  /// rad, `thesis` spawn: each heading is the leader's +- this (pi/8)
  double thesis_spawn_heading_spread = 0.392699081698724;
  /// A follower's collision or boundary exit ends its episode (true: it stops acting, as in
  /// `follower`) or only counts as its failure while it keeps acting (false, Section 5.4's
  /// deployment, where both followers go on tracking after a collision). Paid once either way.
  bool stop_on_failure = false;
  int max_steps = 600;  ///< truncation of every follower's episode

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitPart("follower", &follower);
    a->Visit("slots", &slots, Range::Finite());
    a->Rule("slots", !slots.empty(), "at least one slot", static_cast<double>(slots.size()));
    a->VisitChoice("spawn", &spawn, kFormationSpawnNames);
    a->Visit("thesis_spawn_behind", &thesis_spawn_behind, Range::NonNegative());
    a->Visit("thesis_spawn_spacing", &thesis_spawn_spacing, Range::NonNegative());
    a->Visit("thesis_spawn_heading_spread", &thesis_spawn_heading_spread,
             Range::Closed(0.0, std::numbers::pi, "pi", "π"));
    a->Visit("stop_on_failure", &stop_on_failure);
    a->Visit("max_steps", &max_steps, IntRange::Between(1, kMaxEpisodeSteps));
  }
};

/// Per-agent results of one Reset.
struct MultiResetResult {
  std::vector<Eigen::VectorXd> observations;  ///< one per follower, layout of `follower`
  std::vector<Info> infos;
};

/// Per-agent results of one Step. An agent that is done (terminated or truncated) keeps its last
/// observation, gets reward 0 and no longer acts; the episode ends when every agent is done.
struct MultiStepResult {
  std::vector<Eigen::VectorXd> observations;
  std::vector<double> rewards;
  std::vector<char> terminated;
  std::vector<char> truncated;
  std::vector<Info> infos;
  bool all_done = false;
  /// True when the formation completed at this step with no follower having failed.
  bool formation_success = false;
};

/// Leader + K followers. Followers' observations and rewards are those of `follower` for their own
/// slot, with two differences (SPEC §5): r_g is paid to a follower once, at the first step the
/// leader is at the goal and that follower in its slot; r_c is paid once, at its first collision
/// or boundary exit, which makes its success false: with stop_on_failure its episode ends there;
/// otherwise it keeps acting and its `info.reason` names the failure when the episode ends.
/// Robot-robot contact (centre distance <= sum of radii) is a collision for both robots.
/// The formation is complete when every acting follower sits in its slot with the leader at the
/// goal, at the same step: every remaining agent terminates then, with reason `success`, or its
/// failure's reason if it failed earlier; `formation_success` is true only if none failed.
class FormationEnv {
 public:
  FormationEnv(const FormationConfig& config, std::shared_ptr<const ObservationEncoder> encoder,
               PolicyFactory leader_policy);
  ~FormationEnv();

  int num_agents() const;
  const Box& observation_space() const;  ///< per agent
  const Box& action_space() const;       ///< per agent
  void ResetInto(std::optional<std::uint64_t> seed, MultiResetResult* out);
  /// `actions` is (2 x num_agents), column i for follower i (ignored once it is done).
  void StepInto(const Eigen::Ref<const Eigen::MatrixXd>& actions, MultiStepResult* out);
  MultiResetResult Reset(std::optional<std::uint64_t> seed = std::nullopt);
  MultiStepResult Step(const Eigen::Ref<const Eigen::MatrixXd>& actions);

  /// Starts the next episode from these poses (one per follower) instead of random ones.
  void SetNextStart(const Pose2& leader, const std::vector<Pose2>& followers);
  bool done(int agent) const;
  const FormationConfig& config() const;
  const World& world() const;  ///< robot 0 is the leader, robot 1 + i follower i
  SlotError slot_error(int agent) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
