#include "rlnav/env/leader_env.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "rlnav/env/nearest_rows_encoder.h"
#include "step_until_done.h"

namespace rlnav {
namespace {

std::shared_ptr<const ObservationEncoder> Encoder() {
  return std::make_shared<NearestRowsEncoder>(10, 5, 10.0);
}

// One static circle of radius 0.5 at (5, 0), no jitter: d_min is known for any robot position.
LeaderConfig OneObstacle() {
  LeaderConfig c;
  c.obstacle_jitter = 0.0;
  c.world.obstacles.clear();
  ObstacleConfig o;
  o.center = {5.0, 0.0};
  o.radius = 0.5;
  c.world.obstacles.push_back(o);
  return c;
}

TEST(LeaderEnv, DefaultsAreTable47AndTheThesisWeights) {
  const LeaderConfig c;
  ASSERT_EQ(c.world.obstacles.size(), 5u);
  EXPECT_EQ(c.world.obstacles[0].center, Eigen::Vector2d(-4.0, 2.0));
  EXPECT_EQ(c.world.obstacles[0].velocity, Eigen::Vector2d(0.5, 0.0));
  EXPECT_EQ(c.world.obstacles[1].velocity, Eigen::Vector2d(0.0, 0.25));
  EXPECT_EQ(c.world.obstacles[4].radius, 0.8);
  EXPECT_EQ(c.world.obstacles[2].motion, ObstacleMotion::kStatic);
  EXPECT_EQ(c.world.workspace.half_extent, Eigen::Vector2d(10.0, 10.0));
  EXPECT_EQ(c.reward.park, 2000.0);
  EXPECT_EQ(c.reward.progress, 40.0);
  EXPECT_EQ(c.max_steps, 300);
}

TEST(LeaderEnv, ObservationIsEq36) {
  LeaderEnv env(OneObstacle(), Encoder());
  EXPECT_EQ(env.observation_space().size(), 6 + 15);
  env.SetNextStart(Pose2{3.0, 0.0, 0.3});
  const ResetResult r = env.Reset(1);
  EXPECT_DOUBLE_EQ(r.observation[0], 3.0);
  EXPECT_DOUBLE_EQ(r.observation[1], 0.0);
  EXPECT_DOUBLE_EQ(r.observation[2], 0.0);
  EXPECT_DOUBLE_EQ(r.observation[3], 0.0);
  EXPECT_NEAR(r.observation[4], std::cos(0.3), 1e-15);
  EXPECT_NEAR(r.observation[5], std::sin(0.3), 1e-15);
  // z: the nearest row is the circle's edge 1.5 m ahead-ish: d / 10.
  EXPECT_NEAR(r.observation[8], 0.15, 1e-9);
  EXPECT_NEAR(r.info.d_min, 1.5, 1e-9);
  EXPECT_TRUE(env.observation_space().Contains(r.observation));
}

TEST(LeaderEnv, GaussianRepulsionEq416AtHandPickedClearances) {
  for (const auto& [d_min, expected] :
       {std::pair{0.5, -100.0 * std::exp(-0.5)}, std::pair{1.5, -100.0 * std::exp(-4.5)},
        std::pair{1.6, 0.0}}) {
    LeaderEnv env(OneObstacle(), Encoder());
    env.SetNextStart(Pose2{4.5 - d_min, 0.0, std::numbers::pi / 2.0});
    env.Reset(2);
    const StepResult s = env.Step(Eigen::Vector2d(0.0, 0.0));  // stays in place
    EXPECT_NEAR(s.info.d_min, d_min, 1e-9);
    EXPECT_NEAR(s.info.term("r_prox"), expected, 1e-9) << "d_min = " << d_min;
  }
}

TEST(LeaderEnv, ParkingRewardEq49HasThreeBranches) {
  LeaderConfig c = OneObstacle();
  {  // parked: at rest 0.05 m from the goal
    LeaderEnv env(c, Encoder());
    env.SetNextStart(Pose2{0.05, 0.0, 0.0});
    env.Reset(3);
    const StepResult s = env.Step(Eigen::Vector2d(0.0, 0.0));
    EXPECT_EQ(s.info.term("r_s"), 2000.0);
    EXPECT_TRUE(s.terminated);
    EXPECT_EQ(s.info.reason, TerminationReason::kSuccess);
  }
  {  // within 0.1 m but moving at 0.5 m/s: +2, not terminal
    c.world.robots[0].v0 = 0.5;
    LeaderEnv env(c, Encoder());
    env.SetNextStart(Pose2{0.08, 0.0, std::numbers::pi});
    env.Reset(3);
    const StepResult s = env.Step(Eigen::Vector2d(0.0, 0.0));  // now at 0.03 m
    EXPECT_NEAR(s.info.d_goal, 0.03, 1e-12);
    EXPECT_EQ(s.info.term("r_s"), 2.0);
    EXPECT_FALSE(s.terminated);
  }
  {  // far: 0
    LeaderEnv env(OneObstacle(), Encoder());
    env.SetNextStart(Pose2{2.0, 0.0, 0.0});
    env.Reset(3);
    EXPECT_EQ(env.Step(Eigen::Vector2d(0.0, 0.0)).info.term("r_s"), 0.0);
  }
}

TEST(LeaderEnv, EffortUsesThePreviousActionAndStepPenaltyIsConstant) {
  LeaderEnv env(OneObstacle(), Encoder());
  env.SetNextStart(Pose2{-3.0, 3.0, 0.0});
  env.Reset(4);
  StepResult s = env.Step(Eigen::Vector2d(1.0, 0.5));
  EXPECT_EQ(s.info.term("r_e"), 0.0);  // previous action: none
  EXPECT_EQ(s.info.term("r_step"), -0.5);
  s = env.Step(Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(s.info.term("r_e"), -0.1 * (1.0 + 0.25), 1e-15);
  s = env.Step(Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(s.info.term("r_e"), 0.0);
  // Progress, distance, velocity and angular terms at the state reached.
  const RobotState st = env.world()->robot_state(0);
  const double d = std::hypot(st.x, st.y);
  EXPECT_NEAR(s.info.term("r_d"), -d, 1e-12);
  EXPECT_NEAR(s.info.term("r_w"), -0.1 * st.omega * st.omega, 1e-12);
  EXPECT_NEAR(s.info.term("r_v"), -st.v * st.v * std::exp(-0.5 * d * d), 1e-12);
  EXPECT_NEAR(s.reward, s.info.terms.sum(), 1e-12);
}

TEST(LeaderEnv, CollisionAndBoundaryTerminateWithMinus1000) {
  // The end of an episode from `start` under the constant `action`.
  auto end = [](const Pose2& start, const Eigen::Vector2d& action) {
    LeaderEnv env(OneObstacle(), Encoder());
    env.SetNextStart(start);
    env.Reset(5);
    return test::StepUntilDone(env, action);
  };
  const Eigen::Vector2d ahead(1.0, 0.0);
  // 1 m from the circle, facing it.
  const test::EpisodeEnd collision = end(Pose2{3.5, 0.0, 0.0}, ahead);
  EXPECT_EQ(collision.last.info.reason, TerminationReason::kCollision);
  EXPECT_EQ(collision.last.info.term("r_c"), -1000.0);
  EXPECT_LE(collision.last.info.d_min, 0.10);
  const test::EpisodeEnd boundary = end(Pose2{0.0, 8.5, std::numbers::pi / 2.0}, ahead);
  EXPECT_EQ(boundary.last.info.reason, TerminationReason::kBoundary);
  EXPECT_EQ(boundary.last.info.term("r_c"), -1000.0);
  const test::EpisodeEnd idle = end(Pose2{-3.0, -3.0, 0.0}, Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(idle.steps, 300);
  EXPECT_EQ(idle.last.info.reason, TerminationReason::kTimeLimit);
}

TEST(LeaderEnv, StartsFollowSection422AndObstaclesAreJittered) {
  LeaderEnv env(LeaderConfig{}, Encoder());
  bool moved = false;
  for (int i = 0; i < 200; ++i) {
    const ResetResult r = env.Reset();
    const double d = std::hypot(r.observation[0], r.observation[1]);
    EXPECT_GE(d, 1.0);
    EXPECT_LE(d, 9.0);
    EXPECT_GE(r.info.d_min, 0.5);
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector2d shift =
          env.world()->obstacle_state(j).center - LeaderConfig{}.world.obstacles[j].center;
      EXPECT_LE(shift.cwiseAbs().maxCoeff(), 1.0);
      moved = moved || shift.norm() > 0.1;
    }
  }
  EXPECT_TRUE(moved);
}

TEST(LeaderEnv, SetStartRadiusShrinksTheStartDiscFromTheNextResetAndClonesKeepTheirs) {
  LeaderEnv env(LeaderConfig{}, Encoder());
  const std::unique_ptr<Env> before = env.Clone();
  env.SetStartRadius(2.0);
  const std::unique_ptr<Env> after = env.Clone();
  double far_before = 0.0;
  for (int i = 0; i < 100; ++i) {
    const ResetResult r = env.Reset();
    const double d = std::hypot(r.observation[0], r.observation[1]);
    EXPECT_GE(d, 1.0);
    EXPECT_LE(d, 2.0);
    const ResetResult a = after->Reset();
    EXPECT_LE(std::hypot(a.observation[0], a.observation[1]), 2.0);
    const ResetResult b = before->Reset();
    far_before = std::max(far_before, std::hypot(b.observation[0], b.observation[1]));
  }
  EXPECT_GT(far_before, 5.0);  // the clone made before still draws from the 9 m disc
  EXPECT_EQ(env.config().start_radius, 2.0);
  EXPECT_THROW(env.SetStartRadius(1.0), std::invalid_argument);  // not > start_min_goal_distance
  EXPECT_THROW(env.SetStartRadius(std::nan("")), std::invalid_argument);
}

// The start curriculum is the env's config (LeaderConfig::curriculum): an env told the training
// episode draws from the curriculum's disc, the same starts as SetStartRadius with that radius
// (the mechanism `rlnav train` used before), and an env never told, or a clone, from the full one.
TEST(LeaderEnv, TheCurriculumFollowsTheTrainingEpisodeOnlyWhereItIsTold) {
  LeaderConfig c;
  c.curriculum.episodes = 10;
  c.curriculum.start_radius = 2.0;
  LeaderEnv trained(c, Encoder());
  LeaderEnv untold(c, Encoder());
  LeaderEnv by_radius(LeaderConfig{}, Encoder());
  double far_untold = 0.0;
  for (long episode = 0; episode < 14; ++episode) {
    trained.SetTrainingEpisode(episode);
    const double radius = 2.0 + std::min(1.0, episode / 10.0) * (9.0 - 2.0);
    by_radius.SetStartRadius(radius);
    const ResetResult a = trained.Reset(100 + static_cast<std::uint64_t>(episode));
    const ResetResult b = by_radius.Reset(100 + static_cast<std::uint64_t>(episode));
    EXPECT_EQ(a.observation, b.observation) << episode;
    EXPECT_LE(std::hypot(a.observation[0], a.observation[1]), radius + 1e-12);
    const ResetResult u = untold.Reset(200 + static_cast<std::uint64_t>(episode));
    far_untold = std::max(far_untold, std::hypot(u.observation[0], u.observation[1]));
  }
  EXPECT_GT(far_untold, 5.0);  // the 9 m disc
  const std::unique_ptr<Env> clone = trained.Clone();
  double far_clone = 0.0;
  for (int i = 0; i < 30; ++i) {
    const ResetResult r = clone->Reset(300 + static_cast<std::uint64_t>(i));
    far_clone = std::max(far_clone, std::hypot(r.observation[0], r.observation[1]));
  }
  EXPECT_GT(far_clone, 5.0);        // a clone starts untold: what the trainer evaluates on
  c.curriculum.start_radius = 9.5;  // beyond start_radius
  EXPECT_THROW(LeaderEnv(c, Encoder()), std::invalid_argument);
}

TEST(LeaderEnv, SameSeedSameRolloutDifferentSeedDifferent) {
  auto rollout = [](std::uint64_t seed) {
    LeaderEnv env(LeaderConfig{}, Encoder());
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> trace;
    ResetResult r = env.Reset(seed);
    trace.insert(trace.end(), r.observation.data(), r.observation.data() + r.observation.size());
    for (int k = 0; k < 300; ++k) {
      const StepResult s = env.Step(Eigen::Vector2d(u(rng), u(rng)));
      trace.insert(trace.end(), s.observation.data(), s.observation.data() + s.observation.size());
      trace.push_back(s.reward);
      if (s.terminated || s.truncated) r = env.Reset();
    }
    return trace;
  };
  EXPECT_EQ(rollout(11), rollout(11));
  EXPECT_NE(rollout(11), rollout(12));
}

}  // namespace
}  // namespace rlnav
