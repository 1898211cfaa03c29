#include "rlnav/env/formation_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/env/leader_env.h"
#include "rlnav/env/nearest_rows_encoder.h"

namespace rlnav {
namespace {

class ZeroPolicy final : public Policy {
 public:
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action.setZero(); }
};

PolicyFactory Zero() {
  return [] { return std::make_unique<ZeroPolicy>(); };
}

// Full thrust ahead, counting the steps it is asked to act on.
class CountingForwardPolicy final : public Policy {
 public:
  explicit CountingForwardPolicy(std::shared_ptr<int> calls) : calls_(std::move(calls)) {}
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override {
    ++*calls_;
    action << 1.0, 0.0;
  }

 private:
  std::shared_ptr<int> calls_;
};

PolicyFactory CountingForward(std::shared_ptr<int> calls) {
  return [calls] { return std::make_unique<CountingForwardPolicy>(calls); };
}

std::shared_ptr<const ObservationEncoder> Encoder() {
  return std::make_shared<NearestRowsEncoder>(10, 5, 10.0);
}

// The episode is over: every agent is done.
bool AllDone(const std::vector<StepResult>& s) {
  bool all = !s.empty();
  for (const StepResult& a : s)
    all = all && (a.terminated || a.truncated);
  return all;
}

// The formation succeeded: every agent's episode ended with success.
bool FormationSucceeded(const std::vector<StepResult>& s) {
  bool all = AllDone(s);
  for (const StepResult& a : s)
    all = all && a.info.reason == TerminationReason::kSuccess;
  return all;
}

TEST(FormationEnv, TriangleHasTwoAgentsWithFollowerObservations) {
  FormationEnv env(FormationConfig{}, Encoder(), Zero());
  EXPECT_EQ(env.num_agents(), 2);
  EXPECT_EQ(env.config().slots[0], Eigen::Vector2d(-1.0, 0.75));
  EXPECT_EQ(env.config().slots[1], Eigen::Vector2d(-1.0, -0.75));
  const std::vector<ResetResult> r = env.ResetAgents(1);
  ASSERT_EQ(r.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r[static_cast<std::size_t>(i)].observation.size(), 25);
    EXPECT_TRUE(env.observation_space().Contains(r[static_cast<std::size_t>(i)].observation));
    EXPECT_LE(env.slot_error(i).distance(), 2.0 + 1e-12);  // near_slots spawn
    const SlotError e = ComputeSlotError(env.world()->robot_state(0),
                                         env.world()->robot_state(1 + i), env.config().slots[i]);
    EXPECT_DOUBLE_EQ(r[static_cast<std::size_t>(i)].observation[0], e.x_rel);
  }
}

TEST(FormationEnv, SpecHasOneAgentPerSlotAndTheFormationsStepLimit) {
  FormationConfig c;
  c.slots = {{-1.0, 1.0}, {-1.0, -1.0}, {-2.0, 0.0}};
  c.max_steps = 321;
  FormationEnv env(c, Encoder(), Zero());
  const EnvSpec& spec = env.spec();
  EXPECT_EQ(spec.name, "formation");
  EXPECT_EQ(spec.max_steps, 321);
  EXPECT_EQ(spec.num_agents(), 3);
  ASSERT_EQ(spec.robots.size(), 4u);
  EXPECT_EQ(spec.robots[0].agent, -1);
  for (int i = 0; i < 3; ++i) {
    const RobotSpec& r = spec.robots[static_cast<std::size_t>(1 + i)];
    EXPECT_EQ(r.role, RobotRole::kFollower);
    EXPECT_EQ(r.agent, i);
    EXPECT_EQ(r.leader, 0);
    EXPECT_EQ(r.slot, c.slots[static_cast<std::size_t>(i)]);
    EXPECT_EQ(r.name, "follower_" + std::to_string(i + 1));
    EXPECT_EQ(spec.AgentRobot(i), 1 + i);
  }
  // The episode truncates at spec.max_steps for everyone (idle robots, no obstacles).
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.max_steps = 25;
  FormationEnv idle(c, Encoder(), Zero());
  idle.ResetAgents(4);
  std::vector<StepResult> s;
  int steps = 0;
  do {
    s = idle.StepAgents(Eigen::MatrixXd::Zero(2, 3));
    ++steps;
  } while (!AllDone(s));
  EXPECT_EQ(steps, 25);
  for (const StepResult& a : s)
    EXPECT_EQ(a.info.reason, TerminationReason::kTimeLimit);
  const std::vector<Pose2> too_few{Pose2{}, Pose2{}};
  EXPECT_THROW(idle.SetNextStart(too_few), std::invalid_argument);
}

TEST(FormationEnv, ThesisSpawnPutsEachFollowerOnItsSlotsSideInsideTheRelativeBound) {
  // SPEC §5: side by side 0.6 m apart, each on its own slot's side, 4.5 m behind the slots, so
  // ~5.5 m from the leader; headings the leader's +- pi/8. The preset used before Dec 2026 put
  // follower 1 (left slot) on the right and started ~39 % of episodes past the +-5 m bound.
  FormationConfig c;
  c.spawn = FormationSpawn::kThesis;
  FormationEnv env(c, Encoder(), Zero());
  for (int k = 0; k < 200; ++k) {
    env.ResetAgents();
    const RobotState L = env.world()->robot_state(0);
    const double cl = std::cos(L.theta), sl = std::sin(L.theta);
    for (int i = 0; i < 2; ++i) {
      const RobotState f = env.world()->robot_state(1 + i);
      // The follower in the leader frame.
      const double fx = cl * (f.x - L.x) + sl * (f.y - L.y);
      const double fy = -sl * (f.x - L.x) + cl * (f.y - L.y);
      EXPECT_NEAR(fx, -1.0 - 4.5, 1e-9) << "reset " << k;
      EXPECT_NEAR(fy, i == 0 ? 0.3 : -0.3, 1e-9) << "reset " << k;  // slot 0 is the left one
      EXPECT_LE(std::abs(WrapAngle(f.theta - L.theta)), std::numbers::pi / 8 + 1e-12);
      const SlotError e = env.slot_error(i);
      EXPECT_LT(std::abs(e.x_rel), c.follower.reward.relative_bound) << "reset " << k;
      EXPECT_LT(std::abs(e.y_rel), c.follower.reward.relative_bound) << "reset " << k;
      EXPECT_NEAR(std::hypot(fx, fy), 5.508, 0.001);
    }
    const RobotState a = env.world()->robot_state(1);
    const RobotState b = env.world()->robot_state(2);
    EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 0.6, 1e-9);
  }
}

TEST(FormationEnv, ThesisSpawnOrdersFollowersByTheirSlotsLateralOffset) {
  // Three slots given right, left, centre: the row is still right to left by slot.
  FormationConfig c;
  c.spawn = FormationSpawn::kThesis;
  c.slots = {{-1.0, -1.0}, {-1.0, 1.0}, {-2.0, 0.0}};
  FormationEnv env(c, Encoder(), Zero());
  env.ResetAgents(5);
  const RobotState L = env.world()->robot_state(0);
  auto lateral = [&](int i) {
    const RobotState f = env.world()->robot_state(1 + i);
    return -std::sin(L.theta) * (f.x - L.x) + std::cos(L.theta) * (f.y - L.y);
  };
  EXPECT_NEAR(lateral(0), -0.6, 1e-9);
  EXPECT_NEAR(lateral(2), 0.0, 1e-9);
  EXPECT_NEAR(lateral(1), 0.6, 1e-9);
}

TEST(FormationEnv, WithStopOnFailureDoneAgentsStopActingOthersGoOn) {
  FormationConfig c;
  c.stop_on_failure = true;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  FormationEnv env(c, Encoder(), Zero());
  env.ResetAgents(2);
  // Follower 0 backs away from the formation at full thrust (relative boundary after a while);
  // follower 1 idles.
  Eigen::MatrixXd actions(2, 2);
  actions << -1.0, 0.0, 0.0, 0.0;
  std::vector<StepResult> s;
  int steps = 0;
  do {
    s = env.StepAgents(actions);
    ++steps;
  } while (!s[0].terminated && !s[0].truncated && steps < 600);
  ASSERT_TRUE(env.done(0));
  EXPECT_EQ(s[0].info.reason, TerminationReason::kBoundary);
  EXPECT_FALSE(env.done(1));
  EXPECT_FALSE(AllDone(s));
  const Eigen::VectorXd last = s[0].observation;
  const RobotState before = env.world()->robot_state(2);  // follower 1 is robot 2
  ASSERT_EQ(before.v, 0.0);                               // nobody touched it
  s = env.StepAgents(actions);  // agent 0's action is ignored now; agent 1 still steps
  EXPECT_EQ(s[0].reward, 0.0);
  EXPECT_EQ(s[0].observation, last);
  EXPECT_TRUE(s[0].terminated || s[0].truncated);
  EXPECT_NE(s[1].reward, 0.0);
  EXPECT_EQ(env.world()->robot_state(2).x, before.x);  // the idle follower stays
  EXPECT_THROW(env.StepAgents(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

TEST(FormationEnv, AFailedFollowerIsPaidOnceAndKeepsActingByDefault) {
  FormationConfig c;  // stop_on_failure = false: Section 5.4's deployment
  ASSERT_FALSE(c.stop_on_failure);
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.max_steps = 200;
  FormationEnv env(c, Encoder(), Zero());
  env.ResetAgents(2);
  Eigen::MatrixXd actions(2, 2);
  actions << -1.0, 0.0, 0.0, 0.0;  // follower 0 backs out past the relative bound
  std::vector<StepResult> s;
  int failed_at = -1;
  double boundary_paid = 0.0;
  for (int k = 0; k < 200 && !AllDone(s); ++k) {
    s = env.StepAgents(actions);
    boundary_paid += s[0].info.term("r_c");
    if (s[0].info.term("r_c") != 0.0 && failed_at < 0) {
      failed_at = k;
      EXPECT_EQ(s[0].info.term("r_c"), c.follower.reward.boundary);
      EXPECT_FALSE(s[0].terminated);  // a failure, yet it keeps acting
      EXPECT_FALSE(env.done(0));
      EXPECT_GE(std::abs(env.slot_error(0).x_rel), c.follower.reward.relative_bound);
    }
    if (failed_at >= 0 && k == failed_at + 1) {
      EXPECT_EQ(s[0].info.term("r_c"), 0.0);           // still outside, not paid again
      EXPECT_LT(env.world()->robot_state(1).v, -1.0);  // it still obeys its action
    }
  }
  ASSERT_GE(failed_at, 0);
  EXPECT_EQ(boundary_paid, c.follower.reward.boundary);  // once in the whole episode
  EXPECT_TRUE(AllDone(s));
  EXPECT_TRUE(s[0].truncated);  // the episode ends at the step limit for everyone
  EXPECT_TRUE(s[1].truncated);
  EXPECT_EQ(s[0].info.reason, TerminationReason::kBoundary);  // counted as its failure
  EXPECT_EQ(s[1].info.reason, TerminationReason::kTimeLimit);
  EXPECT_FALSE(FormationSucceeded(s));
}

TEST(FormationEnv, RgIsPaidPerFollowerOnceAndTheFormationEndsTheEpisode) {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.follower.spawn_radius = 0.01;  // followers start (almost) in their slots
  c.follower.spawn_heading_spread = 0.0;
  c.follower.leader.start_radius = 1.02;  // leader 1.0-1.02 m from the goal
  FormationEnv env(c, Encoder(), Zero());
  env.ResetAgents(3);
  // r_g needs the leader within 0.1 m: not yet, the leader is ~1 m away.
  std::vector<StepResult> s = env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_FALSE(FormationSucceeded(s));
  EXPECT_EQ(s[0].info.term("r_g"), 0.0);

  // Leader parked at (0.05, 0) facing +x, both followers 1 cm from their slots.
  env.SetNextStart(Pose2{0.05, 0.0, 0.0}, {Pose2{-0.96, 0.75, 0.0}, Pose2{-0.95, -0.75, 0.0}});
  env.ResetAgents();
  s = env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_TRUE(FormationSucceeded(s));
  EXPECT_TRUE(AllDone(s));
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(s[static_cast<std::size_t>(i)].terminated);
    EXPECT_EQ(s[static_cast<std::size_t>(i)].info.reason, TerminationReason::kSuccess);
    EXPECT_EQ(s[static_cast<std::size_t>(i)].info.term("r_g"), 5000.0);
  }
  EXPECT_THROW(env.StepAgents(Eigen::MatrixXd::Zero(2, 2)), std::logic_error);

  // One follower in its slot, the other 0.3 m off: r_g for the one in its slot only, once.
  env.SetNextStart(Pose2{0.05, 0.0, 0.0}, {Pose2{-0.96, 0.75, 0.0}, Pose2{-1.25, -0.75, 0.0}});
  env.ResetAgents();
  s = env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_FALSE(FormationSucceeded(s));
  EXPECT_EQ(s[0].info.term("r_g"), 5000.0);
  EXPECT_EQ(s[1].info.term("r_g"), 0.0);
  EXPECT_EQ(s[0].info.term("r_t"), 2.0);
  EXPECT_FALSE(s[0].terminated);
  EXPECT_FALSE(s[1].terminated);
  s = env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_EQ(s[0].info.term("r_t"), 2.0);  // still in its slot
  EXPECT_EQ(s[0].info.term("r_g"), 0.0);  // but paid only once
}

TEST(FormationEnv, AFormationCompletedWithAFailedFollowerIsNoSuccess) {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  ObstacleConfig post;  // touching follower 0's start: a collision at the first step
  post.center = {-0.96, 0.90};
  post.radius = 0.1;
  c.follower.leader.world.obstacles.push_back(post);
  c.follower.leader.obstacle_jitter = 0.0;
  FormationEnv env(c, Encoder(), Zero());
  env.SetNextStart(Pose2{0.05, 0.0, 0.0}, {Pose2{-0.96, 0.75, 0.0}, Pose2{-0.95, -0.75, 0.0}});
  env.ResetAgents();
  const std::vector<StepResult> s = env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_TRUE(AllDone(s));  // everyone is in place: the episode is over
  EXPECT_FALSE(FormationSucceeded(s));
  EXPECT_EQ(s[0].info.reason, TerminationReason::kCollision);
  EXPECT_EQ(s[0].info.term("r_c"), c.follower.reward.collision);
  EXPECT_EQ(s[1].info.reason, TerminationReason::kSuccess);
  EXPECT_TRUE(s[0].terminated);
  EXPECT_TRUE(s[1].terminated);
}

// The leader wait schedule (leader_wait_max_steps): at rest and its policy not consulted until
// every follower is within leader_wait_slot_error of its slot, or for at most the maximum.
FormationConfig WaitConfig() {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.leader_wait_max_steps = 30;
  c.leader_wait_slot_error = 0.3;
  return c;
}

TEST(FormationEnv, TheWaitingLeaderStaysAtRestUntilTheMaximum) {
  auto calls = std::make_shared<int>(0);
  FormationEnv env(WaitConfig(), Encoder(), CountingForward(calls));
  // Follower 0 in its slot, follower 1 1 m behind its slot: it never closes in (zero actions).
  env.SetNextStart(Pose2{5.0, 0.0, 0.0}, {Pose2{4.0, 0.75, 0.0}, Pose2{3.0, -0.75, 0.0}});
  env.ResetAgents(1);
  EXPECT_TRUE(env.leader_waiting());
  for (int k = 0; k < 30; ++k) {
    env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
    EXPECT_EQ(env.world()->robot_state(0).x, 5.0) << "step " << k;
    EXPECT_EQ(env.world()->robot_state(0).v, 0.0) << "step " << k;
  }
  EXPECT_EQ(*calls, 0);
  EXPECT_TRUE(env.leader_waiting());
  env.StepAgents(Eigen::MatrixXd::Zero(2, 2));  // step 31: released by the maximum
  EXPECT_FALSE(env.leader_waiting());
  EXPECT_EQ(*calls, 1);
  EXPECT_GT(env.world()->robot_state(0).v, 0.0);
  // The next episode waits again.
  env.SetNextStart(Pose2{5.0, 0.0, 0.0}, {Pose2{4.0, 0.75, 0.0}, Pose2{3.0, -0.75, 0.0}});
  env.ResetAgents();
  EXPECT_TRUE(env.leader_waiting());
  env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_EQ(env.world()->robot_state(0).v, 0.0);
  EXPECT_EQ(*calls, 1);
}

TEST(FormationEnv, TheWaitingLeaderGoesOnceEveryFollowerIsNearItsSlot) {
  auto calls = std::make_shared<int>(0);
  FormationEnv env(WaitConfig(), Encoder(), CountingForward(calls));
  // Follower 1 starts 0.6 m behind its slot and drives towards it; follower 0 sits in its slot.
  env.SetNextStart(Pose2{5.0, 0.0, 0.0}, {Pose2{4.0, 0.75, 0.0}, Pose2{3.4, -0.75, 0.0}});
  env.ResetAgents(1);
  Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(2, 2);
  actions(0, 1) = 0.3;
  int near_at = -1;  // the first step after which follower 1 is within 0.3 m
  int moved_at = -1;
  for (int k = 0; k < 30 && moved_at < 0; ++k) {
    const std::vector<StepResult> s = env.StepAgents(actions);
    if (env.world()->robot_state(0).v > 0.0) moved_at = k;
    if (near_at < 0 && s[1].info.d_goal <= 0.3) near_at = k;
  }
  ASSERT_GE(near_at, 1);             // it took some steps to get there
  EXPECT_LT(near_at, 29);            // before the maximum would have released the leader
  EXPECT_EQ(moved_at, near_at + 1);  // released at the next step, on the sensed error
  EXPECT_EQ(*calls, 1);
  EXPECT_FALSE(env.leader_waiting());
}

TEST(FormationEnv, WithoutTheScheduleTheLeaderActsFromTheFirstStep) {
  FormationConfig c = WaitConfig();
  c.leader_wait_max_steps = 0;
  auto calls = std::make_shared<int>(0);
  FormationEnv env(c, Encoder(), CountingForward(calls));
  env.SetNextStart(Pose2{5.0, 0.0, 0.0}, {Pose2{4.0, 0.75, 0.0}, Pose2{3.0, -0.75, 0.0}});
  env.ResetAgents(1);
  EXPECT_FALSE(env.leader_waiting());
  env.StepAgents(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_EQ(*calls, 1);
  EXPECT_GT(env.world()->robot_state(0).v, 0.0);
}

// --- the leader as an agent (leader_agent) ---

// A go-to-goal controller on the leader observation (Eq. 3.6: [X, Y, v, w, cos, sin, z]): what
// the scripted leader would do, fed from inside (as the env's policy) or from outside (as the
// leader agent's action).
void GoToGoal(const Eigen::Ref<const Eigen::VectorXd>& o, Eigen::Ref<Eigen::VectorXd> a) {
  const double heading = std::atan2(o[5], o[4]);
  const double bearing = std::atan2(-o[1], -o[0]);
  const double turn = std::remainder(bearing - heading, 2.0 * std::numbers::pi);
  const double d = std::hypot(o[0], o[1]);
  a[0] = std::clamp(0.6 * d - 1.2 * o[2], -1.0, 1.0);
  a[1] = std::clamp(2.0 * turn - 0.5 * o[3], -1.0, 1.0);
}

class GoToGoalPolicy final : public Policy {
 public:
  void Act(const PolicyInput& in, Eigen::Ref<Eigen::VectorXd> action) override {
    GoToGoal(in.observation, action);
  }
};

// A leader that circles (never parks): a constant action.
class CirclePolicy final : public Policy {
 public:
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action << 0.4, 0.3; }
};

// A follower controller on its observation (Eq. 4.18: [x_g, y_g, v_F, w_F, ...]): drives towards
// the slot, so that the followers move and their terms vary.
Eigen::Vector2d FollowerAction(const Eigen::VectorXd& o) {
  return {std::clamp(0.8 * o[0] - 0.8 * o[2], -1.0, 1.0),
          std::clamp(1.5 * o[1] - 0.3 * o[3], -1.0, 1.0)};
}

FormationConfig LeaderAgentConfig() {
  FormationConfig c;
  c.leader_agent = true;
  return c;
}

TEST(FormationEnvLeaderAgent, TheLeaderIsAgentZeroWithItsOwnSpaceAndTerms) {
  FormationEnv env(LeaderAgentConfig(), Encoder(), PolicyFactory{});  // no leader policy needed
  const EnvSpec& spec = env.spec();
  ASSERT_EQ(env.num_agents(), 3);
  EXPECT_EQ(spec.robots[0].role, RobotRole::kLeader);
  EXPECT_EQ(spec.robots[0].agent, 0);
  EXPECT_EQ(spec.robots[1].agent, 1);
  EXPECT_EQ(spec.robots[2].agent, 2);
  EXPECT_FALSE(spec.observations_alike());
  EXPECT_EQ(spec.ObservationSpaceOf(0).size(), 6 + 15);   // Eq. 3.6 with the 15-d test encoder
  EXPECT_EQ(spec.ObservationSpaceOf(1).size(), 10 + 15);  // Eq. 4.18
  EXPECT_EQ(spec.ObservationSpaceOf(2).size(), 10 + 15);
  EXPECT_EQ(spec.observation_space.size(), 25);  // the followers'
  EXPECT_THROW(spec.ObservationSpaceOf(3), std::out_of_range);
  // The leader env's terms, r_s after r_w (an order the followers' terms share: one record file
  // holds both).
  const std::vector<std::string> leader_terms{"r_c", "r_p", "r_d",    "r_v",   "r_w",
                                              "r_s", "r_e", "r_prox", "r_step"};
  EXPECT_EQ(spec.RewardTermsOf(0), leader_terms);
  EXPECT_EQ(spec.RewardTermsOf(1), spec.reward_terms);
  EXPECT_EQ(spec.RewardTermsOf(1).size(), 11u);

  const std::vector<ResetResult> r = env.ResetAgents(4);
  ASSERT_EQ(r.size(), 3u);
  const RobotState leader = env.world()->robot_state(0);
  const Eigen::VectorXd& o = r[0].observation;
  ASSERT_EQ(o.size(), 21);
  EXPECT_EQ(o[0], leader.x);
  EXPECT_EQ(o[1], leader.y);
  EXPECT_EQ(o[2], 0.0);  // at rest
  EXPECT_EQ(o[4], std::cos(leader.theta));
  EXPECT_EQ(o[5], std::sin(leader.theta));
  Eigen::VectorXd z(15);
  Encoder()->Encode(env.edges(0)->rows, z);
  EXPECT_EQ(o.tail(15), z);
  EXPECT_TRUE(spec.ObservationSpaceOf(0).Contains(o));
  EXPECT_EQ(r[0].info.term_names.size(), 9u);
  EXPECT_EQ(r[0].info.d_goal, std::hypot(leader.x, leader.y));
  for (int i = 1; i < 3; ++i) {
    EXPECT_TRUE(spec.ObservationSpaceOf(i).Contains(r[static_cast<std::size_t>(i)].observation));
    EXPECT_EQ(r[static_cast<std::size_t>(i)].info.term_names.size(), 11u);
    EXPECT_LE(env.slot_error(i).distance(), 2.0 + 1e-12);
  }
  EXPECT_THROW(env.slot_error(0), std::out_of_range);  // the leader has no slot
  EXPECT_THROW(env.StepAgents(Eigen::MatrixXd::Zero(2, 2)), std::invalid_argument);
  Eigen::MatrixXd bad = Eigen::MatrixXd::Zero(2, 3);
  bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
  try {
    env.StepAgents(bad);
    ADD_FAILURE() << "a NaN leader action was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("formation: leader: action: expected finite"),
              std::string::npos)
        << e.what();
  }
}

TEST(FormationEnvLeaderAgent, ConfigRefusesAnotherCollisionDistanceThanTheLeaderFailures) {
  FormationConfig c = LeaderAgentConfig();
  c.leader_reward.collision_distance = 0.2;
  try {
    FormationEnv env(c, Encoder(), PolicyFactory{});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leader_reward.collision_distance"), std::string::npos)
        << e.what();
  }
  c.leader_agent = false;  // unused without a leader agent
  EXPECT_NO_THROW(FormationEnv(c, Encoder(), Zero()));
  EXPECT_THROW(FormationEnv(c, Encoder(), PolicyFactory{}), std::invalid_argument);
  // The start schedule holds an env-driven leader: with a leader agent it is refused.
  c = LeaderAgentConfig();
  c.leader_wait_max_steps = 20;
  try {
    FormationEnv env(c, Encoder(), PolicyFactory{});
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leader_wait_max_steps: expected 0 with leader_agent"),
              std::string::npos)
        << e.what();
  }
}

// The leader env with the formation's leader scene and the leader agent's reward.
LeaderConfig LeaderEnvOf(const FormationConfig& c) {
  LeaderConfig l;
  static_cast<LeaderScene&>(l) = c.follower.leader;
  l.reward = c.leader_reward;
  l.max_steps = c.max_steps;
  return l;
}

// Same leader start, same actions: the leader agent's observation, reward, every term, d_min,
// d_goal and ending are the leader env's, bit for bit (the followers start far behind, so that
// they do not appear in its sensor; robots_as_obstacles is off).
TEST(FormationEnvLeaderAgent, RewardTermsAndEndingEqualTheLeaderEnvsForTheSameState) {
  FormationConfig c = LeaderAgentConfig();
  c.leader_reward.effort = -0.3;  // non-default weights are the leader agent's, not the defaults
  c.leader_reward.progress = 35.0;
  for (const Pose2 start : {Pose2{-6.0, 5.0, -0.4}, Pose2{6.5, -1.0, 2.5}, Pose2{1.5, 0.4, 3.0}}) {
    SCOPED_TRACE(start.x);
    FormationEnv formation(c, Encoder(), PolicyFactory{});
    LeaderEnv leader(LeaderEnvOf(c), Encoder());
    const std::vector<Pose2> poses{start, Pose2{-9.0, -9.0, 0.0}, Pose2{-9.0, 9.0, 0.0}};
    formation.SetNextStart(poses);
    leader.SetNextStart(start);
    const std::vector<ResetResult> fr = formation.ResetAgents(11);  // same seed: same jitter
    const ResetResult lr = leader.Reset(11);
    ASSERT_EQ(fr[0].observation, lr.observation);
    EXPECT_EQ(fr[0].info.d_min, lr.info.d_min);
    Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(2, 3);
    Eigen::VectorXd obs = lr.observation;
    int steps = 0;
    bool nonzero_terms[9] = {};
    for (; steps < 300; ++steps) {
      Eigen::VectorXd a(2);
      GoToGoal(obs, a);
      a[1] += 0.4 * std::sin(0.13 * steps);  // not a perfect controller: effort and turning vary
      actions(0, 0) = a[0];
      actions(1, 0) = a[1];
      const std::vector<StepResult> fs = formation.StepAgents(actions);
      const StepResult ls = leader.Step(a);
      const StepResult& f = fs[0];
      ASSERT_EQ(f.observation, ls.observation) << "step " << steps;
      ASSERT_EQ(f.info.terms.size(), 9);
      for (const std::string& name : ls.info.term_names)
        ASSERT_EQ(f.info.term(name), ls.info.term(name)) << name << ", step " << steps;
      ASSERT_EQ(f.reward, ls.reward);
      ASSERT_EQ(f.info.d_min, ls.info.d_min);
      ASSERT_EQ(f.info.d_goal, ls.info.d_goal);
      ASSERT_EQ(f.terminated, ls.terminated);
      ASSERT_EQ(f.truncated, ls.truncated);
      ASSERT_EQ(f.info.reason, ls.info.reason);
      for (int j = 0; j < 9; ++j)
        nonzero_terms[j] = nonzero_terms[j] || ls.info.terms[j] != 0.0;
      obs = ls.observation;
      if (ls.terminated || ls.truncated) break;
    }
    EXPECT_GT(steps, 10);
    for (int j : {2, 3, 4, 5, 6, 8})  // r_p, r_d, r_v, r_w, r_e, r_step were exercised
      EXPECT_TRUE(nonzero_terms[j]) << j;
  }
}

TEST(FormationEnvLeaderAgent, AParkedLeaderIsDoneHeldAtRestAndTheFollowersGoOn) {
  FormationConfig c = LeaderAgentConfig();
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.follower.leader.world.robots[0].v0 = 0.05;  // m/s: slow enough to count as parked
  FormationEnv env(c, Encoder(), PolicyFactory{});
  env.SetNextStart(Pose2{0.02, 0.0, 0.0}, {Pose2{-2.0, 0.75, 0.0}, Pose2{-2.0, -0.75, 0.0}});
  env.ResetAgents();
  std::vector<StepResult> s = env.StepAgents(Eigen::MatrixXd::Zero(2, 3));
  EXPECT_TRUE(s[0].terminated);
  EXPECT_EQ(s[0].info.reason, TerminationReason::kSuccess);
  EXPECT_EQ(s[0].info.term("r_s"), c.leader_reward.park);
  EXPECT_TRUE(env.done(0));
  EXPECT_FALSE(env.done(1));
  EXPECT_FALSE(s[1].terminated || s[1].truncated);
  const double v_parked = env.world()->robot_state(0).v;
  EXPECT_NEAR(v_parked, 0.05, 1e-12);  // no force: still coasting

  // Done: its column is ignored (even a NaN) and the env brakes it to rest in one step.
  Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(2, 3);
  actions(0, 0) = std::numeric_limits<double>::quiet_NaN();
  s = env.StepAgents(actions);
  EXPECT_NEAR(env.world()->robot_state(0).v, 0.0, 1e-12);
  EXPECT_EQ(s[0].reward, 0.0);
  EXPECT_TRUE(s[0].terminated);
  EXPECT_EQ(s[0].info.reason, TerminationReason::kSuccess);
  const RobotState held = env.world()->robot_state(0);
  for (int k = 0; k < 20; ++k)
    s = env.StepAgents(actions);
  EXPECT_NEAR(env.world()->robot_state(0).x, held.x, 1e-9);
  EXPECT_LE(std::hypot(held.x, held.y), 0.1);
  EXPECT_FALSE(s[1].terminated || s[1].truncated);  // the followers are not yet in their slots
}

TEST(FormationEnvLeaderAgent, TheFormationCompletingEndsTheLeaderWithSuccessToo) {
  FormationConfig c = LeaderAgentConfig();
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  FormationEnv env(c, Encoder(), PolicyFactory{});
  c.follower.leader.world.robots[0].v0 = 0.08;  // m/s: too fast to be parked
  FormationEnv moving(c, Encoder(), PolicyFactory{});
  // Leader 5 cm from the goal, followers in their slots.
  for (FormationEnv* e : {&env, &moving}) {
    e->SetNextStart(Pose2{0.05, 0.0, 0.0}, {Pose2{-0.96, 0.75, 0.0}, Pose2{-0.95, -0.75, 0.0}});
    e->ResetAgents();
    const std::vector<StepResult> s = e->StepAgents(Eigen::MatrixXd::Zero(2, 3));
    ASSERT_TRUE(AllDone(s));
    EXPECT_TRUE(FormationSucceeded(s));
    EXPECT_TRUE(s[0].terminated);
    // At rest it is parked as well (r_s = park); moving, only near the goal (r_s = near_goal),
    // and the formation ends its episode with success all the same.
    EXPECT_EQ(s[0].info.term("r_s"), e == &env ? c.leader_reward.park : c.leader_reward.near_goal);
    EXPECT_THROW(e->StepAgents(Eigen::MatrixXd::Zero(2, 3)), std::logic_error);
  }
}

TEST(FormationEnvLeaderAgent, ALeaderCollisionOrBoundaryTerminatesItAndTheFollowersAsLeaderFailed) {
  FormationConfig c = LeaderAgentConfig();
  c.follower.leader.world.obstacles.clear();
  ObstacleConfig post;  // its edge 0.08 m from the leader's centre: a collision at once
  post.center = {3.0, 0.38};
  post.radius = 0.3;
  c.follower.leader.world.obstacles.push_back(post);
  c.follower.leader.obstacle_jitter = 0.0;
  FormationEnv env(c, Encoder(), PolicyFactory{});
  env.SetNextStart(Pose2{3.0, 0.0, 0.0}, {Pose2{2.0, 0.75, 0.0}, Pose2{2.0, -0.75, 0.0}});
  env.ResetAgents();
  std::vector<StepResult> s = env.StepAgents(Eigen::MatrixXd::Zero(2, 3));
  EXPECT_TRUE(s[0].terminated);
  EXPECT_EQ(s[0].info.reason, TerminationReason::kCollision);
  EXPECT_EQ(s[0].info.term("r_c"), c.leader_reward.collision);
  for (int i = 1; i < 3; ++i) {
    EXPECT_TRUE(s[static_cast<std::size_t>(i)].truncated);
    EXPECT_EQ(s[static_cast<std::size_t>(i)].info.reason, TerminationReason::kLeaderFailed);
  }
  EXPECT_THROW(env.StepAgents(Eigen::MatrixXd::Zero(2, 3)), std::logic_error);

  // At the boundary: full force towards +x from 9.85 m.
  env.SetNextStart(Pose2{9.85, 0.0, 0.0}, {Pose2{8.85, 0.75, 0.0}, Pose2{8.85, -0.75, 0.0}});
  env.ResetAgents();
  Eigen::MatrixXd push = Eigen::MatrixXd::Zero(2, 3);
  push(0, 0) = 1.0;
  for (int k = 0; k < 20 && !env.done(0); ++k)
    s = env.StepAgents(push);
  EXPECT_TRUE(s[0].terminated);
  EXPECT_EQ(s[0].info.reason, TerminationReason::kBoundary);
  EXPECT_EQ(s[0].info.term("r_c"), c.leader_reward.collision);
  EXPECT_EQ(s[1].info.reason, TerminationReason::kLeaderFailed);

  // The step limit truncates the leader as everyone.
  c.max_steps = 5;
  c.follower.leader.world.obstacles.clear();
  FormationEnv short_env(c, Encoder(), PolicyFactory{});
  short_env.SetNextStart(Pose2{-4.0, 0.0, 0.0}, {Pose2{-5.0, 0.75, 0.0}, Pose2{-5.0, -0.75, 0.0}});
  short_env.ResetAgents();
  for (int k = 0; k < 5; ++k)
    s = short_env.StepAgents(Eigen::MatrixXd::Zero(2, 3));
  EXPECT_TRUE(AllDone(s));
  EXPECT_TRUE(s[0].truncated);
  EXPECT_EQ(s[0].info.reason, TerminationReason::kTimeLimit);
}

// Runs the inside-driven env (its leader policy `inside`) and the leader-agent env fed the same
// policy's actions from outside, the followers acting alike in both, and checks that every robot
// and every follower result are the same bit for bit until the leader agent's episode ends (a
// parked leader agent is then held, the scripted one acts on). Returns the steps compared and
// whether the leader agent parked.
std::pair<int, bool> CompareInsideAndOutside(FormationConfig c, const PolicyFactory& inside,
                                             std::uint64_t seed) {
  c.leader_agent = false;
  FormationEnv a(c, Encoder(), inside);
  c.leader_agent = true;
  FormationEnv b(c, Encoder(), PolicyFactory{});
  std::unique_ptr<Policy> outside = inside();
  const std::vector<ResetResult> ra = a.ResetAgents(seed);
  const std::vector<ResetResult> rb = b.ResetAgents(seed);
  std::vector<Eigen::VectorXd> obs_a, obs_b;
  for (const ResetResult& r : ra)
    obs_a.push_back(r.observation);
  for (const ResetResult& r : rb)
    obs_b.push_back(r.observation);
  EXPECT_EQ(obs_a[0], obs_b[1]);
  EXPECT_EQ(obs_a[1], obs_b[2]);
  outside->Reset();
  Eigen::MatrixXd actions_a(2, 2), actions_b(2, 3);
  int steps = 0;
  bool parked = false;
  for (;; ++steps) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d f = FollowerAction(obs_a[static_cast<std::size_t>(i)]);
      for (int j = 0; j < 2; ++j) {
        actions_a(j, i) = f[j];
        actions_b(j, 1 + i) = f[j];
      }
    }
    Eigen::VectorXd leader_action(2);
    outside->Act(PolicyInput{obs_b[0], b.edges(0)}, leader_action);
    actions_b.col(0) = leader_action;
    const std::vector<StepResult> sa = a.StepAgents(actions_a);
    const std::vector<StepResult> sb = b.StepAgents(actions_b);
    for (int r = 0; r < 3; ++r) {
      const RobotState x = a.world()->robot_state(r), y = b.world()->robot_state(r);
      EXPECT_TRUE(x.x == y.x && x.y == y.y && x.theta == y.theta && x.v == y.v &&
                  x.omega == y.omega)
          << "robot " << r << " step " << steps;
    }
    for (int i = 0; i < 2; ++i) {
      const StepResult& x = sa[static_cast<std::size_t>(i)];
      const StepResult& y = sb[static_cast<std::size_t>(1 + i)];
      EXPECT_EQ(x.observation, y.observation) << "follower " << i << " step " << steps;
      EXPECT_EQ(x.info.terms, y.info.terms);
      EXPECT_EQ(x.reward, y.reward);
      EXPECT_EQ(x.terminated, y.terminated);
      EXPECT_EQ(x.truncated, y.truncated);
      EXPECT_EQ(x.info.reason, y.info.reason);
      EXPECT_EQ(x.info.d_min, y.info.d_min);
      EXPECT_EQ(x.info.d_goal, y.info.d_goal);
    }
    if (::testing::Test::HasFailure()) break;
    obs_a = {sa[0].observation, sa[1].observation};
    obs_b = {sb[0].observation, sb[1].observation, sb[2].observation};
    if (AllDone(sa)) {
      EXPECT_TRUE(AllDone(sb));
      ++steps;
      break;
    }
    if (b.done(0)) {  // the leader agent's episode ended: the two envs part here
      parked = sb[0].info.reason == TerminationReason::kSuccess;
      ++steps;
      break;
    }
  }
  return {steps, parked};
}

TEST(FormationEnvLeaderAgent, FedTheScriptedLeadersActionsItReproducesTheInsideDrivenEpisode) {
  FormationConfig c;
  // A leader that parks: equal up to the park; the episode is long enough to get there.
  const auto [steps, parked] = CompareInsideAndOutside(
      c, [] { return std::make_unique<GoToGoalPolicy>(); }, 21);
  EXPECT_TRUE(parked);
  EXPECT_GT(steps, 30);
  // A leader that never parks (nor meets an obstacle): the whole episode, to the step limit, is
  // the same.
  c.max_steps = 150;
  c.follower.leader.world.obstacles.clear();
  const auto [all_steps, circled_parked] = CompareInsideAndOutside(
      c, [] { return std::make_unique<CirclePolicy>(); }, 22);
  EXPECT_FALSE(circled_parked);
  EXPECT_EQ(all_steps, 150);
}

}  // namespace
}  // namespace rlnav
