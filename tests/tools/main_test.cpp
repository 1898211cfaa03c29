// The `rlnav` program itself (tools/main.cpp): its commands, version, and the exit-code contract
// (0 success, 2 bad input, 1 failure) with the nearest command suggested for a typo.
#include <string>

#include <gtest/gtest.h>

#include "command.h"

namespace rlnav {
namespace {

class MainTest : public test::CommandTest {};

TEST_F(MainTest, HelpListsEveryCommandAndVersionIsThePackages) {
  test::CommandResult r = Run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* command : {"fidelity", "rollout", "train", "eval", "run", "encoder", "check",
                              "bench", "plot", "video", "metrics"}) {
    EXPECT_NE(r.out.find("\n  " + std::string(command) + " "), std::string::npos) << command;
  }
  r = Run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "rlnav 0.1.0\n");
}

TEST_F(MainTest, BadInputExitsTwoWithTheReason) {
  test::CommandResult r = Run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("A subcommand is required"), std::string::npos) << r.err;
  // A typo in a nested command: the nearest one of that level.
  r = Run("encoder trian");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "rlnav: error: unknown command 'trian' for 'rlnav encoder'; did you mean "
            "'train'?\n");
  // A command's positional argument is the command's to judge, not a command name.
  r = Run("check runn");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.find("rlnav: error: unknown scenario 'runn' (built-in: "), 0u) << r.err;
  // An unknown flag, and a flag value the command refuses (UsageError).
  r = Run("check navigation --frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  r = Run("eval navigation --policy go-to-goal --episodes 0 --out e");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "rlnav: error: --episodes: expected 1 to 10000, got 0\n");
}

TEST_F(MainTest, SuccessExitsZero) {
  const test::CommandResult r = Run("check navigation");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

}  // namespace
}  // namespace rlnav
