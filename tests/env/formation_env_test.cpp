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

std::shared_ptr<const ObservationEncoder> Encoder() {
  return std::make_shared<NearestRowsEncoder>(10, 5, 10.0);
}

TEST(FormationEnv, TriangleHasTwoAgentsWithFollowerObservations) {
  FormationEnv env(FormationConfig{}, Encoder(), Zero());
  EXPECT_EQ(env.num_agents(), 2);
  EXPECT_EQ(env.config().slots[0], Eigen::Vector2d(-1.0, 0.75));
  EXPECT_EQ(env.config().slots[1], Eigen::Vector2d(-1.0, -0.75));
  const MultiResetResult r = env.Reset(1);
  ASSERT_EQ(r.observations.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r.observations[static_cast<std::size_t>(i)].size(), 25);
    EXPECT_TRUE(env.observation_space().Contains(r.observations[static_cast<std::size_t>(i)]));
    EXPECT_LE(env.slot_error(i).distance(), 2.0 + 1e-12);  // near_slots spawn
    const SlotError e = ComputeSlotError(env.world().robot_state(0), env.world().robot_state(1 + i),
                                         env.config().slots[i]);
    EXPECT_DOUBLE_EQ(r.observations[static_cast<std::size_t>(i)][0], e.x_rel);
  }
}

TEST(FormationEnv, ThesisSpawnPutsTheFollowersTogetherSixMetresBehind) {
  FormationConfig c;
  c.spawn = FormationSpawn::kThesis;
  FormationEnv env(c, Encoder(), Zero());
  for (int k = 0; k < 20; ++k) {
    env.Reset();
    const RobotState L = env.world().robot_state(0);
    const RobotState a = env.world().robot_state(1);
    const RobotState b = env.world().robot_state(2);
    const double cx = 0.5 * (a.x + b.x) - L.x, cy = 0.5 * (a.y + b.y) - L.y;
    EXPECT_NEAR(std::hypot(cx, cy), 6.0, 0.5 + 1e-9);
    EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 0.6, 1e-9);
  }
}

TEST(FormationEnv, DoneAgentsStopActingOthersGoOn) {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  FormationEnv env(c, Encoder(), Zero());
  env.Reset(2);
  // Follower 0 backs away from the formation at full thrust (relative boundary after a while);
  // follower 1 idles.
  Eigen::MatrixXd actions(2, 2);
  actions << -1.0, 0.0, 0.0, 0.0;
  MultiStepResult s;
  int steps = 0;
  do {
    s = env.Step(actions);
    ++steps;
  } while (!s.terminated[0] && !s.truncated[0] && steps < 600);
  ASSERT_TRUE(env.done(0));
  EXPECT_EQ(s.infos[0].reason, TerminationReason::kBoundary);
  EXPECT_FALSE(env.done(1));
  EXPECT_FALSE(s.all_done);
  const Eigen::VectorXd last = s.observations[0];
  const RobotState before = env.world().robot_state(2);  // follower 1 is robot 2
  ASSERT_EQ(before.v, 0.0);                              // nobody touched it
  s = env.Step(actions);  // agent 0's action is ignored now; agent 1 still steps
  EXPECT_EQ(s.rewards[0], 0.0);
  EXPECT_EQ(s.observations[0], last);
  EXPECT_TRUE(s.terminated[0] || s.truncated[0]);
  EXPECT_NE(s.rewards[1], 0.0);
  EXPECT_EQ(env.world().robot_state(2).x, before.x);  // the idle follower stays
  EXPECT_THROW(env.Step(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

TEST(FormationEnv, FormationSuccessTerminatesEveryoneWithTheJointReward) {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.follower.spawn_radius = 0.01;  // followers start (almost) in their slots
  c.follower.spawn_heading_spread = 0.0;
  c.follower.leader.start_radius = 1.02;  // leader 1.0-1.02 m from the goal
  FormationEnv env(c, Encoder(), Zero());
  env.Reset(3);
  // Formation success needs the leader within 0.1 m: not yet, the leader is ~1 m away.
  MultiStepResult s = env.Step(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_FALSE(s.formation_success);
  EXPECT_EQ(s.infos[0].term("r_g"), 0.0);

  // Leader parked at (0.05, 0) facing +x, both followers 1 cm from their slots.
  env.SetNextStart(Pose2{0.05, 0.0, 0.0}, {Pose2{-0.96, 0.75, 0.0}, Pose2{-0.95, -0.75, 0.0}});
  env.Reset();
  s = env.Step(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_TRUE(s.formation_success);
  EXPECT_TRUE(s.all_done);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(s.terminated[static_cast<std::size_t>(i)]);
    EXPECT_EQ(s.infos[static_cast<std::size_t>(i)].reason, TerminationReason::kSuccess);
    EXPECT_EQ(s.infos[static_cast<std::size_t>(i)].term("r_g"), 5000.0);
  }
  EXPECT_THROW(env.Step(Eigen::MatrixXd::Zero(2, 2)), std::logic_error);

  // One follower in its slot, the other 0.3 m off: no joint reward for anyone, nobody done.
  env.SetNextStart(Pose2{0.05, 0.0, 0.0}, {Pose2{-0.96, 0.75, 0.0}, Pose2{-1.25, -0.75, 0.0}});
  env.Reset();
  s = env.Step(Eigen::MatrixXd::Zero(2, 2));
  EXPECT_FALSE(s.formation_success);
  EXPECT_EQ(s.infos[0].term("r_g"), 0.0);
  EXPECT_EQ(s.infos[0].term("r_t"), 2.0);
  EXPECT_FALSE(s.terminated[0]);
}

}  // namespace
}  // namespace rlnav
