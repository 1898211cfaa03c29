#include "rlnav/agents/controllers.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/env/nearest_rows_encoder.h"

namespace rlnav::agents {
namespace {

struct Outcome {
  bool success = false;
  long steps = 0;
  double d = 0.0, v = 0.0, w = 0.0;
};

Outcome RunNavigation(Policy& policy, std::uint64_t seed) {
  NavigationEnv env;
  ResetResult reset = env.Reset(seed);
  Eigen::VectorXd obs = reset.observation, action(2);
  Outcome out;
  while (true) {
    policy.Act(PolicyInput{obs, nullptr}, action);
    StepResult step = env.Step(action);
    obs = step.observation;
    ++out.steps;
    if (step.terminated || step.truncated) {
      out.success = step.info.reason == TerminationReason::kSuccess;
      out.d = step.info.d_goal;
      break;
    }
  }
  out.v = obs[2];
  out.w = obs[3];
  return out;
}

// From 20 random starts the go-to-goal controller reaches d <= 0.1 within 300 steps, and does
// so slowly enough to satisfy the leader's parking condition |v| < 0.07, |w| < 0.1.
TEST(ControllersTest, GoToGoalParksAtTheGoalFromTwentyRandomStarts) {
  GoToGoalController controller;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Outcome o = RunNavigation(controller, 1000 + seed);
    EXPECT_TRUE(o.success) << "seed " << seed;
    EXPECT_LE(o.steps, 300) << "seed " << seed;
    EXPECT_LE(o.d, 0.1) << "seed " << seed;
    EXPECT_LT(std::abs(o.v), 0.07) << "seed " << seed;
    EXPECT_LT(std::abs(o.w), 0.1) << "seed " << seed;
  }
}

TEST(ControllersTest, ApfReachesTheGoalWithoutObstaclesFromTwentyRandomStarts) {
  ApfController controller;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Outcome o = RunNavigation(controller, 2000 + seed);
    EXPECT_TRUE(o.success) << "seed " << seed;
  }
}

// Standing still, the controller keeps braking inside the park radius: zero command at rest.
TEST(ControllersTest, GoToGoalHoldsStillInsideTheParkRadius) {
  GoToGoalController controller;
  Eigen::VectorXd obs(6), action(2);
  obs << 0.03, -0.02, 0.0, 0.0, 1.0, 0.0;
  controller.Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(action[0], 0.0);
  EXPECT_EQ(action[1], 0.0);
  // Far away, facing the goal: full forward, no turn. Goal behind: reverse.
  obs << -2.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  controller.Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(action[0], 1.0);
  EXPECT_NEAR(action[1], 0.0, 1e-12);
  obs << 2.0, 0.0, 0.0, 0.0, 1.0, 0.0;
  controller.Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(action[0], -1.0);
}

// An obstacle boundary ahead and slightly left of a robot driving at the goal turns it right
// (negative torque) and slows it down; without the reading it drives straight.
TEST(ControllersTest, ApfIsRepelledByTheEdgeReading) {
  ApfController controller;
  Eigen::VectorXd obs(6), action(2);
  obs << -3.0, 0.0, 0.3, 0.0, 1.0, 0.0;  // heading +x, goal 3 m ahead
  controller.Act(PolicyInput{obs, nullptr}, action);
  EXPECT_NEAR(action[1], 0.0, 1e-12);
  const double free_force = action[0];
  EdgeReading edges;
  edges.rows.resize(2, 3);
  edges.rows << 0.0, 0.0, 10.0,  // padding row
      0.9, 0.15, std::hypot(0.9, 0.15);
  edges.d_min = edges.rows(1, 2);
  edges.num_present = 1;
  controller.Act(PolicyInput{obs, &edges}, action);
  EXPECT_LT(action[1], -0.05);
  EXPECT_LT(action[0], free_force);
}

// Leader parked (constant zero action): the follower controller drives into its slot.
TEST(ControllersTest, FollowerControllerReachesTheSlotOfAParkedLeader) {
  FollowerConfig config;
  auto encoder = std::make_shared<NearestRowsEncoder>();
  class Parked final : public Policy {
   public:
    void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action.setZero(); }
  };
  FollowerEnv env(config, encoder, [] { return std::make_unique<Parked>(); });
  FollowerController controller;
  int reached = 0;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    ResetResult reset = env.Reset(300 + seed);
    Eigen::VectorXd obs = reset.observation, action(2);
    double best = 1e9;
    for (int k = 0; k < 600; ++k) {
      controller.Act(PolicyInput{obs, nullptr}, action);
      StepResult step = env.Step(action);
      obs = step.observation;
      best = std::min(best, step.info.d_goal);
      if (step.terminated || step.truncated) break;
    }
    reached += best <= 0.05 ? 1 : 0;
  }
  EXPECT_EQ(reached, 5);
}

// The leader stands still for hold_steps, then the inner policy acts, from its own first step;
// Reset starts the schedule (and the inner policy) again.
TEST(HoldPolicyTest, ZeroForTheHeldStepsThenTheInnerPolicyAndAgainAfterReset) {
  class Counting final : public Policy {
   public:
    explicit Counting(int* resets) : resets_(resets) {}
    void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override {
      action << 0.5, static_cast<double>(++calls_);
    }
    void Reset() override {
      ++*resets_;
      calls_ = 0;
    }

   private:
    int* resets_;
    int calls_ = 0;
  };
  int resets = 0;
  HoldPolicy hold(std::make_unique<Counting>(&resets), 3);
  const Eigen::VectorXd obs = Eigen::VectorXd::Zero(22);
  Eigen::VectorXd a(2);
  for (int episode = 0; episode < 2; ++episode) {
    hold.Reset();
    EXPECT_EQ(resets, episode + 1);
    for (int k = 0; k < 3; ++k) {
      a << 9.0, 9.0;
      hold.Act(PolicyInput{obs, nullptr}, a);
      EXPECT_EQ(a, Eigen::Vector2d(0.0, 0.0)) << "held step " << k;
    }
    hold.Act(PolicyInput{obs, nullptr}, a);
    EXPECT_EQ(a, Eigen::Vector2d(0.5, 1.0));  // the inner policy's first step
    hold.Act(PolicyInput{obs, nullptr}, a);
    EXPECT_EQ(a, Eigen::Vector2d(0.5, 2.0));
  }
  EXPECT_THROW(HoldPolicy(nullptr, 1), std::invalid_argument);
  EXPECT_THROW(HoldPolicy(std::make_unique<Counting>(&resets), -1), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::agents
