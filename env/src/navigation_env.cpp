#include "rlnav/env/navigation_env.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "env_internal.h"

namespace rlnav {
namespace {

const std::array<std::string, 6> kTerms{"r_s", "r_c", "r_p", "r_d", "r_v", "r_w"};

}  // namespace

WorldConfig NavigationConfig::DefaultWorld() {
  WorldConfig w;
  w.workspace.half_extent = {2.5, 2.5};            // 5 x 5 m (Section 4.3.2)
  w.robots.push_back(SpeedLimitedRobot("robot"));  // SPEC §2 (amended Dec 24): the same robot
  return w;
}

struct NavigationEnv::Impl : internal::EnvCore {
  NavigationConfig config;
  World world;
  double d_prev = 0.0;

  explicit Impl(const NavigationConfig& c)
      : config(c), world((internal::CheckConfig(c, "navigation"), c.world)) {
    spec.name = "navigation";
    spec.observation_space = internal::ObservationBox(6, {{4, -1.0, 1.0}, {5, -1.0, 1.0}});
    spec.action_space = Box::Uniform(2, -1.0, 1.0);
    spec.robots = {RobotSpec{c.world.robots[0].name, RobotRole::kRobot, 0}};
    spec.reward_terms.assign(kTerms.begin(), kTerms.end());
    spec.max_steps = c.max_steps;
    spec.control_period = c.world.physics.control_dt;
  }

  void Observe(Eigen::VectorXd* obs) const {
    const RobotState s = world.robot_state(0);
    if (obs->size() != 6) obs->resize(6);
    *obs << s.x, s.y, s.v, s.omega, std::cos(s.theta), std::sin(s.theta);  // Eq. 3.5
  }
};

NavigationEnv::NavigationEnv(const NavigationConfig& config)
    : impl_(std::make_unique<Impl>(config)) {}
NavigationEnv::~NavigationEnv() = default;

const EnvSpec& NavigationEnv::spec() const {
  return impl_->spec;
}
const World* NavigationEnv::world() const {
  return &impl_->world;
}
void NavigationEnv::SetNextStart(std::span<const Pose2> poses) {
  impl_->SetNextStart(poses);
}
void NavigationEnv::SetNextStart(const Pose2& start) {
  impl_->SetNextStart({&start, 1});
}
const NavigationConfig& NavigationEnv::config() const {
  return impl_->config;
}

std::unique_ptr<Env> NavigationEnv::Clone() const {
  return std::make_unique<NavigationEnv>(impl_->config);
}

void NavigationEnv::ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) {
  Impl& m = *impl_;
  m.Seed(seed);
  Pose2 start;
  if (m.next_start) {
    start = m.next_start->front();
    m.next_start.reset();
  } else {
    Eigen::Vector2d p;
    do {
      p = internal::SampleDisc(m.rng, m.config.start_radius);
    } while (p.norm() < m.config.start_min_goal_distance);
    start = Pose2{p.x(), p.y(), internal::SampleAngle(m.rng)};
  }
  WorldConfig w = m.config.world;
  w.robots[0].pose = start;
  m.world.Reset(w);
  m.Observe(&out->observation);
  internal::InitInfo(kTerms, &out->info);
  m.d_prev = std::hypot(start.x, start.y);
  out->info.d_goal = m.d_prev;
  out->info.d_min = std::numeric_limits<double>::infinity();
  m.over = false;
}

void NavigationEnv::StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) {
  Impl& m = *impl_;
  m.CheckRunning();
  const Eigen::Vector2d a = internal::CheckedAction(action, "navigation");
  m.world.SetAction(0, a[0], a[1]);
  m.world.Step();
  Info& info = out->info;
  m.BeginInfo(kTerms, m.world.steps(), m.world.time(), &info);
  info.d_min = std::numeric_limits<double>::infinity();
  if (m.world.numerical_failure()) {
    internal::EndNumerical(out);  // keeps the last finite observation
    m.over = true;
    return;
  }
  const RobotState s = m.world.robot_state(0);
  const NavigationReward& r = m.config.reward;
  const Eigen::Vector2d bound = m.config.world.workspace.half_extent;
  const double d = std::hypot(s.x, s.y);  // Eq. 4.7
  const bool success = d <= r.goal_tolerance;
  const bool boundary = std::abs(s.x) >= bound.x() || std::abs(s.y) >= bound.y();
  Eigen::VectorXd& t = info.terms;
  t[0] = success ? r.success : 0.0;                        // Eq. 4.1
  t[1] = boundary ? r.boundary : 0.0;                      // Eq. 4.2
  t[2] = r.progress * (m.d_prev - d);                      // Eq. 4.3
  t[3] = r.distance * d;                                   // Eq. 4.4
  t[4] = r.velocity * s.v * s.v * std::exp(-0.5 * d * d);  // Eq. 4.5
  t[5] = r.angular * s.omega * s.omega;                    // Eq. 4.6
  out->reward = t.sum();
  m.Observe(&out->observation);
  m.d_prev = d;
  info.d_goal = d;
  internal::Ending ending;
  ending.boundary = boundary;
  ending.success = success;
  ending.time_up = m.world.steps() >= m.config.max_steps;
  internal::Finish(ending, out);
  m.over = out->terminated || out->truncated;
}

}  // namespace rlnav
