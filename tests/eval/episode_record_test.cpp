// Episode records: what the recorder captures against the env and world it reads, the slot error
// against hand-computed frames, allocation-free appends, exact CSV round trips and located errors.
#include "rlnav/eval/episode_record.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "error_of.h"
#include "rlnav/env/follower_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Proportional go-to-goal controller on the navigation observation [X, Y, v, w, cos, sin].
Eigen::Vector2d GoToGoal(const Eigen::VectorXd& obs) {
  const double x = obs[0], y = obs[1], v = obs[2], w = obs[3];
  const double theta = std::atan2(obs[5], obs[4]);
  const double d = std::hypot(x, y);
  const double alpha = WrapAngle(std::atan2(-y, -x) - theta);
  const double force = 1.5 * d * std::cos(alpha) - 2.0 * v;
  const double torque = 2.0 * alpha - 1.0 * w;
  return {std::clamp(force, -1.0, 1.0), std::clamp(torque, -1.0, 1.0)};
}

// Equal as doubles, NaN equal to NaN, and the same sign of zero.
bool Same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b && std::signbit(a) == std::signbit(b);
}

void ExpectSameRecord(const EpisodeRecord& a, const EpisodeRecord& b) {
  EXPECT_EQ(a.env, b.env);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_TRUE(Same(a.dt, b.dt));
  EXPECT_EQ(a.half_extent, b.half_extent);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.success, b.success);
  ASSERT_EQ(a.times.size(), b.times.size());
  for (std::size_t k = 0; k < a.times.size(); ++k)
    EXPECT_TRUE(Same(a.times[k], b.times[k])) << k;
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const RobotTrack& p = a.robots[i];
    const RobotTrack& q = b.robots[i];
    SCOPED_TRACE("robot " + p.name);
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.role, q.role);
    EXPECT_EQ(p.agent, q.agent);
    EXPECT_TRUE(Same(p.radius, q.radius));
    EXPECT_EQ(p.term_names, q.term_names);
    ASSERT_EQ(p.terms.size(), q.terms.size());
    for (std::size_t k = 0; k < p.terms.size(); ++k)
      EXPECT_TRUE(Same(p.terms[k], q.terms[k])) << k;
    ASSERT_EQ(p.samples.size(), q.samples.size());
    for (std::size_t k = 0; k < p.samples.size(); ++k) {
      const RobotSample& s = p.samples[k];
      const RobotSample& t = q.samples[k];
      for (auto [u, w] : {std::pair{s.x, t.x},
                          {s.y, t.y},
                          {s.theta, t.theta},
                          {s.v, t.v},
                          {s.omega, t.omega},
                          {s.a_force, t.a_force},
                          {s.a_torque, t.a_torque},
                          {s.d_min, t.d_min},
                          {s.d_goal, t.d_goal},
                          {s.x_rel, t.x_rel},
                          {s.y_rel, t.y_rel},
                          {s.theta_rel, t.theta_rel},
                          {s.reward, t.reward}}) {
        EXPECT_TRUE(Same(u, w)) << "step " << k << ": " << u << " vs " << w;
      }
      EXPECT_EQ(s.reason, t.reason) << k;
    }
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t j = 0; j < a.obstacles.size(); ++j) {
    EXPECT_EQ(a.obstacles[j].shape, b.obstacles[j].shape);
    ASSERT_EQ(a.obstacles[j].samples.size(), b.obstacles[j].samples.size());
    for (std::size_t k = 0; k < a.obstacles[j].samples.size(); ++k) {
      const ObstacleSample& s = a.obstacles[j].samples[k];
      const ObstacleSample& t = b.obstacles[j].samples[k];
      EXPECT_EQ(s.center, t.center);
      EXPECT_EQ(s.velocity, t.velocity);
      EXPECT_TRUE(Same(s.radius, t.radius));
      EXPECT_EQ(s.size, t.size);
      EXPECT_TRUE(Same(s.yaw, t.yaw));
    }
  }
}

// dir_ names the case's record directory, which does not exist at the start.
class EpisodeRecordTest : public test::ScratchDirTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    fs::remove(dir_);
  }
};

// Runs one navigation episode from `start` under GoToGoal, recording it; returns the step results.
std::vector<StepResult> RunNavigation(NavigationEnv& env, EpisodeRecorder& recorder,
                                      const Pose2& start, std::uint64_t seed) {
  env.SetNextStart(start);
  const ResetResult reset = env.Reset(seed);
  recorder.Begin(*env.world(), reset.info, env.name(), seed);
  std::vector<StepResult> steps;
  Eigen::VectorXd obs = reset.observation;
  for (;;) {
    const Eigen::Vector2d a = GoToGoal(obs);
    steps.push_back(env.Step(a));
    recorder.Append(*env.world(), steps.back().info, a);
    obs = steps.back().observation;
    if (steps.back().terminated || steps.back().truncated) break;
  }
  return steps;
}

TEST_F(EpisodeRecordTest, RecordsEveryNavigationStepFromReset) {
  NavigationEnv env;
  EpisodeRecorder recorder;
  recorder.Reserve(env.config().max_steps);
  const std::vector<StepResult> steps = RunNavigation(env, recorder, {1.5, -1.0, 2.0}, 7);
  const EpisodeRecord& r = recorder.record();
  ASSERT_EQ(steps.back().info.reason, TerminationReason::kSuccess) << "controller too weak";
  EXPECT_EQ(r.env, "navigation");
  EXPECT_EQ(r.seed, std::optional<std::uint64_t>(7));
  EXPECT_EQ(r.dt, 0.1);
  EXPECT_EQ(r.half_extent, Eigen::Vector2d(2.5, 2.5));
  EXPECT_EQ(r.reason, TerminationReason::kSuccess);
  EXPECT_TRUE(r.success);
  ASSERT_EQ(r.num_steps(), static_cast<int>(steps.size()) + 1);
  ASSERT_EQ(r.robots.size(), 1u);
  const RobotTrack& t = r.robots[0];
  EXPECT_EQ(t.name, "robot");
  EXPECT_EQ(t.role, RobotRole::kRobot);
  EXPECT_TRUE(t.agent);
  EXPECT_EQ(t.term_names, (std::vector<std::string>{"r_s", "r_c", "r_p", "r_d", "r_v", "r_w"}));
  // Row 0: the start pose at rest, no action, no reward.
  EXPECT_EQ(r.times[0], 0.0);
  EXPECT_EQ(t.samples[0].x, 1.5);
  EXPECT_EQ(t.samples[0].y, -1.0);
  EXPECT_EQ(t.samples[0].theta, 2.0);
  EXPECT_EQ(t.samples[0].a_force, 0.0);
  EXPECT_EQ(t.samples[0].reward, 0.0);
  EXPECT_EQ(t.samples[0].d_goal, std::hypot(1.5, -1.0));
  EXPECT_EQ(t.samples[0].d_min, kInf);
  EXPECT_TRUE(std::isnan(t.samples[0].x_rel));
  // Row k: the observation, reward, terms and info of step k.
  for (std::size_t k = 1; k < r.times.size(); ++k) {
    const StepResult& s = steps[k - 1];
    const RobotSample& row = t.samples[k];
    ASSERT_EQ(row.x, s.observation[0]) << k;
    ASSERT_EQ(row.y, s.observation[1]) << k;
    ASSERT_EQ(row.v, s.observation[2]) << k;
    ASSERT_EQ(row.omega, s.observation[3]) << k;
    ASSERT_EQ(std::cos(row.theta), s.observation[4]) << k;
    ASSERT_EQ(row.reward, s.reward) << k;
    ASSERT_EQ(row.d_goal, s.info.d_goal) << k;
    ASSERT_EQ(r.times[k], s.info.time) << k;
    for (int j = 0; j < 6; ++j)
      ASSERT_EQ(t.term(static_cast<int>(k), j), s.info.terms[j]) << k;
    ASSERT_EQ(row.reason, s.info.reason) << k;
  }
  EXPECT_EQ(t.samples.back().reason, TerminationReason::kSuccess);
  EXPECT_EQ(t.term(r.num_steps() - 1, 0), 500.0);  // r_s on arrival
}

TEST_F(EpisodeRecordTest, RecordsTheClippedAction) {
  NavigationEnv env;
  EpisodeRecorder recorder;
  const ResetResult reset = env.Reset(1);
  recorder.Begin(*env.world(), reset.info, "navigation", std::nullopt);
  const Eigen::Vector2d a(3.0, -0.25);
  const StepResult s = env.Step(a);
  recorder.Append(*env.world(), s.info, a);
  EXPECT_EQ(recorder.record().robots[0].samples[1].a_force, 1.0);
  EXPECT_EQ(recorder.record().robots[0].samples[1].a_torque, -0.25);
  EXPECT_FALSE(recorder.record().seed.has_value());
  EXPECT_EQ(recorder.record().reason, TerminationReason::kNone);
  EXPECT_THROW(recorder.Append(*env.world(), s.info, Eigen::Vector3d(0, 0, 0)),
               std::invalid_argument);
}

TEST_F(EpisodeRecordTest, AppendDoesNotAllocateOnceReserved) {
  NavigationEnv env;
  EpisodeRecorder recorder;
  recorder.Reserve(env.config().max_steps);
  long during_second = -1;
  for (int episode = 0; episode < 2; ++episode) {
    env.SetNextStart({-1.8, 0.4, 0.0});
    ResetResult reset;
    env.ResetInto(3, &reset);
    StepResult step;
    Eigen::VectorXd obs = reset.observation;
    long allocations = 0;  // in the recorder's calls
    {
      const test::AllocationCounter counter;
      recorder.Begin(*env.world(), reset.info, env.name(), 3);
      allocations += counter.count();
    }
    for (int k = 0; k < env.config().max_steps; ++k) {
      const Eigen::Vector2d a = GoToGoal(obs);
      env.StepInto(a, &step);
      obs = step.observation;
      const test::AllocationCounter counter;
      recorder.Append(*env.world(), step.info, a);
      allocations += counter.count();
      if (step.terminated || step.truncated) break;
    }
    if (episode == 1) during_second = allocations;
    EXPECT_GT(recorder.record().num_steps(), 20);
  }
  EXPECT_EQ(during_second, 0);
}

// Leader (scripted, not an agent) and two followers; a moving circle and a static box.
WorldConfig Formation() {
  WorldConfig w;
  RobotConfig leader;
  leader.name = "leader";
  leader.pose = {1.0, 2.0, std::numbers::pi / 2};
  RobotConfig left;
  left.name = "left";
  left.pose = {0.0, 0.0, 0.0};
  RobotConfig right;
  right.name = "right";
  right.radius = 0.12;
  right.pose = {0.0, 0.0, std::numbers::pi / 2};
  w.robots = {leader, left, right};
  ObstacleConfig circle;
  circle.center = {-4.0, 2.0};
  circle.radius = 0.75;
  circle.motion = ObstacleMotion::kLinear;
  circle.velocity = {0.5, 0.0};
  ObstacleConfig box;
  box.shape = ObstacleShape::kBox;
  box.center = {3.0, -3.0};
  box.size = {1.0, 2.0};
  box.yaw = 0.3;
  w.obstacles = {circle, box};
  return w;
}

const std::vector<std::string> kFollowerTerms{"r_t", "r_c", "r_g"};

Info FollowerInfo(double d_goal, TerminationReason reason, double r_t) {
  Info info;
  info.term_names = kFollowerTerms;
  info.terms.resize(3);
  info.terms << r_t, -0.5, 0.25;
  info.d_min = 1.25;
  info.d_goal = d_goal;
  info.reason = reason;
  return info;
}

std::vector<RobotSpec> FormationBindings() {
  std::vector<RobotSpec> b(3);
  b[0] = {"leader", RobotRole::kLeader, -1, -1, {0.0, 0.0}};
  b[1] = {"follower_1", RobotRole::kFollower, 0, 0, {-1.0, 0.0}};
  b[2] = {"follower_2", RobotRole::kFollower, 1, 0, {-1.0, 0.0}};
  return b;
}

TEST_F(EpisodeRecordTest, FollowerSlotErrorIsInTheFollowerFrame) {
  World world(Formation());
  EpisodeRecorder recorder;
  const std::vector<RobotSpec> bindings = FormationBindings();
  const std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 0.0),
                                FollowerInfo(1.0, TerminationReason::kNone, 0.0)};
  recorder.Begin(world, bindings, infos, "formation", 42);
  const EpisodeRecord& r = recorder.record();
  // Slot 1 m behind the leader at (1, 2) heading +y: (1, 1). Seen from (0, 0):
  // heading +x -> (1, 1); heading +y -> (1, -1). theta_rel = theta_L - theta_F.
  const RobotSample& left = r.robots[1].samples[0];
  EXPECT_NEAR(left.x_rel, 1.0, 1e-15);
  EXPECT_NEAR(left.y_rel, 1.0, 1e-15);
  EXPECT_NEAR(left.theta_rel, std::numbers::pi / 2, 1e-15);
  const RobotSample& right = r.robots[2].samples[0];
  EXPECT_NEAR(right.x_rel, 1.0, 1e-15);
  EXPECT_NEAR(right.y_rel, -1.0, 1e-15);
  EXPECT_NEAR(right.theta_rel, 0.0, 1e-15);
  // The leader is not an agent: no reward, d_goal to the origin, d_min sensed.
  const RobotSample& leader = r.robots[0].samples[0];
  EXPECT_FALSE(r.robots[0].agent);
  EXPECT_TRUE(r.robots[0].term_names.empty());
  EXPECT_TRUE(std::isnan(leader.reward));
  EXPECT_TRUE(std::isnan(leader.x_rel));
  EXPECT_DOUBLE_EQ(leader.d_goal, std::hypot(1.0, 2.0));
  EdgeReading reading;
  world.Sense(0, &reading);
  EXPECT_EQ(leader.d_min, reading.d_min);
  // Followers take d_min and d_goal from their Info; the radius from the world.
  EXPECT_EQ(right.d_min, 1.25);
  EXPECT_EQ(r.robots[2].radius, 0.12);
  EXPECT_EQ(r.robots[1].term_names, kFollowerTerms);
  // Obstacles: shape, size and motion.
  ASSERT_EQ(r.obstacles.size(), 2u);
  EXPECT_EQ(r.obstacles[0].samples[0].radius, 0.75);
  EXPECT_EQ(r.obstacles[0].samples[0].velocity, Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(r.obstacles[1].shape, ObstacleShape::kBox);
  EXPECT_EQ(r.obstacles[1].samples[0].size, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(r.obstacles[1].samples[0].yaw, 0.3);
  EXPECT_EQ(r.obstacles[1].samples[0].radius, 0.0);
}

TEST_F(EpisodeRecordTest, SlotErrorMatchesTheFollowerEnvs) {
  // The recorder's Eq. 3.16 against FollowerEnv's ComputeSlotError over varied poses and slots.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  WorldConfig w = Formation();
  w.obstacles.clear();
  for (int trial = 0; trial < 50; ++trial) {
    for (RobotConfig& r : w.robots)
      r.pose = {u(rng), u(rng), u(rng)};
    World world(w);
    std::vector<RobotSpec> b = FormationBindings();
    b[1].slot = {u(rng), u(rng)};
    b[2].slot = {u(rng), u(rng)};
    const std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 0.0),
                                  FollowerInfo(1.0, TerminationReason::kNone, 0.0)};
    EpisodeRecorder recorder;
    recorder.Begin(world, b, infos, "formation", 1);
    for (int i = 1; i < 3; ++i) {
      const SlotError e = ComputeSlotError(world.robot_state(0), world.robot_state(i),
                                           b[static_cast<std::size_t>(i)].slot);
      const RobotSample& s = recorder.record().robots[static_cast<std::size_t>(i)].samples[0];
      EXPECT_NEAR(s.x_rel, e.x_rel, 1e-12);
      EXPECT_NEAR(s.y_rel, e.y_rel, 1e-12);
      EXPECT_NEAR(s.theta_rel, e.theta_rel, 1e-12);
    }
  }
}

TEST_F(EpisodeRecordTest, EpisodeOutcomeFollowsTheAgents) {
  World world(Formation());
  const std::vector<RobotSpec> bindings = FormationBindings();
  std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 1.0),
                          FollowerInfo(1.0, TerminationReason::kNone, 2.0)};
  Eigen::Matrix2d actions;
  actions << 0.5, -0.5, 0.1, 2.0;  // column i: agent i

  EpisodeRecorder recorder;
  recorder.Begin(world, bindings, infos, "formation", 1);
  world.Step();
  infos[0].reason = TerminationReason::kSuccess;
  recorder.Append(world, infos, actions);
  EXPECT_EQ(recorder.record().reason, TerminationReason::kNone);  // one agent still going
  EXPECT_FALSE(recorder.record().success);
  world.Step();
  infos[0].reason = TerminationReason::kNone;  // a done agent's later infos do not undo its end
  infos[1].reason = TerminationReason::kSuccess;
  recorder.Append(world, infos, actions);
  EXPECT_EQ(recorder.record().reason, TerminationReason::kSuccess);
  EXPECT_TRUE(recorder.record().success);
  const RobotTrack& right = recorder.record().robots[2];
  EXPECT_EQ(right.samples[1].a_force, -0.5);
  EXPECT_EQ(right.samples[1].a_torque, 1.0);  // clipped
  EXPECT_EQ(right.samples[1].reward, 2.0 - 0.5 + 0.25);
  EXPECT_EQ(recorder.record().robots[1].samples[2].reason, TerminationReason::kSuccess);

  // A collision of one agent names the episode, whatever the other does.
  recorder.Begin(world, bindings, infos, "formation", 1);
  infos[0].reason = TerminationReason::kCollision;
  infos[1].reason = TerminationReason::kNone;
  recorder.Append(world, infos, actions);
  infos[1].reason = TerminationReason::kSuccess;
  recorder.Append(world, infos, actions);
  EXPECT_EQ(recorder.record().reason, TerminationReason::kCollision);
  EXPECT_FALSE(recorder.record().success);
  recorder.SetOutcome(TerminationReason::kTimeLimit, false);
  recorder.Append(world, infos, actions);
  EXPECT_EQ(recorder.record().reason, TerminationReason::kTimeLimit);
}

TEST_F(EpisodeRecordTest, BeginRejectsBindingsThatDoNotFit) {
  World world(Formation());
  const std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 0.0),
                                FollowerInfo(1.0, TerminationReason::kNone, 0.0)};
  EpisodeRecorder recorder;
  std::vector<RobotSpec> b = FormationBindings();
  b.pop_back();
  EXPECT_THROW(recorder.Begin(world, b, infos, "formation", 1), std::invalid_argument);
  b = FormationBindings();
  b[2].agent = 0;  // agent 0 twice, agent 1 never
  try {
    recorder.Begin(world, b, infos, "formation", 1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("info 0 is bound to 2 robots"), std::string::npos)
        << e.what();
  }
  b = FormationBindings();
  b[1].leader = 1;  // its own leader
  try {
    recorder.Begin(world, b, infos, "formation", 1);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robots[1].leader"), std::string::npos) << e.what();
  }
}

TEST_F(EpisodeRecordTest, NavigationRecordRoundTripsExactly) {
  NavigationEnv env;
  EpisodeRecorder recorder;
  RunNavigation(env, recorder, {-1.2, 1.7, -2.5}, 11);
  WriteEpisodeRecord(recorder.record(), dir_);
  const EpisodeRecord back = ReadEpisodeRecord(dir_);
  ExpectSameRecord(recorder.record(), back);
  // The documented layout.
  const std::string episode = ReadTextFile(dir_ / "episode.csv");
  EXPECT_EQ(episode.substr(0, episode.find('\n')),
            "env,seed,dt,steps,reason,success,half_extent_x,half_extent_y");
  EXPECT_NE(episode.find("\nnavigation,11,0.10000000000000001,"), std::string::npos) << episode;
  const std::string robots = ReadTextFile(dir_ / "robots.csv");
  EXPECT_EQ(robots.substr(0, robots.find('\n')),
            "step,t,robot,role,agent,radius,x,y,theta,v,omega,a_force,a_torque,d_min,d_goal,"
            "x_rel,y_rel,theta_rel,reward,reason,r_s,r_c,r_p,r_d,r_v,r_w");
  EXPECT_NE(robots.find("\n0,0,robot,robot,1,0.10000000000000001,-1.2,1.7,-2.5,0,0,0,0,inf,"),
            std::string::npos);
  EXPECT_EQ(ReadTextFile(dir_ / "obstacles.csv"),
            "step,t,obstacle,shape,x,y,vx,vy,radius,size_x,size_y,yaw\n");
}

TEST_F(EpisodeRecordTest, FormationRecordRoundTripsExactly) {
  World world(Formation());
  const std::vector<RobotSpec> bindings = FormationBindings();
  std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 1.0 / 3.0),
                          FollowerInfo(0.7, TerminationReason::kNone, -0.0)};
  infos[1].d_min = kInf;
  EpisodeRecorder recorder;
  recorder.Begin(world, bindings, infos, "formation", 18446744073709551615ull);
  Eigen::Matrix2d actions;
  actions << 0.3, 1.0, -0.2, 0.7;
  for (int k = 0; k < 5; ++k) {
    world.SetAction(0, 0.8, 0.4);
    world.SetAction(1, actions(0, 0), actions(1, 0));
    world.SetAction(2, actions(0, 1), actions(1, 1));
    world.Step();
    if (k == 4) infos[1].reason = TerminationReason::kCollision;
    recorder.Append(world, infos, actions);
  }
  WriteEpisodeRecord(recorder.record(), dir_);
  const EpisodeRecord back = ReadEpisodeRecord(dir_);
  ExpectSameRecord(recorder.record(), back);
  EXPECT_EQ(back.seed, std::optional<std::uint64_t>(18446744073709551615ull));
  EXPECT_EQ(back.reason, TerminationReason::kCollision);
  EXPECT_EQ(back.obstacles[0].samples[5].center.x(), -4.0 + 0.5 * 0.5);
  // Not-applicable fields are empty: the leader's x_rel..reward and terms.
  const std::string robots = ReadTextFile(dir_ / "robots.csv");
  EXPECT_NE(robots.find(",,,,,none,,,\n"), std::string::npos) << robots;
  // A non-finite state is written as nan or -inf and read back where a numerical failure explains
  // it: the last step of a robot that ended with reason `numerical` (elsewhere it is refused:
  // ValueChecksTest).
  EpisodeRecord odd = back;
  odd.robots[1].samples[5].x_rel = kNaN;
  odd.robots[1].samples[5].x = -kInf;
  odd.robots[1].samples[5].reason = TerminationReason::kNumerical;
  odd.seed.reset();
  WriteEpisodeRecord(odd, dir_);
  ExpectSameRecord(odd, ReadEpisodeRecord(dir_));
}

// A formation whose leader is an agent: its terms and the followers' differ but share an order
// (r_t, r_g, r_o, r_vm are the followers' own, r_e, r_step the leader's); the file's columns
// follow both, and the record reads back exactly.
TEST_F(EpisodeRecordTest, RobotsWithDifferentTermsInOneOrderRoundTrip) {
  World world(Formation());
  std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 0.25),
                          FollowerInfo(0.7, TerminationReason::kNone, -0.5)};
  EpisodeRecorder recorder;
  recorder.Begin(world, FormationBindings(), infos, "formation", 7);
  for (int k = 0; k < 3; ++k) {
    world.Step();
    recorder.Append(world, infos, Eigen::Matrix2d::Zero());
  }
  EpisodeRecord r = recorder.record();
  for (std::size_t i : {1u, 2u}) {  // the followers' terms, as the follower env names them
    RobotTrack& f = r.robots[i];
    f.term_names = {"r_t", "r_c", "r_g", "r_p",  "r_d",   "r_v",
                    "r_w", "r_o", "r_s", "r_vm", "r_prox"};
    f.terms.clear();
    for (std::size_t k = 0; k < f.samples.size(); ++k)
      for (std::size_t j = 0; j < f.term_names.size(); ++j)
        f.terms.push_back(-static_cast<double>(k + i) - 0.25 * static_cast<double>(j));
  }
  RobotTrack& leader = r.robots[0];
  leader.agent = true;
  leader.term_names = {"r_c", "r_p", "r_d", "r_v", "r_w", "r_s", "r_e", "r_prox", "r_step"};
  leader.terms.clear();
  for (std::size_t k = 0; k < leader.samples.size(); ++k) {
    leader.samples[k].reward = -0.5 * static_cast<double>(k);
    for (std::size_t j = 0; j < leader.term_names.size(); ++j)
      leader.terms.push_back(static_cast<double>(k) + 0.125 * static_cast<double>(j));
  }
  WriteEpisodeRecord(r, dir_);
  ExpectSameRecord(r, ReadEpisodeRecord(dir_));
  const std::string robots = ReadTextFile(dir_ / "robots.csv");
  EXPECT_NE(robots.find(",r_t,r_c,r_g,r_p,r_d,r_v,r_w,r_o,r_s,r_vm,r_e,r_prox,r_step\n"),
            std::string::npos)
      << robots.substr(0, robots.find('\n'));
}

TEST_F(EpisodeRecordTest, WriteRejectsInconsistentRecords) {
  NavigationEnv env;
  EpisodeRecorder recorder;
  RunNavigation(env, recorder, {1.0, 1.0, 0.0}, 2);
  EpisodeRecord r = recorder.record();
  r.robots[0].samples.pop_back();
  EXPECT_THROW(WriteEpisodeRecord(r, dir_), std::invalid_argument);
  r = recorder.record();
  r.robots.push_back(r.robots[0]);
  r.robots[1].name = "other";
  std::swap(r.robots[1].term_names[0], r.robots[1].term_names[1]);
  try {
    WriteEpisodeRecord(r, dir_);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robots[1].term_names: 'r_s'"), std::string::npos)
        << e.what();
  }
  r = recorder.record();
  r.robots[0].term_names[2] = "x";  // a fixed column
  EXPECT_THROW(WriteEpisodeRecord(r, dir_), std::invalid_argument);
  // What the reader refuses: an env that is no env kind, success beside another reason.
  r = recorder.record();
  r.env = "bogus";
  EXPECT_NE(test::ErrorOf<std::invalid_argument>([&] { WriteEpisodeRecord(r, dir_); })
                .find("WriteEpisodeRecord: env: expected navigation, leader, follower or "
                      "formation, got 'bogus'"),
            std::string::npos);
  r = recorder.record();
  r.success = true;
  r.reason = TerminationReason::kTimeLimit;
  EXPECT_NE(test::ErrorOf<std::invalid_argument>([&] { WriteEpisodeRecord(r, dir_); })
                .find("WriteEpisodeRecord: success: expected true exactly when the reason is "
                      "success, got true with reason 'time_limit'"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir_));
}

// A valid record of a leader and two followers, one step long, written into `dir`.
void WriteOneStepFormationRecord(const fs::path& dir) {
  World world(Formation());
  std::vector<Info> infos{FollowerInfo(1.0, TerminationReason::kNone, 1.0),
                          FollowerInfo(1.0, TerminationReason::kNone, 1.0)};
  EpisodeRecorder recorder;
  recorder.Begin(world, FormationBindings(), infos, "formation", 5);
  world.Step();
  recorder.Append(world, infos, Eigen::Matrix2d::Zero());
  WriteEpisodeRecord(recorder.record(), dir);
}

// Writes a valid two-robot record, then replaces `from` by `to` in one of its files; expects the
// reader to fail with a message containing `expected`.
class MalformedRecordTest : public EpisodeRecordTest {
 protected:
  void ExpectError(std::string_view file, const std::string& from, const std::string& to,
                   const std::string& expected) {
    WriteOneStepFormationRecord(dir_);
    const fs::path path = dir_ / file;
    std::string text = ReadTextFile(path);
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in\n" << text;
    text.replace(at, from.size(), to);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    try {
      ReadEpisodeRecord(dir_);
      FAIL() << "no error for " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
};

TEST_F(MalformedRecordTest, GivesFileLineAndColumn) {
  ExpectError("robots.csv", "\n1,0.10000000000000001,left,follower,1,0.10000000000000001,",
              "\n1,0.10000000000000001,left,follower,1,0.10000000000000001,abc",
              "robots.csv:6: x:");
  ExpectError("robots.csv", "\n0,0,left,follower", "\n0,0,left,folower",
              "robots.csv:3: role: expected one of robot, leader, follower, got 'folower'");
  ExpectError("robots.csv", "\n1,0.10000000000000001,right,", "\n2,0.10000000000000001,right,",
              "robots.csv:7: step: expected step 1, got 2");
  ExpectError("robots.csv", "\n1,0.10000000000000001,right,", "\n1,0.2,right,",
              "robots.csv:7: t: expected the step's time 0.10000000000000001, got 0.2");
  ExpectError("robots.csv", "\n1,0.10000000000000001,right,", "\n1,0.10000000000000001,left,",
              "robots.csv:7: robot: expected robot 'right'");
  ExpectError("robots.csv", ",,,,,none,,,\n1,", ",,,,,none,,3,\n1,",
              "robots.csv:5: r_c: expected an empty field (the robot has no such term)");
  ExpectError("robots.csv", ",,,,,none,,,\n1,", ",1,,,,none,,,\n1,",
              "robots.csv:5: x_rel: expected an empty field for a robot with role 'leader'");
  ExpectError("robots.csv", "reason,r_t", "reasons,r_t", "robots.csv:1: missing column 'reason'");
  ExpectError("episode.csv", "formation,5,", "formation,-5,",
              "episode.csv:2: seed: expected an unsigned 64-bit integer");
  ExpectError("episode.csv", ",2,none,", ",3,none,",
              "robots.csv:7: expected 3 steps of 3 robots (episode.csv: steps), the file ends "
              "in step 1 after 3 rows");
  ExpectError("episode.csv", ",none,0,", ",none,yes,", "episode.csv:2: success: expected an");
  ExpectError("obstacles.csv", "\n1,0.10000000000000001,1,box", "\n1,0.10000000000000001,1,circle",
              "obstacles.csv:5: shape: expected box as in step 0, got 'circle'");
  ExpectError("obstacles.csv", "\n1,0.10000000000000001,1,", "\n1,0.10000000000000001,3,",
              "obstacles.csv:5: obstacle: expected obstacle 1, got 3");
}

TEST_F(MalformedRecordTest, AnEnvThatIsNoKindOrASuccessBesideAnotherReasonIsRefused) {
  ExpectError("episode.csv", "formation,5,", "bogus,5,",
              "episode.csv:2: env: expected an env kind (navigation, leader, follower or "
              "formation), got 'bogus'");
  ExpectError("episode.csv", ",none,0,", ",success,0,",
              "episode.csv:2: success: expected 1 with reason 'success' (success is 1 exactly "
              "when the reason is success), got 0");
  ExpectError("episode.csv", ",none,0,", ",none,1,",
              "episode.csv:2: success: expected 0 with reason 'none'");
  ExpectError("episode.csv", "formation,5,0.10000000000000001,", "formation,5,5,",
              "episode.csv:2: dt: expected 0 < dt <= 1 (s), got 5");
}

// The one-step formation record (robots.csv: leader, left, right in lines 2-4 for step 0 and 5-7
// for step 1; obstacles.csv: lines 2-3 and 4-5), changed by `change` and written; ReadChanged
// returns the error of reading it back ("" if it reads).
class ValueChecksTest : public EpisodeRecordTest {
 protected:
  std::string ReadChanged(const std::function<void(EpisodeRecord&)>& change) {
    WriteOneStepFormationRecord(dir_);
    EpisodeRecord r = ReadEpisodeRecord(dir_);
    change(r);
    fs::remove_all(dir_);
    WriteEpisodeRecord(r, dir_);
    return test::ErrorOf<InputError>([&] { ReadEpisodeRecord(dir_); });
  }
};

// Issue 29: what the renderer cannot draw got past the reader, and `rlnav video` blamed --fps: a
// shape without its own size, a robot without a radius, a time that does not move forward.
TEST_F(ValueChecksTest, AShapeOrRobotWithoutSizeAndATimeThatDoesNotAdvanceAreRefused) {
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.obstacles[1].samples[1].size.x() = 0.0;
            }).find("obstacles.csv:5: size_x: expected a size > 0 (m) for a box, got 0"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.obstacles[0].samples[0].radius = 0.0;
            }).find("obstacles.csv:2: radius: expected a radius > 0 (m) for a circle, got 0"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.robots[2].radius = 0.0;
            }).find("robots.csv:4: radius: expected a radius > 0 (m), got 0"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.times[1] = r.times[0];
            }).find("robots.csv:5: t: expected a time after step 0's 0, got 0"),
            std::string::npos);
  // The columns a shape does not use hold 0, as the recorder writes them, and are read.
  EXPECT_EQ(ReadChanged([](EpisodeRecord& r) {
              r.obstacles[0].samples[0].size = {0.0, 0.0};
              r.obstacles[1].samples[0].radius = 0.0;
            }),
            "");
}

TEST_F(ValueChecksTest, ANonFiniteOrAbsurdValueNamesFileLineAndColumn) {
  const std::string length = "expected a finite number in [-1e+07, 1e+07] (m), got ";
  EXPECT_EQ(ReadChanged([](EpisodeRecord& r) { r.robots[1].samples[1].x = kNaN; }),
            (dir_ / "robots.csv").string() + ":6: x: " + length + "'nan'");
  EXPECT_EQ(ReadChanged([](EpisodeRecord& r) { r.robots[1].samples[1].y = 1e308; }),
            (dir_ / "robots.csv").string() + ":6: y: " + length + "'1e+308'");
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.robots[2].samples[1].reward = 1e308;
            }).find("robots.csv:7: reward: expected a finite number in [-1e+12, 1e+12], got "),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.robots[1].samples[0].d_goal = kNaN;
            }).find("robots.csv:3: d_goal: expected a finite number in [0, 1e+07] (m), got 'nan'"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.robots[0].samples[1].theta = 4.0;
            }).find("robots.csv:5: theta: expected a finite number in [-pi, pi] (rad), got '4'"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.robots[1].samples[1].v = -kInf;
            }).find("robots.csv:6: v: expected a finite number in [-1e+06, 1e+06] (m/s)"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.robots[1].samples[1].a_force = 2.0;
            }).find("robots.csv:6: a_force: expected a finite number in [-1, 1], got '2'"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) { r.robots[1].terms[3] = kInf; })  // step 1, r_t
                .find("robots.csv:6: r_t: expected a finite number in [-1e+12, 1e+12], got 'inf'"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) { r.robots[2].samples[1].d_min = -kInf; })
                .find("robots.csv:7: d_min: expected a finite number in [-1e+07, 1e+07] (m) or "
                      "inf, got '-inf'"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.obstacles[0].samples[1].center.x() = 2e7;
            }).find("obstacles.csv:4: x: " + length + "'20000000'"),
            std::string::npos);
  EXPECT_NE(ReadChanged([](EpisodeRecord& r) {
              r.obstacles[1].samples[0].size.y() = -1.0;
            }).find("obstacles.csv:3: size_y: expected a finite number in [0, 1e+07] (m)"),
            std::string::npos);
  // What the library writes is read: d_min +inf without obstacles, extremes inside the bounds.
  EXPECT_EQ(ReadChanged([](EpisodeRecord& r) {
              r.robots[2].samples[1].d_min = kInf;
              r.robots[1].samples[1].x = -kMaxRecordLength;
              r.robots[1].samples[1].theta = std::numbers::pi;
            }),
            "");
}

// A numerical failure (World::numerical_failure) leaves non-finite states in the last step, which
// the recorder writes as they are: accepted there when a robot ended with reason `numerical`,
// refused in an earlier step or without that reason.
TEST_F(ValueChecksTest, NonFiniteValuesAreReadOnlyInTheLastStepOfANumericalFailure) {
  const auto failed = [](EpisodeRecord& r) {
    r.reason = TerminationReason::kNumerical;
    r.robots[1].samples[1].reason = TerminationReason::kNumerical;
    for (RobotTrack& t : r.robots) {
      t.samples[1].x = kNaN;
      t.samples[1].v = kInf;
      t.samples[1].d_min = kNaN;
    }
    r.robots[1].samples[1].reward = kNaN;
    r.robots[1].terms[4] = 1e300;
  };
  EXPECT_EQ(ReadChanged(failed), "");
  EXPECT_TRUE(std::isnan(ReadEpisodeRecord(dir_).robots[0].samples[1].x));
  EXPECT_NE(ReadChanged([&](EpisodeRecord& r) {
              failed(r);
              r.robots[2].samples[0].y = kNaN;
            }).find("robots.csv:4: y: "),
            std::string::npos);
  EXPECT_NE(ReadChanged([&](EpisodeRecord& r) {
              failed(r);
              r.reason = TerminationReason::kNone;
              r.robots[1].samples[1].reason = TerminationReason::kNone;
            }).find("robots.csv:5: x: "),
            std::string::npos);
}

// A record directory without its files names the first one the reader needs: episode.csv, then
// robots.csv (whose size bounds the steps episode.csv may claim).
TEST_F(EpisodeRecordTest, AMissingFileIsNamed) {
  const auto error = [&] {
    try {
      ReadEpisodeRecord(dir_);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  fs::remove_all(dir_);
  EXPECT_EQ(error(),
            (dir_ / "episode.csv").string() + ": cannot read file: No such file or directory");
  WriteOneStepFormationRecord(dir_);
  fs::remove(dir_ / "robots.csv");
  EXPECT_EQ(error(),
            (dir_ / "robots.csv").string() + ": cannot read file: No such file or directory");
}

TEST(RobotRole, NamesRoundTrip) {
  for (RobotRole r : {RobotRole::kRobot, RobotRole::kLeader, RobotRole::kFollower})
    EXPECT_EQ(ParseRobotRole(ToString(r)), r);
  EXPECT_EQ(ToString(RobotRole::kFollower), "follower");
  EXPECT_THROW(ParseRobotRole("boss"), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav
