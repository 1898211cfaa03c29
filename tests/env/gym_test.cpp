#include "rlnav/env/gym.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/env/navigation_env.h"

namespace rlnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Box, UniformBoxContainsExactlyItsBoundedVectorsOfItsSize) {
  const Box box = Box::Uniform(3, -1.0, 2.0);
  EXPECT_EQ(box.size(), 3);
  EXPECT_EQ(box.shape(), std::vector<int>{3});
  EXPECT_TRUE(box.Contains(Eigen::Vector3d(-1.0, 2.0, 0.5)));  // bounds included
  EXPECT_FALSE(box.Contains(Eigen::Vector3d(-1.0, 2.0000001, 0.5)));
  EXPECT_FALSE(box.Contains(Eigen::Vector3d(-1.5, 0.0, 0.0)));
  EXPECT_FALSE(box.Contains(Eigen::Vector3d(0.0, std::nan(""), 0.0)));
  EXPECT_FALSE(box.Contains(Eigen::Vector2d(0.0, 0.0)));  // wrong size
  const Box unbounded = Box::Uniform(1, -kInf, kInf);
  EXPECT_TRUE(unbounded.Contains(Eigen::VectorXd::Constant(1, 1e300)));
  EXPECT_TRUE(unbounded.Contains(Eigen::VectorXd::Constant(1, kInf)));
  EXPECT_FALSE(unbounded.Contains(Eigen::VectorXd::Constant(1, std::nan(""))));
}

TEST(TerminationReason, NamesRoundTripAndAnUnknownNameListsTheChoices) {
  for (TerminationReason r :
       {TerminationReason::kNone, TerminationReason::kSuccess, TerminationReason::kCollision,
        TerminationReason::kBoundary, TerminationReason::kTimeLimit,
        TerminationReason::kLeaderFailed, TerminationReason::kNumerical}) {
    EXPECT_EQ(ParseTerminationReason(ToString(r)), r) << ToString(r);
  }
  EXPECT_EQ(ToString(TerminationReason::kTimeLimit), "time_limit");
  EXPECT_EQ(ToString(TerminationReason::kLeaderFailed), "leader_failed");
  try {
    ParseTerminationReason("crash");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "unknown termination reason 'crash' (expected none, success, collision, "
                 "boundary, time_limit, leader_failed or numerical)");
  }
}

TEST(Info, TermLooksUpByNameAndNamesTheKnownTerms) {
  const std::string names[] = {"r_a", "r_b"};
  Info info;
  info.term_names = names;
  info.terms = Eigen::Vector2d(1.5, -2.0);
  EXPECT_EQ(info.term("r_b"), -2.0);
  try {
    info.term("r_c");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "no reward term 'r_c' (terms: r_a, r_b)");
  }
}

// Reset and Step are ResetInto and StepInto with fresh results: the same numbers.
TEST(Env, ConvenienceFormsEqualTheIntoForms) {
  NavigationEnv a;
  NavigationEnv b;
  const ResetResult ra = a.Reset(7);
  ResetResult rb;
  b.ResetInto(7, &rb);
  EXPECT_EQ(ra.observation, rb.observation);
  const Eigen::Vector2d action(0.3, -0.2);
  for (int k = 0; k < 5; ++k) {
    const StepResult sa = a.Step(action);
    StepResult sb;
    b.StepInto(action, &sb);
    EXPECT_EQ(sa.observation, sb.observation);
    EXPECT_EQ(sa.reward, sb.reward);
    EXPECT_EQ(sa.info.step, k + 1);
  }
}

// The action check every env applies: size 2, finite, then clipped to [-1, 1].
TEST(Env, ActionsAreCheckedAndClipped) {
  NavigationEnv env;
  env.Reset(3);
  try {
    env.Step(Eigen::Vector3d(0.0, 0.0, 0.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "navigation: action: expected 2 values [a_F, a_T], got 3");
  }
  try {
    env.Step(Eigen::Vector2d(std::nan(""), 0.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("navigation: action: expected finite values, got [nan"),
              std::string::npos)
        << e.what();
  }
  NavigationEnv clipped;
  NavigationEnv limit;
  clipped.Reset(3);
  limit.Reset(3);
  const StepResult a = clipped.Step(Eigen::Vector2d(5.0, -7.0));
  const StepResult b = limit.Step(Eigen::Vector2d(1.0, -1.0));
  EXPECT_EQ(a.observation, b.observation);
  EXPECT_EQ(a.reward, b.reward);
}

}  // namespace
}  // namespace rlnav
