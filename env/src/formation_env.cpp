#include "rlnav/env/formation_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "env_internal.h"

namespace rlnav {

struct FormationEnv::Impl {
  FormationConfig config;
  std::shared_ptr<const ObservationEncoder> encoder;
  PolicyFactory factory;
  std::unique_ptr<Policy> leader_policy;
  int k;  // followers
  WorldConfig episode_world;
  World world;
  EdgeSensor leader_sensor;
  EdgeSensor follower_sensor;
  std::mt19937_64 rng{internal::kDefaultSeed};
  Box observation_space;
  Box action_space = Box::Uniform(2, -1.0, 1.0);
  EdgeReading leader_edges;
  std::vector<EdgeReading> follower_edges;
  Eigen::VectorXd leader_obs;
  Eigen::VectorXd leader_action = Eigen::VectorXd::Zero(2);
  std::vector<Eigen::Vector2d> prev_error;
  std::vector<double> d_prev;
  std::vector<SlotError> errors;
  std::vector<internal::FollowerSituation> situations;
  std::vector<char> done;
  std::vector<char> was_terminated;
  std::vector<char> goal_paid;                 // r_g paid once per follower per episode
  std::vector<TerminationReason> failure;      // first collision/boundary, kNone if none
  std::vector<int> thesis_order;               // followers by their slot's lateral offset
  std::vector<TerminationReason> reasons;
  std::vector<Eigen::VectorXd> last_obs;  // what a done agent keeps reporting
  std::optional<std::pair<Pose2, std::vector<Pose2>>> next_start;
  std::vector<Eigen::Vector3d> placed;  // spawn scratch: (x, y, radius) of robots placed so far
  bool over = true;

  static WorldConfig Robots(const FormationConfig& c) {
    internal::CheckConfig(c, "formation");
    WorldConfig w = c.follower.leader.world;
    for (std::size_t i = 0; i < c.slots.size(); ++i) {
      RobotConfig f;
      static_cast<RobotBody&>(f) = c.follower.follower;
      f.name = "follower_" + std::to_string(i + 1);
      w.robots.push_back(f);
    }
    return w;
  }

  Impl(const FormationConfig& c, std::shared_ptr<const ObservationEncoder> e, PolicyFactory p)
      : config(c),
        encoder(std::move(e)),
        factory(std::move(p)),
        k(static_cast<int>(c.slots.size())),
        episode_world(Robots(c)),
        world(episode_world),
        leader_sensor(c.follower.leader.world.sensor, c.follower.leader.world.robots[0].radius),
        follower_sensor(c.follower.leader.world.sensor, c.follower.follower.radius),
        follower_edges(static_cast<std::size_t>(k)),
        prev_error(static_cast<std::size_t>(k), Eigen::Vector2d::Zero()),
        d_prev(static_cast<std::size_t>(k), 0.0),
        errors(static_cast<std::size_t>(k)),
        situations(static_cast<std::size_t>(k)),
        done(static_cast<std::size_t>(k), 1),
        was_terminated(static_cast<std::size_t>(k), 0),
        goal_paid(static_cast<std::size_t>(k), 0),
        failure(static_cast<std::size_t>(k), TerminationReason::kNone),
        reasons(static_cast<std::size_t>(k), TerminationReason::kNone),
        last_obs(static_cast<std::size_t>(k)) {
    if (!encoder) throw std::invalid_argument("formation: encoder: expected an ObservationEncoder");
    if (encoder->input_rows() != c.follower.leader.world.sensor.max_rows) {
      throw std::invalid_argument("formation: encoder rows differ from world.sensor.max_rows");
    }
    if (!factory) throw std::invalid_argument("formation: leader_policy: expected a factory");
    leader_policy = factory();
    if (!leader_policy) throw std::invalid_argument("formation: leader_policy factory gave null");
    observation_space = internal::FollowerObservationBox(encoder->latent_dim());
    placed.reserve(static_cast<std::size_t>(k) + 1);
    // The thesis row, right to left, in the order of the slots' lateral offsets, so that every
    // follower starts on its own slot's side (ties keep the slot order).
    for (int i = 0; i < k; ++i)
      thesis_order.push_back(i);
    std::stable_sort(thesis_order.begin(), thesis_order.end(), [&c](int a, int b) {
      return c.slots[static_cast<std::size_t>(a)].y() < c.slots[static_cast<std::size_t>(b)].y();
    });
  }

  double contact_distance() const {
    return config.follower.follower.radius +
           std::max(config.follower.follower.radius, config.follower.leader.world.robots[0].radius);
  }

  void Sense() {
    const RobotState leader = world.robot_state(0);
    world.Sense(0, &leader_edges);
    for (int i = 0; i < k; ++i) {
      internal::FollowerSituation& s = situations[static_cast<std::size_t>(i)];
      s.leader = leader;
      s.follower = world.robot_state(1 + i);
      world.Sense(1 + i, &follower_edges[static_cast<std::size_t>(i)]);
      s.error = ComputeSlotError(s.leader, s.follower, config.slots[static_cast<std::size_t>(i)]);
      s.leader_d_goal = std::hypot(leader.x, leader.y);
      s.d_min = follower_edges[static_cast<std::size_t>(i)].d_min;
      s.robot_contact = world.NearestRobotDistance(1 + i) <= contact_distance();
      s.d_prev = d_prev[static_cast<std::size_t>(i)];
    }
  }

  // Places the followers for the drawn leader pose; false if no valid placement was found.
  bool SpawnFollowers(const Pose2& leader) {
    const FollowerPart& fc = config.follower;
    RobotState ls;
    ls.x = leader.x;
    ls.y = leader.y;
    ls.theta = leader.theta;
    placed.clear();
    placed.emplace_back(leader.x, leader.y, fc.leader.world.robots[0].radius);
    if (config.spawn == FormationSpawn::kNearSlots) {
      for (int i = 0; i < k; ++i) {
        const auto p = internal::DrawFollowerStart(
            fc, internal::SlotInWorld(ls, config.slots[static_cast<std::size_t>(i)]), leader.theta,
            fc.follower.radius, follower_sensor, placed, 100, rng);
        if (!p) return false;
        episode_world.robots[static_cast<std::size_t>(1 + i)].pose = *p;
        placed.emplace_back(p->x, p->y, fc.follower.radius);
      }
      return true;
    }
    // Section 5.4: the followers start side by side, thesis_spawn_spacing apart, in a row
    // thesis_spawn_behind behind the slots' mean position (leader frame), each on its own
    // slot's side; only the headings are drawn.
    const Eigen::Vector2d lim =
        fc.leader.world.workspace.half_extent.array() - fc.spawn_min_clearance - fc.follower.radius;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& slot : config.slots)
      mean += slot;
    mean /= k;
    for (int attempt = 0; attempt < 100; ++attempt) {
      placed.resize(1);
      bool ok = true;
      for (int rank = 0; rank < k && ok; ++rank) {
        const int i = thesis_order[static_cast<std::size_t>(rank)];
        const double lateral = mean.y() + (rank - 0.5 * (k - 1)) * config.thesis_spawn_spacing;
        const Eigen::Vector2d p =
            internal::SlotInWorld(ls, {mean.x() - config.thesis_spawn_behind, lateral});
        const double theta =
            leader.theta + internal::SampleUniform(rng, -config.thesis_spawn_heading_spread,
                                                   config.thesis_spawn_heading_spread);
        ok = std::abs(p.x()) <= lim.x() && std::abs(p.y()) <= lim.y() &&
             internal::Clearance(follower_sensor, p) >= fc.spawn_min_clearance;
        for (const Eigen::Vector3d& o : placed) {
          // Neighbours in the row may be closer than spawn_min_clearance, but never touch.
          ok = ok && (p - o.head<2>()).norm() > o.z() + fc.follower.radius;
        }
        if (ok) {
          episode_world.robots[static_cast<std::size_t>(1 + i)].pose =
              Pose2{p.x(), p.y(), WrapAngle(theta)};
          placed.emplace_back(p.x(), p.y(), fc.follower.radius);
        }
      }
      if (ok) return true;
    }
    return false;
  }

  void InitResults(MultiStepResult* out) const {
    const std::size_t n = static_cast<std::size_t>(k);
    out->observations.resize(n);
    out->rewards.resize(n);
    out->terminated.resize(n);
    out->truncated.resize(n);
    out->infos.resize(n);
  }
};

FormationEnv::FormationEnv(const FormationConfig& config,
                           std::shared_ptr<const ObservationEncoder> encoder,
                           PolicyFactory leader_policy)
    : impl_(std::make_unique<Impl>(config, std::move(encoder), std::move(leader_policy))) {}
FormationEnv::~FormationEnv() = default;

int FormationEnv::num_agents() const {
  return impl_->k;
}
const Box& FormationEnv::observation_space() const {
  return impl_->observation_space;
}
const Box& FormationEnv::action_space() const {
  return impl_->action_space;
}
void FormationEnv::SetNextStart(const Pose2& leader, const std::vector<Pose2>& followers) {
  if (static_cast<int>(followers.size()) != impl_->k) {
    throw std::invalid_argument("formation: SetNextStart: expected " + std::to_string(impl_->k) +
                                " follower poses, got " + std::to_string(followers.size()));
  }
  impl_->next_start = std::make_pair(leader, followers);
}

bool FormationEnv::done(int agent) const {
  return impl_->done.at(static_cast<std::size_t>(agent)) != 0;
}
const FormationConfig& FormationEnv::config() const {
  return impl_->config;
}
const World& FormationEnv::world() const {
  return impl_->world;
}
SlotError FormationEnv::slot_error(int agent) const {
  return impl_->errors.at(static_cast<std::size_t>(agent));
}

MultiResetResult FormationEnv::Reset(std::optional<std::uint64_t> seed) {
  MultiResetResult r;
  ResetInto(seed, &r);
  return r;
}

MultiStepResult FormationEnv::Step(const Eigen::Ref<const Eigen::MatrixXd>& actions) {
  MultiStepResult r;
  StepInto(actions, &r);
  return r;
}

void FormationEnv::ResetInto(std::optional<std::uint64_t> seed, MultiResetResult* out) {
  Impl& m = *impl_;
  if (seed) m.rng.seed(*seed);
  const FollowerLeader& lc = m.config.follower.leader;
  internal::JitterObstacles(lc.world.obstacles, lc.obstacle_jitter, lc.world.workspace, m.rng,
                            &m.episode_world.obstacles);
  internal::PlaceObstacles(m.episode_world.obstacles, &m.leader_sensor);
  internal::PlaceObstacles(m.episode_world.obstacles, &m.follower_sensor);
  for (int attempt = 0; !m.next_start; ++attempt) {
    if (attempt == internal::kMaxStartAttempts) {
      throw std::runtime_error("formation: no valid start for the leader and its followers");
    }
    const Pose2 leader = internal::DrawLeaderStart(lc, m.leader_sensor, m.rng);
    if (m.SpawnFollowers(leader)) {
      m.episode_world.robots[0].pose = leader;
      break;
    }
  }
  if (m.next_start) {
    m.episode_world.robots[0].pose = m.next_start->first;
    for (int i = 0; i < m.k; ++i) {
      m.episode_world.robots[static_cast<std::size_t>(1 + i)].pose =
          m.next_start->second[static_cast<std::size_t>(i)];
    }
    m.next_start.reset();
  }
  m.world.Reset(m.episode_world);
  m.leader_policy->Reset();
  std::fill(m.d_prev.begin(), m.d_prev.end(), 0.0);
  m.Sense();
  const std::size_t n = static_cast<std::size_t>(m.k);
  out->observations.resize(n);
  out->infos.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const internal::FollowerSituation& s = m.situations[i];
    m.errors[i] = s.error;
    m.prev_error[i] = {s.error.x_rel, s.error.y_rel};
    m.d_prev[i] = s.error.distance();
    internal::FollowerObservation(m.prev_error[i], s, m.follower_edges[i], *m.encoder,
                                  &out->observations[i]);
    m.last_obs[i] = out->observations[i];
    internal::InitInfo(internal::FollowerTermNames(), &out->infos[i]);
    out->infos[i].d_goal = m.d_prev[i];
    out->infos[i].d_min = s.d_min;
    m.done[i] = 0;
    m.was_terminated[i] = 0;
    m.goal_paid[i] = 0;
    m.failure[i] = TerminationReason::kNone;
    m.reasons[i] = TerminationReason::kNone;
  }
  internal::LeaderObservation(m.world.robot_state(0), m.leader_edges, *m.encoder, &m.leader_obs);
  m.over = false;
}

void FormationEnv::StepInto(const Eigen::Ref<const Eigen::MatrixXd>& actions,
                            MultiStepResult* out) {
  Impl& m = *impl_;
  if (m.over) throw std::logic_error("formation: Step called on a finished episode; call Reset");
  if (actions.rows() != 2 || actions.cols() != m.k) {
    throw std::invalid_argument("formation: actions: expected a (2 x " + std::to_string(m.k) +
                                ") matrix, got (" + std::to_string(actions.rows()) + " x " +
                                std::to_string(actions.cols()) + ")");
  }
  m.InitResults(out);
  for (int i = 0; i < m.k; ++i) {
    const Eigen::Vector2d a = m.done[static_cast<std::size_t>(i)]
                                  ? Eigen::Vector2d::Zero()
                                  : internal::CheckedAction(actions.col(i), "formation");
    m.world.SetAction(1 + i, a[0], a[1]);  // agents that are done stop acting
  }
  m.leader_policy->Act(PolicyInput{m.leader_obs, &m.leader_edges}, m.leader_action);
  const bool leader_finite = m.leader_action.allFinite();
  if (leader_finite) {
    m.world.SetAction(0, m.leader_action[0], m.leader_action[1]);
    m.world.Step();
  }
  const bool numerical = !leader_finite || m.world.numerical_failure();
  if (!numerical) m.Sense();
  const FollowerReward& r = m.config.follower.reward;
  const FollowerLeader& lc = m.config.follower.leader;
  const RobotState leader = m.world.robot_state(0);
  const Eigen::Vector2d bound = lc.world.workspace.half_extent;
  const bool leader_failed =
      !numerical && (m.leader_edges.d_min <= lc.reward.collision_distance ||
                     std::abs(leader.x) >= bound.x() || std::abs(leader.y) >= bound.y());
  const bool time_up = m.world.steps() >= m.config.max_steps;

  // The formation is complete when every acting follower sits in its slot with the leader at
  // the goal; it succeeds if, besides, no follower has failed.
  bool complete = !numerical && std::hypot(leader.x, leader.y) <= r.leader_tolerance;
  for (int i = 0; i < m.k && complete; ++i) {
    complete = !m.done[static_cast<std::size_t>(i)] &&
               m.situations[static_cast<std::size_t>(i)].error.distance() <= r.slot_tolerance;
  }

  bool any_failed = false;
  for (int i = 0; i < m.k; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    Info& info = out->infos[u];
    internal::InitInfo(internal::FollowerTermNames(), &info);
    info.step = m.world.steps();
    info.time = m.world.time();
    if (m.done[u]) {  // keeps its last observation, reward 0, its flags and reason
      out->observations[u] = m.last_obs[u];
      out->rewards[u] = 0.0;
      out->terminated[u] = m.was_terminated[u];
      out->truncated[u] = !m.was_terminated[u];
      info.reason = m.reasons[u];
      info.d_goal = m.errors[u].distance();
      info.d_min = m.situations[u].d_min;
      any_failed = any_failed || m.failure[u] != TerminationReason::kNone;
      continue;
    }
    if (numerical) {
      out->observations[u] = m.last_obs[u];
      out->rewards[u] = 0.0;
      out->terminated[u] = 0;
      out->truncated[u] = 1;
      info.reason = TerminationReason::kNumerical;
      m.done[u] = 1;
      m.reasons[u] = info.reason;
      continue;
    }
    const internal::FollowerSituation& s = m.situations[u];
    const internal::FollowerOutcome o = internal::FollowerTerms(r, s, &info.terms);
    // r_g once per follower: the first step the leader is at the goal with it in its slot.
    if (o.joint_success && m.goal_paid[u]) info.terms[2] = 0.0;
    if (o.joint_success) m.goal_paid[u] = 1;
    // r_c once: the first failure is paid and remembered; later ones are not paid again.
    const bool fails_now = (o.collision || o.boundary) && m.failure[u] == TerminationReason::kNone;
    if (fails_now) {
      m.failure[u] = o.collision ? TerminationReason::kCollision : TerminationReason::kBoundary;
    } else {
      info.terms[1] = 0.0;
    }
    any_failed = any_failed || m.failure[u] != TerminationReason::kNone;
    out->rewards[u] = info.terms.sum();
    internal::FollowerObservation(m.prev_error[u], s, m.follower_edges[u], *m.encoder,
                                  &out->observations[u]);
    m.last_obs[u] = out->observations[u];
    m.prev_error[u] = {s.error.x_rel, s.error.y_rel};
    m.errors[u] = s.error;
    m.d_prev[u] = s.error.distance();
    info.d_goal = m.d_prev[u];
    info.d_min = s.d_min;
    const bool terminated = complete || (fails_now && m.config.stop_on_failure);
    const bool truncated = !terminated && (leader_failed || time_up);
    out->terminated[u] = terminated;
    out->truncated[u] = truncated;
    // A follower's failure is its reason when its episode ends (at once with stop_on_failure,
    // else when the episode ends for everyone), so that records and metrics count it as its
    // failure while its track, reward and tracking error run to the end; r_c marks the step.
    const bool failed = m.failure[u] != TerminationReason::kNone;
    info.reason = !(terminated || truncated) ? TerminationReason::kNone
                  : failed                   ? m.failure[u]
                  : complete                 ? TerminationReason::kSuccess
                  : leader_failed            ? TerminationReason::kLeaderFailed
                                             : TerminationReason::kTimeLimit;
    if (terminated || truncated) {
      m.done[u] = 1;
      m.was_terminated[u] = terminated;
      m.reasons[u] = info.reason;
    }
  }
  out->formation_success = complete && !any_failed;
  if (!numerical) {
    internal::LeaderObservation(leader, m.leader_edges, *m.encoder, &m.leader_obs);
  }
  bool all = true;
  for (char d : m.done)
    all = all && d;
  out->all_done = all;
  m.over = all;
}

}  // namespace rlnav
