// `rlnav bench SCENARIO [--steps N]` end to end.
#include <string>

#include <gtest/gtest.h>

#include "command.h"

namespace rlnav {
namespace {

using BenchCommandTest = test::CommandTest;

TEST_F(BenchCommandTest, PrintsStepsPerSecond) {
  const test::CommandResult run = Run("bench dense_moving --steps 300");
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("scenario: dense_moving (leader, 14 obstacles)"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("steps: 300 in "), std::string::npos) << run.out;
  const std::size_t at = run.out.find("steps/s: ");
  ASSERT_NE(at, std::string::npos) << run.out;
  EXPECT_GT(std::stol(run.out.substr(at + 9)), 0);

  const test::CommandResult formation = Run("bench triangle_near_slots --steps 100");
  EXPECT_EQ(formation.code, 0) << formation.err;
  EXPECT_NE(formation.out.find("steps/s: "), std::string::npos) << formation.out;

  const test::CommandResult zero = Run("bench navigation --steps 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("--steps: expected 1 to 1000000000, got 0"), std::string::npos)
      << zero.err;
  const test::CommandResult help = Run("bench --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--steps"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace rlnav
