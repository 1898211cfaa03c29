#include "rlnav/env/formation_env.h"

#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace rlnav
