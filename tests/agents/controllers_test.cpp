#include "rlnav/agents/controllers.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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

// DWA (Fox et al. 1997) without obstacles reaches the goal from 20 random starts and parks there
// (its final approach is go-to-goal's), as go-to-goal does.
TEST(DwaControllerTest, ReachesAndParksAtTheGoalFromTwentyRandomStarts) {
  DwaController controller;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Outcome o = RunNavigation(controller, 3000 + seed);
    EXPECT_TRUE(o.success) << "seed " << seed;
    EXPECT_LE(o.d, 0.1) << "seed " << seed;
    EXPECT_LT(std::abs(o.v), 0.07) << "seed " << seed;
    EXPECT_LT(std::abs(o.w), 0.1) << "seed " << seed;
  }
}

EdgeReading Points(const std::vector<Eigen::Vector2d>& points) {
  EdgeReading edges;
  edges.rows.resize(static_cast<Eigen::Index>(points.size()) + 1, 3);
  edges.rows.row(0) << 0.0, 0.0, 10.0;  // a padding row, which is no obstacle
  edges.d_min = 10.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = points[i].norm();
    edges.rows.row(static_cast<Eigen::Index>(i) + 1) << points[i].x(), points[i].y(), d;
    edges.d_min = std::min(edges.d_min, d);
  }
  edges.num_present = static_cast<int>(points.size());
  return edges;
}

// Driving at the goal 3 m ahead: without obstacles it keeps straight on and speeds up; with a
// boundary point 0.7 m dead ahead the straight arcs would pass within the robot's radius, so it
// turns and keeps at least the safety margin on the arc it chose.
TEST(DwaControllerTest, TurnsAwayFromABoundaryAheadAndKeepsItsMargin) {
  DwaController controller;
  Eigen::VectorXd obs(6), action(2);
  obs << -3.0, 0.0, 0.5, 0.0, 1.0, 0.0;
  controller.Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(controller.chosen_turn_rate(), 0.0);
  EXPECT_NEAR(controller.chosen_speed(), 0.6, 1e-12);  // v + a_max dt
  EXPECT_NEAR(action[0], 1.0, 1e-12);
  EXPECT_EQ(controller.admissible_arcs(), 7 * 15);
  const EdgeReading edges = Points({{0.7, 0.0}});
  controller.Act(PolicyInput{obs, &edges}, action);
  EXPECT_GT(controller.admissible_arcs(), 0);
  EXPECT_LT(controller.admissible_arcs(), 7 * 15);
  EXPECT_GT(std::abs(controller.chosen_turn_rate()), 0.2);
  EXPECT_EQ(std::signbit(action[1]), std::signbit(controller.chosen_turn_rate()));
  // Roll the chosen arc out as the controller does: it stays 0.05 m clear of the point.
  const double v = controller.chosen_speed(), w = controller.chosen_turn_rate();
  double px = 0.0, py = 0.0, th = 0.0, clearance = 1e9;
  for (int k = 1; k <= 15; ++k) {
    px += v / w * (std::sin(th + 0.1 * w) - std::sin(th));
    py -= v / w * (std::cos(th + 0.1 * w) - std::cos(th));
    th += 0.1 * w;
    clearance = std::min(clearance, std::hypot(0.7 - px, py) - 0.1);
  }
  EXPECT_GE(clearance, 0.05);
}

// Whatever the state, the chosen (v, w) is reachable in one control step at full force and
// torque (1 m/s^2, 4 rad/s^2 for 0.1 s) and within |v| <= 2, |w| <= 4, and the action is the
// normalised acceleration that reaches it.
TEST(DwaControllerTest, StaysInsideTheDynamicWindowAndTheSpeedLimits) {
  DwaController controller;
  Eigen::VectorXd obs(6), action(2);
  for (const auto& [v, w] : {std::pair{0.0, 0.0}, std::pair{1.95, 0.0}, std::pair{0.8, 3.9},
                             std::pair{0.5, -3.0}, std::pair{2.5, 0.0}}) {
    obs << -4.0, 1.0, v, w, std::cos(0.4), std::sin(0.4);
    controller.Act(PolicyInput{obs, nullptr}, action);
    const double cv = controller.chosen_speed(), cw = controller.chosen_turn_rate();
    EXPECT_LE(std::abs(cv - v), 0.1 + 1e-12) << v << " " << w;
    EXPECT_LE(std::abs(cw - w), 0.4 + 1e-12) << v << " " << w;
    if (v <= 2.0) {
      EXPECT_LE(cv, 2.0 + 1e-12);
    }
    EXPECT_LE(std::abs(cw), 4.0 + 1e-12);
    EXPECT_GE(cv, 0.0);  // forward only by default
    EXPECT_NEAR(action[0], std::clamp((cv - v) / 0.1, -1.0, 1.0), 1e-12);
    EXPECT_NEAR(action[1], std::clamp((cw - w) / 0.4, -1.0, 1.0), 1e-12);
  }
}

// Boundary points all round within the safety margin: no arc is safe, so it brakes at full
// force; near the goal with nothing closer, it parks as go-to-goal does.
TEST(DwaControllerTest, BrakesWhenNoArcIsSafeAndParksNearTheGoal) {
  DwaController controller;
  Eigen::VectorXd obs(6), action(2);
  obs << -3.0, 0.0, 0.5, 0.0, 1.0, 0.0;
  std::vector<Eigen::Vector2d> ring;
  for (int k = 0; k < 16; ++k)
    ring.emplace_back(0.14 * std::cos(k * std::numbers::pi / 8),
                      0.14 * std::sin(k * std::numbers::pi / 8));
  const EdgeReading edges = Points(ring);
  controller.Act(PolicyInput{obs, &edges}, action);
  EXPECT_EQ(controller.admissible_arcs(), 0);
  EXPECT_EQ(action[0], -1.0);
  EXPECT_EQ(action[1], 0.0);

  obs << 0.3, 0.1, 0.2, 0.1, 1.0, 0.0;
  GoToGoalController parking;
  Eigen::VectorXd expected(2);
  parking.Act(PolicyInput{obs, nullptr}, expected);
  controller.Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(controller.admissible_arcs(), -1);
  EXPECT_EQ(action, expected);
  // An obstacle nearer than the goal keeps DWA in charge.
  const EdgeReading near = Points({{0.0, 0.3}});
  controller.Act(PolicyInput{obs, &near}, action);
  EXPECT_GE(controller.admissible_arcs(), 0);
}

// A robot already inside the safety margin, of a boundary behind it, drives away from it; it used
// to refuse every arc (each started from the current clearance) and stand still.
TEST(DwaControllerTest, LeavesABoundaryThatIsAlreadyInsideTheMargin) {
  DwaController controller;
  Eigen::VectorXd obs(6), action(2);
  obs << -3.0, 0.0, 0.0, 0.0, 1.0, 0.0;               // at rest, the goal 3 m ahead
  const EdgeReading behind = Points({{-0.12, 0.0}});  // 0.02 m of clearance
  controller.Act(PolicyInput{obs, &behind}, action);
  EXPECT_GT(controller.admissible_arcs(), 0);
  EXPECT_GT(controller.chosen_speed(), 0.0);
  EXPECT_GT(action[0], 0.0);
  // Driving on towards a boundary inside the margin stays refused.
  const EdgeReading ahead = Points({{0.12, 0.0}});
  obs << -3.0, 0.0, 0.3, 0.0, 1.0, 0.0;
  controller.Act(PolicyInput{obs, &ahead}, action);
  EXPECT_LT(action[0], 0.0);
}

TEST(DwaControllerTest, RefusesBadSettingsByName) {
  const auto message = [](DwaConfig c) {
    try {
      DwaController controller(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DwaConfig c;
  c.horizon = -1.0;
  EXPECT_EQ(message(c),
            "DwaController: horizon: expected rollout_dt to 1000 rollout_dt (s), got "
            "-1");
  c = {};
  c.turn_samples = 1;
  EXPECT_EQ(message(c), "DwaController: turn_samples: expected 2 to 101, got 1");
  c = {};
  c.max_speed = std::nan("");
  EXPECT_NE(message(c).find("DwaController: max_speed: expected > 0 (m/s)"), std::string::npos);
  c = {};
  c.limits.max_acceleration = 0.0;
  EXPECT_NE(message(c).find("limits.max_acceleration"), std::string::npos);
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

// --- ContactShield -------------------------------------------------------------------------

// Every step the same action.
class Constant final : public Policy {
 public:
  Constant(double a_force, double a_torque) : a_(a_force, a_torque) {}
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action = a_; }

 private:
  Eigen::Vector2d a_;
};

struct ShieldRun {
  TerminationReason reason = TerminationReason::kNone;
  double nearest = 1e9;  // smallest leader-follower centre distance over the episode
  double d_min = 1e9;    // smallest follower-obstacle edge distance (info.d_min)
  long steps = 0;
};

// A follower env (without obstacles unless given), the leader driven by `leader_action`, the leader
// at (3, 0) facing +x (3 m from the goal, so that no episode ends in success) and the follower at
// `follower` relative to it (m, rad); `policy` drives the follower for at most `steps` steps.
ShieldRun RunShieldEpisode(Policy& policy, Eigen::Vector2d leader_action, Pose2 follower, int steps,
                           std::vector<ObstacleConfig> obstacles = {}) {
  FollowerConfig config;
  config.leader.world.obstacles = std::move(obstacles);
  config.leader.obstacle_jitter = 0.0;
  config.leader.world.robots[0].v_max = 2.0;
  config.leader.world.robots[0].omega_max = 4.0;
  config.follower.v_max = 2.0;
  config.follower.omega_max = 4.0;
  auto encoder = std::make_shared<NearestRowsEncoder>();
  FollowerEnv env(config, encoder, [leader_action] {
    return std::make_unique<Constant>(leader_action.x(), leader_action.y());
  });
  const Pose2 poses[2] = {Pose2{3.0, 0.0, 0.0},
                          Pose2{3.0 + follower.x, follower.y, follower.theta}};
  env.SetNextStart(poses);
  ResetResult reset = env.Reset(7);
  policy.Reset();
  Eigen::VectorXd obs = reset.observation, action(2);
  ShieldRun run;
  for (int k = 0; k < steps; ++k) {
    policy.Act(PolicyInput{obs, env.edges(0)}, action);
    StepResult step = env.Step(action);
    obs = step.observation;
    ++run.steps;
    run.d_min = std::min(run.d_min, step.info.d_min);
    const World& world = *env.world();
    const RobotState l = world.robot_state(0), f = world.robot_state(1);
    run.nearest = std::min(run.nearest, std::hypot(l.x - f.x, l.y - f.y));
    if (step.terminated || step.truncated) {
      run.reason = step.info.reason;
      break;
    }
  }
  return run;
}

std::unique_ptr<ContactShield> Shielded(std::unique_ptr<Policy> inner, double margin = 0.1) {
  ContactShieldConfig config;
  config.margin = margin;
  ShieldedFollower follower;  // slot (-1, 0), radii 0.1 + 0.1, the follower scenarios' limits
  return std::make_unique<ContactShield>(std::move(inner), config, follower);
}

// A follower 2 m behind a parked leader driving straight at it at full force hits it; with the
// shield it stops short of contact + margin and is never replaced while far away.
TEST(ContactShieldTest, StopsAFollowerThatDrivesIntoAParkedLeader) {
  Constant ram(1.0, 0.0);
  const ShieldRun bare = RunShieldEpisode(ram, {0.0, 0.0}, Pose2{-2.0, 0.0, 0.0}, 100);
  EXPECT_EQ(bare.reason, TerminationReason::kCollision);
  EXPECT_LE(bare.nearest, 0.2 + 1e-9);

  auto shield = Shielded(std::make_unique<Constant>(1.0, 0.0));
  const ShieldRun guarded = RunShieldEpisode(*shield, {0.0, 0.0}, Pose2{-2.0, 0.0, 0.0}, 100);
  EXPECT_EQ(guarded.steps, 100);
  EXPECT_EQ(guarded.reason, TerminationReason::kNone);
  EXPECT_GT(guarded.nearest, 0.2 + 0.05);  // contact 0.2 m, margin 0.1 m (less the model error)
  EXPECT_GT(shield->interventions(), 0);
  EXPECT_LT(shield->interventions(), 100);  // the first steps, 2 m away, pass through
}

// A leader reversing at full force into a follower at rest 1 m behind it: the follower's own
// policy does nothing, the shield drives it out of the way.
TEST(ContactShieldTest, MovesAFollowerOutOfTheWayOfAReversingLeader) {
  Constant idle(0.0, 0.0);
  const ShieldRun bare = RunShieldEpisode(idle, {-1.0, 0.0}, Pose2{-1.0, 0.0, 0.0}, 60);
  EXPECT_EQ(bare.reason, TerminationReason::kCollision);

  auto shield = Shielded(std::make_unique<Constant>(0.0, 0.0));
  const ShieldRun guarded = RunShieldEpisode(*shield, {-1.0, 0.0}, Pose2{-1.0, 0.0, 0.0}, 60);
  EXPECT_NE(guarded.reason, TerminationReason::kCollision);
  EXPECT_GT(guarded.nearest, 0.2);
  EXPECT_GT(shield->interventions(), 0);
}

// Far from the leader (beyond range) or on a course that stays clear, the inner action passes
// through bit for bit.
TEST(ContactShieldTest, LeavesAClearActionUnchanged) {
  auto shield = Shielded(std::make_unique<Constant>(0.3, -0.7));
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(26), action(2);
  // Slot error (0.5, 0.2), theta_rel 0: the leader 1.5 m ahead, both at rest.
  obs << 0.5, 0.2, 0.0, 0.0, 0.0, 1.0, 3.0, 4.0, 0.0, 0.0, Eigen::VectorXd::Zero(16);
  shield->Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(action[0], 0.3);
  EXPECT_EQ(action[1], -0.7);
  EXPECT_EQ(shield->interventions(), 0);
  // The leader 0.25 m ahead, at rest: holding a_F = 0.3 closes in, so the action is replaced by
  // one that keeps clear, here one that backs off or brakes.
  shield->Reset();
  obs.head<2>() << -0.75, 0.0;
  shield->Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(shield->interventions(), 1);
  EXPECT_LE(action[0], 0.0);
}

// Filter on the inner policy's action gives what Act gives, step by step.
TEST(ContactShieldTest, FilterOnThePoliciesActionEqualsAct) {
  ObstacleConfig pillar;
  pillar.center = {2.0, 1.5};
  pillar.radius = 0.5;
  auto shield = Shielded(std::make_unique<Constant>(1.0, 0.05));
  const ShieldRun acted =
      RunShieldEpisode(*shield, {0.0, 0.0}, Pose2{-1.0, 0.0, std::numbers::pi / 2}, 60, {pillar});
  class Filtered final : public Policy {
   public:
    void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override {
      action << 1.0, 0.05;
      filter_.Filter(input, action);
    }
    void Reset() override { filter_.Reset(); }
    ContactShield filter_{nullptr, {}, {}};
  } filtered;
  const ShieldRun by_filter =
      RunShieldEpisode(filtered, {0.0, 0.0}, Pose2{-1.0, 0.0, std::numbers::pi / 2}, 60, {pillar});
  EXPECT_EQ(by_filter.steps, acted.steps);
  EXPECT_EQ(by_filter.d_min, acted.d_min);
  EXPECT_EQ(filtered.filter_.interventions(), shield->interventions());
  EXPECT_GT(shield->interventions(), 0);
}

// Reset forgets the previous step: after an episode and Reset, the same observations give the
// same actions as a fresh shield.
TEST(ContactShieldTest, ResetForgetsThePreviousStep) {
  auto used = Shielded(std::make_unique<Constant>(1.0, 0.0));
  auto fresh = Shielded(std::make_unique<Constant>(1.0, 0.0));
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(26), a(2), b(2);
  obs.head<10>() << -0.6, 0.1, 0.8, 0.3, 0.1, 0.99, 0.0, 0.0, -0.4, 0.5;
  for (int k = 0; k < 5; ++k)
    used->Act(PolicyInput{obs, nullptr}, a);
  used->Reset();
  obs.head<10>() << -0.7, 0.0, 0.6, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5, 0.0;
  used->Act(PolicyInput{obs, nullptr}, a);
  fresh->Act(PolicyInput{obs, nullptr}, b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(used->interventions(), 6);  // the first five and this one
}

TEST(ContactShieldTest, RefusesBadSettingsByName) {
  const auto message = [](ContactShieldConfig config, ShieldedFollower follower) {
    try {
      ContactShield shield(std::make_unique<Constant>(0.0, 0.0), config, follower);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ContactShieldConfig c;
  c.margin = -0.1;
  EXPECT_EQ(message(c, {}), "ContactShield: margin: expected a finite value >= 0, got -0.1");
  c = {};
  c.rollout_dt = 2.0;
  EXPECT_EQ(message(c, {}), "ContactShield: rollout_dt: expected 0 < value <= 1 (horizon), got 2");
  ShieldedFollower f;
  f.contact_distance = 0.0;
  EXPECT_EQ(message({}, f),
            "ContactShield: contact_distance: expected a finite value > 0, got 0.000000");
  // Without an inner policy it is a filter: Act refuses, Filter works on a given action.
  ContactShield filter(nullptr, {}, {});
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(10), action(2);
  EXPECT_THROW(filter.Act(PolicyInput{obs, nullptr}, action), std::logic_error);
}

// A follower in its slot facing an obstacle 1 m to its left drives into it at full force; with
// the shield (which reads the edge reading) it stops short of the collision distance.
TEST(ContactShieldTest, StopsAFollowerThatDrivesIntoAnObstacle) {
  ObstacleConfig pillar;
  pillar.center = {2.0, 1.5};
  pillar.radius = 0.5;
  Constant ram(1.0, 0.0);
  const Pose2 start{-1.0, 0.0, std::numbers::pi / 2};  // the slot, facing +y
  const ShieldRun bare = RunShieldEpisode(ram, {0.0, 0.0}, start, 60, {pillar});
  EXPECT_EQ(bare.reason, TerminationReason::kCollision);
  EXPECT_LE(bare.d_min, 0.1);

  auto shield = Shielded(std::make_unique<Constant>(1.0, 0.0));
  const ShieldRun guarded = RunShieldEpisode(*shield, {0.0, 0.0}, start, 60, {pillar});
  EXPECT_EQ(guarded.steps, 60);
  EXPECT_EQ(guarded.reason, TerminationReason::kNone);
  EXPECT_GT(guarded.d_min, 0.1 + 0.05);  // collision at 0.1 m, obstacle margin 0.1 m
  EXPECT_GT(shield->interventions(), 0);

  ContactShieldConfig blind;  // avoid_obstacles off: the leader only, and it is far
  blind.avoid_obstacles = false;
  ContactShield leader_only(std::make_unique<Constant>(1.0, 0.0), blind, ShieldedFollower{});
  EXPECT_EQ(RunShieldEpisode(leader_only, {0.0, 0.0}, start, 60, {pillar}).reason,
            TerminationReason::kCollision);
}

// A follower 4.4 m behind its slot that reverses leaves the +-5 m relative bound; the shield keeps
// it inside.
TEST(ContactShieldTest, KeepsAFollowerInsideTheRelativeBound) {
  Constant back(-1.0, 0.0);
  const Pose2 start{-5.4, 0.0, 0.0};  // x_rel = 4.4 m
  const ShieldRun bare = RunShieldEpisode(back, {0.0, 0.0}, start, 60);
  EXPECT_EQ(bare.reason, TerminationReason::kBoundary);
  auto shield = Shielded(std::make_unique<Constant>(-1.0, 0.0));
  const ShieldRun guarded = RunShieldEpisode(*shield, {0.0, 0.0}, start, 60);
  EXPECT_EQ(guarded.steps, 60);
  EXPECT_EQ(guarded.reason, TerminationReason::kNone);
}

// The observation of a follower at `pose` (leader frame; the leader at rest at the origin facing
// +x, far from this follower) with slot `slot`, moving at `v`.
Eigen::VectorXd FollowerObservationAt(Pose2 pose, Eigen::Vector2d slot, double v) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  const Eigen::Vector2d e(slot.x() - pose.x, slot.y() - pose.y);
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(26);
  obs.head<10>() << c * e.x() + s * e.y(), -s * e.x() + c * e.y(), v, 0.0, std::sin(-pose.theta),
      std::cos(-pose.theta), 0.0, 0.0, 0.0, 0.0;
  return obs;
}

// Two followers 1.2 m apart driving at each other at 0.5 m/s: their shields do not see each other
// unless they share a ShieldBoard; then the one acting second changes its action on the first's
// path (here to the nearest safe one, a full turn).
TEST(ContactShieldTest, FollowersOnOneBoardKeepOffEachOther) {
  const Eigen::Vector2d slot_a(-1.0, 0.75), slot_b(-1.0, -0.75);
  const Pose2 pose_a{-4.0, 0.6, -std::numbers::pi / 2}, pose_b{-4.0, -0.6, std::numbers::pi / 2};
  const Eigen::VectorXd obs_a = FollowerObservationAt(pose_a, slot_a, 0.5);
  const Eigen::VectorXd obs_b = FollowerObservationAt(pose_b, slot_b, 0.5);
  const auto make = [](Eigen::Vector2d slot) {
    ShieldedFollower f;
    f.slot = slot;
    return std::make_unique<ContactShield>(std::make_unique<Constant>(0.5, 0.0),
                                           ContactShieldConfig{}, f);
  };
  Eigen::VectorXd a(2), b(2);
  {
    auto sa = make(slot_a), sb = make(slot_b);
    sa->Act(PolicyInput{obs_a, nullptr}, a);
    sb->Act(PolicyInput{obs_b, nullptr}, b);
    EXPECT_EQ(a, Eigen::Vector2d(0.5, 0.0));  // the leader is 4 m away: nothing to avoid
    EXPECT_EQ(b, Eigen::Vector2d(0.5, 0.0));
    EXPECT_EQ(sa->interventions() + sb->interventions(), 0);
  }
  auto board = std::make_shared<ShieldBoard>(2);
  auto sa = make(slot_a), sb = make(slot_b);
  sa->JoinBoard(board, 0);
  sb->JoinBoard(board, 1);
  sa->Act(PolicyInput{obs_a, nullptr}, a);
  EXPECT_EQ(sa->interventions(), 0);  // first to act: nothing shared yet
  sb->Act(PolicyInput{obs_b, nullptr}, b);
  EXPECT_EQ(sb->interventions(), 1);
  EXPECT_EQ(b[0], 0.5);
  EXPECT_EQ(std::abs(b[1]), 1.0);
  EXPECT_THROW(sa->JoinBoard(board, 2), std::invalid_argument);
  EXPECT_THROW(ShieldBoard(0), std::invalid_argument);
}

// ShieldFollower reads the follower's slot, radii and limits from the env, and refuses an agent
// that is not a follower.
TEST(ContactShieldTest, ShieldFollowerTakesOnlyFollowers) {
  NavigationEnv navigation;
  try {
    ShieldFollower(std::make_unique<Constant>(0.0, 0.0), navigation, 0, {});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "follower_shield: agent 0 ('robot') is not a follower with a leader");
  }
  FollowerConfig config;
  config.slot = {-0.5, 0.3};
  FollowerEnv follower(config, std::make_shared<NearestRowsEncoder>(),
                       [] { return std::make_unique<Constant>(0.0, 0.0); });
  follower.Reset(1);
  auto shield = ShieldFollower(std::make_unique<Constant>(0.0, 0.0), follower, 0, {});
  ASSERT_NE(shield, nullptr);
  // Slot (-0.5, 0.3): an error of (-0.5, 0.3) with theta_rel 0 puts the leader at the follower's
  // centre, which the shield must see as a contact whatever the action.
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(10 + 15), action(2);
  obs.head<6>() << -0.5, 0.3, 0.0, 0.0, 0.0, 1.0;
  shield->Act(PolicyInput{obs, nullptr}, action);
  EXPECT_EQ(shield->interventions(), 1);
}

}  // namespace
}  // namespace rlnav::agents
