#include "rlnav/env/gym.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "env_internal.h"
#include "rlnav/env/obstacle_motion.h"
#include "rlnav/io/text.h"

namespace rlnav {

Box Box::Uniform(int n, double lo, double hi) {
  return Box{Eigen::VectorXd::Constant(n, lo), Eigen::VectorXd::Constant(n, hi)};
}

bool Box::Contains(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  if (x.size() != low.size()) return false;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || x[i] < low[i] || x[i] > high[i]) return false;
  }
  return true;
}

namespace {

constexpr EnumNames<TerminationReason, 7> kTerminationReasonNames{{{
    {TerminationReason::kNone, "none"},
    {TerminationReason::kSuccess, "success"},
    {TerminationReason::kCollision, "collision"},
    {TerminationReason::kBoundary, "boundary"},
    {TerminationReason::kTimeLimit, "time_limit"},
    {TerminationReason::kLeaderFailed, "leader_failed"},
    {TerminationReason::kNumerical, "numerical"},
}}};

constexpr EnumNames<RobotRole, 3> kRobotRoleNames{{{
    {RobotRole::kRobot, "robot"},
    {RobotRole::kLeader, "leader"},
    {RobotRole::kFollower, "follower"},
}}};

}  // namespace

std::string_view ToString(TerminationReason reason) {
  return kTerminationReasonNames.Name(reason);
}

TerminationReason ParseTerminationReason(std::string_view name) {
  return kTerminationReasonNames.Parse(name, "termination reason");
}

double Info::term(std::string_view name) const {
  for (std::size_t i = 0; i < term_names.size(); ++i) {
    if (term_names[i] == name) return terms[static_cast<Eigen::Index>(i)];
  }
  std::string known;
  for (const std::string& n : term_names)
    known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no reward term '" + std::string(name) + "' (terms: " + known + ")");
}

std::string_view ToString(RobotRole role) {
  return kRobotRoleNames.Name(role);
}

RobotRole ParseRobotRole(std::string_view name) {
  return kRobotRoleNames.Parse(name, "robot role");
}

int EnvSpec::num_agents() const {
  int n = 0;
  for (const RobotSpec& r : robots)
    n += r.agent >= 0 ? 1 : 0;
  return n;
}

int EnvSpec::AgentRobot(int agent) const {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].agent == agent && agent >= 0) return static_cast<int>(i);
  }
  throw std::out_of_range(name + ": agent: expected 0.." + std::to_string(num_agents() - 1) +
                          ", got " + std::to_string(agent));
}

const Box& EnvSpec::ObservationSpaceOf(int agent) const {
  AgentRobot(agent);  // throws for no such agent
  if (agent_observation_spaces.empty()) return observation_space;
  return agent_observation_spaces.at(static_cast<std::size_t>(agent));
}

const std::vector<std::string>& EnvSpec::RewardTermsOf(int agent) const {
  AgentRobot(agent);  // throws for no such agent
  if (agent_reward_terms.empty()) return reward_terms;
  return agent_reward_terms.at(static_cast<std::size_t>(agent));
}

const EdgeReading* EnvBase::edges(int) const {
  return nullptr;
}

void EnvBase::SetNextStart(std::span<const Pose2>) {
  throw std::logic_error(std::string(name()) + ": SetNextStart: this env takes no start poses");
}

std::vector<ResetResult> EnvBase::ResetAgents(std::optional<std::uint64_t> seed) {
  std::vector<ResetResult> r;
  ResetAgentsInto(seed, &r);
  return r;
}

std::vector<StepResult> EnvBase::StepAgents(const Eigen::Ref<const Eigen::MatrixXd>& actions) {
  std::vector<StepResult> r;
  StepAgentsInto(actions, &r);
  return r;
}

ResetResult Env::Reset(std::optional<std::uint64_t> seed) {
  ResetResult r;
  ResetInto(seed, &r);
  return r;
}

StepResult Env::Step(const Eigen::Ref<const Eigen::VectorXd>& action) {
  StepResult r;
  StepInto(action, &r);
  return r;
}

void Env::ResetAgentsInto(std::optional<std::uint64_t> seed, std::vector<ResetResult>* out) {
  out->resize(1);
  ResetInto(seed, &out->front());
}

void Env::StepAgentsInto(const Eigen::Ref<const Eigen::MatrixXd>& actions,
                         std::vector<StepResult>* out) {
  if (actions.cols() != 1) {
    throw std::invalid_argument(std::string(name()) + ": actions: expected (" +
                                std::to_string(actions.rows()) + " x 1) for the one agent, got (" +
                                std::to_string(actions.rows()) + " x " +
                                std::to_string(actions.cols()) + ")");
  }
  out->resize(1);
  StepInto(actions.col(0), &out->front());
}

namespace internal {

void EnvCore::SetNextStart(std::span<const Pose2> poses) {
  if (poses.size() != spec.robots.size()) {
    throw std::invalid_argument(spec.name + ": SetNextStart: expected " +
                                std::to_string(spec.robots.size()) +
                                " poses (one per robot), got " + std::to_string(poses.size()));
  }
  next_start.emplace(poses.begin(), poses.end());
}

void EnvCore::CheckRunning() const {
  if (over) {
    throw std::logic_error(spec.name + ": Step called on a finished episode; call Reset");
  }
}

void EnvCore::BeginInfo(std::span<const std::string> term_names, long step, double time,
                        Info* info) const {
  InitInfo(term_names, info);
  info->step = step;
  info->time = time;
}

void EndNumerical(StepResult* out) {
  out->reward = 0.0;
  out->terminated = false;
  out->truncated = true;
  out->info.reason = TerminationReason::kNumerical;
}

TerminationReason Ending::reason() const {
  return collision       ? TerminationReason::kCollision
         : boundary      ? TerminationReason::kBoundary
         : success       ? TerminationReason::kSuccess
         : leader_failed ? TerminationReason::kLeaderFailed
         : time_up       ? TerminationReason::kTimeLimit
                         : TerminationReason::kNone;
}

void Finish(const Ending& ending, StepResult* out) {
  out->terminated = ending.terminates();
  out->truncated = ending.truncates();
  out->info.reason = ending.reason();
}

Eigen::Vector2d CheckedAction(const Eigen::Ref<const Eigen::VectorXd>& action, const char* env) {
  if (action.size() != 2) {
    throw std::invalid_argument(std::string(env) + ": action: expected 2 values [a_F, a_T], got " +
                                std::to_string(action.size()));
  }
  if (!std::isfinite(action[0]) || !std::isfinite(action[1])) {
    std::ostringstream os;
    os << env << ": action: expected finite values, got [" << action[0] << ", " << action[1] << "]";
    throw std::invalid_argument(os.str());
  }
  return {std::clamp(action[0], -1.0, 1.0), std::clamp(action[1], -1.0, 1.0)};
}

double SampleUniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Eigen::Vector2d SampleDisc(std::mt19937_64& rng, double radius) {
  const double r = radius * std::sqrt(SampleUniform(rng, 0.0, 1.0));
  const double a = SampleAngle(rng);
  return {r * std::cos(a), r * std::sin(a)};
}

double SampleAngle(std::mt19937_64& rng) {
  return SampleUniform(rng, -std::numbers::pi, std::numbers::pi);
}

void JitterObstacles(const std::vector<ObstacleConfig>& base, double jitter,
                     const WorkspaceConfig& workspace, std::mt19937_64& rng,
                     std::vector<ObstacleConfig>* out) {
  *out = base;
  if (jitter <= 0.0) return;
  for (ObstacleConfig& o : *out) {
    const Eigen::Vector2d shift(SampleUniform(rng, -jitter, jitter),
                                SampleUniform(rng, -jitter, jitter));
    o.center += shift;
    for (Eigen::Vector2d& w : o.waypoints)
      w += shift;  // a patrol keeps its shape
    if (o.motion == ObstacleMotion::kBounce) {
      const Eigen::Vector2d lim = workspace.half_extent - ObstacleHalfExtent(o);
      o.center = o.center.cwiseMax(-lim).cwiseMin(lim);
    }
  }
}

void PlaceObstacles(const std::vector<ObstacleConfig>& obstacles, EdgeSensor* sensor) {
  std::vector<ObstacleGeometry> g;
  g.reserve(obstacles.size());
  for (const ObstacleConfig& o : obstacles)
    g.push_back(GeometryOf(o, o.center));
  sensor->SetObstacles(g);
}

double Clearance(const EdgeSensor& sensor, const Eigen::Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector2d unused;
  for (int i = 0; i < sensor.num_obstacles(); ++i) {
    best = std::min(best, sensor.EdgeDistance(i, p, &unused));
  }
  return best;
}

void InitInfo(std::span<const std::string> names, Info* info) {
  info->term_names = names;
  if (info->terms.size() != static_cast<Eigen::Index>(names.size())) {
    info->terms.resize(static_cast<Eigen::Index>(names.size()));
  }
  info->terms.setZero();
  info->reason = TerminationReason::kNone;
  info->time = 0.0;
  info->step = 0;
}

Box ObservationBox(int n, std::initializer_list<std::tuple<int, double, double>> bounded) {
  Box b = Box::Uniform(n, -std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::infinity());
  for (const auto& [i, lo, hi] : bounded) {
    b.low[i] = lo;
    b.high[i] = hi;
  }
  return b;
}

}  // namespace internal
}  // namespace rlnav
