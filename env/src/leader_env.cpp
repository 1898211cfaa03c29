#include "rlnav/env/leader_env.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "env_internal.h"

namespace rlnav {
namespace {

const std::array<std::string, 9> kTerms{"r_s", "r_c", "r_p",    "r_d",   "r_v",
                                        "r_w", "r_e", "r_prox", "r_step"};

ObstacleConfig Circle(double x, double y, double r, double vx, double vy) {
  ObstacleConfig o;
  o.center = {x, y};
  o.radius = r;
  o.velocity = {vx, vy};
  o.motion = (vx != 0.0 || vy != 0.0) ? ObstacleMotion::kLinear : ObstacleMotion::kStatic;
  return o;
}

}  // namespace

std::vector<ObstacleConfig> Table47Obstacles() {
  return {Circle(-4.0, 2.0, 0.75, 0.50, 0.0), Circle(2.0, -4.0, 0.50, 0.0, 0.25),
          Circle(5.0, 5.0, 0.35, 0.0, 0.0), Circle(-4.0, -2.0, 0.20, 0.0, 0.0),
          Circle(3.0, -3.0, 0.80, 0.0, 0.0)};
}

WorldConfig LeaderScene::DefaultWorld() {
  WorldConfig w;
  w.workspace.half_extent = {10.0, 10.0};  // 20 x 20 m (Table 4.2)
  w.robots.push_back(SpeedLimitedRobot("leader"));
  w.obstacles = Table47Obstacles();
  return w;
}

namespace internal {

Pose2 DrawLeaderStart(const LeaderScene& c, const EdgeSensor& sensor, std::mt19937_64& rng) {
  return DrawLeaderStart(c, c.start_radius, sensor, rng);
}

Pose2 DrawLeaderStart(const LeaderScene& c, double start_radius, const EdgeSensor& sensor,
                      std::mt19937_64& rng) {
  for (int attempt = 0; attempt < kMaxStartAttempts; ++attempt) {
    const Eigen::Vector2d p = SampleDisc(rng, start_radius);
    if (p.norm() < c.start_min_goal_distance) continue;
    if (Clearance(sensor, p) < c.start_min_clearance) continue;
    return Pose2{p.x(), p.y(), SampleAngle(rng)};
  }
  std::string msg = "no valid leader start found in ";
  msg += std::to_string(kMaxStartAttempts);
  msg += " attempts: obstacles cover the start disc";
  throw std::runtime_error(msg);
}

Box LeaderObservationBox(int latent) {
  return ObservationBox(6 + latent, {{4, -1.0, 1.0}, {5, -1.0, 1.0}});  // cos, sin of the heading
}

std::span<const std::string> LeaderTermNames() {
  return kTerms;
}

LeaderOutcome LeaderTerms(const LeaderReward& r, const LeaderSituation& s, Eigen::VectorXd* terms) {
  const RobotState& x = s.state;
  LeaderOutcome o;
  const double d = std::hypot(x.x, x.y);
  o.d_goal = d;
  o.at_goal = d <= r.goal_tolerance;
  o.parked = o.at_goal && std::abs(x.v) < r.park_v && std::abs(x.omega) < r.park_omega;
  o.boundary = std::abs(x.x) >= s.bound.x() || std::abs(x.y) >= s.bound.y();
  o.collision = s.d_min <= r.collision_distance;
  Eigen::VectorXd& t = *terms;
  t[0] = o.parked ? r.park : o.at_goal ? r.near_goal : 0.0;                      // Eq. 4.9
  t[1] = (o.boundary || o.collision) ? r.collision : 0.0;                        // Eq. 4.10
  t[2] = r.progress * (s.d_prev - d);                                            // Eq. 4.11
  t[3] = r.distance * d;                                                         // Eq. 4.12
  t[4] = r.velocity * x.v * x.v * std::exp(-0.5 * d * d);                        // Eq. 4.13
  t[5] = r.angular * x.omega * x.omega;                                          // Eq. 4.14
  t[6] = r.effort * s.prev_action.squaredNorm();                                 // Eq. 4.15
  t[7] = Proximity(s.d_min, r.proximity, r.proximity_sigma, r.proximity_range);  // Eq. 4.16
  t[8] = r.step;                                                                 // Eq. 4.17
  return o;
}

void LeaderObservation(const RobotState& s, const EdgeReading& edges,
                       const ObservationEncoder& encoder, Eigen::VectorXd* obs) {
  const int n = 6 + encoder.latent_dim();
  if (obs->size() != n) obs->resize(n);
  obs->head<6>() << s.x, s.y, s.v, s.omega, std::cos(s.theta), std::sin(s.theta);  // Eq. 3.6
  encoder.Encode(edges.rows, obs->tail(n - 6));
}

}  // namespace internal

struct LeaderEnv::Impl : internal::EnvCore {
  LeaderConfig config;
  std::shared_ptr<const ObservationEncoder> encoder;
  WorldConfig episode_world;  // config.world with this episode's jittered obstacles and start
  World world;
  EdgeSensor start_sensor;  // obstacles at t = 0, for start rejection
  EdgeReading edges;
  Eigen::Vector2d prev_action{0.0, 0.0};
  double d_prev = 0.0;
  std::optional<long> training_episode;  // SetTrainingEpisode's; none: the config's own starts

  // The radius of this reset's start disc: the curriculum's while training, else the config's.
  double StartRadius() const {
    const StartCurriculum& cur = config.curriculum;
    if (!training_episode || cur.episodes <= 0) return config.start_radius;
    const double f = std::min(1.0, static_cast<double>(*training_episode) / cur.episodes);
    return cur.start_radius + f * (config.start_radius - cur.start_radius);
  }

  Impl(const LeaderConfig& c, std::shared_ptr<const ObservationEncoder> e)
      : config(c),
        encoder(std::move(e)),
        episode_world(c.world),
        world((internal::CheckConfig(c, "leader"), c.world)),
        start_sensor(c.world.sensor, c.world.robots[0].radius) {
    if (!encoder) throw std::invalid_argument("leader: encoder: expected an ObservationEncoder");
    const StartCurriculum& cur = c.curriculum;
    if (cur.episodes < 0) {
      throw std::invalid_argument("leader: curriculum.episodes: expected >= 0, got " +
                                  std::to_string(cur.episodes));
    }
    if (cur.episodes > 0 &&
        !(cur.start_radius > c.start_min_goal_distance && cur.start_radius <= c.start_radius)) {
      throw std::invalid_argument(
          "leader: curriculum.start_radius: expected in (start_min_goal_distance, start_radius] = "
          "(" +
          internal::FormatRangeNumber(c.start_min_goal_distance) + ", " +
          internal::FormatRangeNumber(c.start_radius) + "], got " +
          internal::FormatRangeNumber(cur.start_radius));
    }
    if (encoder->input_rows() != c.world.sensor.max_rows) {
      throw std::invalid_argument(
          "leader: encoder expects " + std::to_string(encoder->input_rows()) +
          " rows but world.sensor.max_rows is " + std::to_string(c.world.sensor.max_rows));
    }
    spec.name = "leader";
    spec.observation_space = internal::LeaderObservationBox(encoder->latent_dim());
    spec.action_space = Box::Uniform(2, -1.0, 1.0);
    spec.robots = {RobotSpec{c.world.robots[0].name, RobotRole::kLeader, 0}};
    spec.reward_terms.assign(kTerms.begin(), kTerms.end());
    spec.max_steps = c.max_steps;
    spec.control_period = c.world.physics.control_dt;
  }

  void Observe(Eigen::VectorXd* obs) {
    world.Sense(0, &edges);
    internal::LeaderObservation(world.robot_state(0), edges, *encoder, obs);
  }
};

LeaderEnv::LeaderEnv(const LeaderConfig& config, std::shared_ptr<const ObservationEncoder> encoder)
    : impl_(std::make_unique<Impl>(config, std::move(encoder))) {}
LeaderEnv::~LeaderEnv() = default;

const EnvSpec& LeaderEnv::spec() const {
  return impl_->spec;
}
const World* LeaderEnv::world() const {
  return &impl_->world;
}
const EdgeReading* LeaderEnv::edges(int agent) const {
  impl_->spec.AgentRobot(agent);  // throws for anything but 0
  return &impl_->edges;
}
void LeaderEnv::SetNextStart(std::span<const Pose2> poses) {
  impl_->SetNextStart(poses);
}
void LeaderEnv::SetNextStart(const Pose2& start) {
  impl_->SetNextStart({&start, 1});
}
const LeaderConfig& LeaderEnv::config() const {
  return impl_->config;
}

void LeaderEnv::SetStartRadius(double radius) {
  if (!(radius > impl_->config.start_min_goal_distance) || !std::isfinite(radius)) {
    throw std::invalid_argument("leader: start radius: expected a finite value > " +
                                std::to_string(impl_->config.start_min_goal_distance) + ", got " +
                                std::to_string(radius));
  }
  impl_->config.start_radius = radius;
}

void LeaderEnv::SetTrainingEpisode(long episode) {
  impl_->training_episode = episode;
}

std::unique_ptr<Env> LeaderEnv::Clone() const {
  return std::make_unique<LeaderEnv>(impl_->config, impl_->encoder);
}

void LeaderEnv::ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) {
  Impl& m = *impl_;
  m.Seed(seed);
  internal::JitterObstacles(m.config.world.obstacles, m.config.obstacle_jitter,
                            m.config.world.workspace, m.rng, &m.episode_world.obstacles);
  internal::PlaceObstacles(m.episode_world.obstacles, &m.start_sensor);
  Pose2 start;
  if (m.next_start) {
    start = m.next_start->front();
    m.next_start.reset();
  } else {
    start = internal::DrawLeaderStart(m.config, m.StartRadius(), m.start_sensor, m.rng);
  }
  m.episode_world.robots[0].pose = start;
  m.world.Reset(m.episode_world);
  m.Observe(&out->observation);
  internal::InitInfo(kTerms, &out->info);
  m.d_prev = std::hypot(start.x, start.y);
  m.prev_action.setZero();
  out->info.d_goal = m.d_prev;
  out->info.d_min = m.edges.d_min;
  m.over = false;
}

void LeaderEnv::StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) {
  Impl& m = *impl_;
  m.CheckRunning();
  const Eigen::Vector2d a = internal::CheckedAction(action, "leader");
  m.world.SetAction(0, a[0], a[1]);
  m.world.Step();
  Info& info = out->info;
  m.BeginInfo(kTerms, m.world.steps(), m.world.time(), &info);
  if (m.world.numerical_failure()) {
    internal::EndNumerical(out);
    info.d_min = m.edges.d_min;
    m.over = true;
    return;
  }
  m.Observe(&out->observation);
  internal::LeaderSituation s;
  s.state = m.world.robot_state(0);
  s.d_min = m.edges.d_min;
  s.d_prev = m.d_prev;
  s.prev_action = m.prev_action;
  s.bound = m.config.world.workspace.half_extent;
  const internal::LeaderOutcome o = internal::LeaderTerms(m.config.reward, s, &info.terms);
  out->reward = info.terms.sum();
  m.prev_action = a;  // r_e of the next step uses this step's action
  m.d_prev = o.d_goal;
  info.d_goal = o.d_goal;
  info.d_min = s.d_min;
  internal::Ending ending;
  ending.collision = o.collision;
  ending.boundary = o.boundary;
  ending.success = o.parked;
  ending.time_up = m.world.steps() >= m.config.max_steps;
  internal::Finish(ending, out);
  m.over = out->terminated || out->truncated;
}

}  // namespace rlnav
