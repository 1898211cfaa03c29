// `rlnav check SCENARIO` end to end: exit codes and messages of the real binary.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "command.h"

namespace rlnav {
namespace {

using test::CommandResult;

using CheckCommandTest = test::CommandTest;

TEST_F(CheckCommandTest, BuiltinNameAndPathPassWithExitZero) {
  const CommandResult by_name = Run("check leader_deploy");
  EXPECT_EQ(by_name.code, 0) << by_name.err;
  EXPECT_NE(by_name.out.find("scenario: leader_deploy"), std::string::npos) << by_name.out;
  EXPECT_NE(by_name.out.find("4 obstacles"), std::string::npos) << by_name.out;
  EXPECT_NE(by_name.out.find("[passed] reset_determinism"), std::string::npos) << by_name.out;
  EXPECT_NE(by_name.out.find("CheckEnv: passed"), std::string::npos) << by_name.out;

  const CommandResult by_path = Run(
      "check " + (std::filesystem::path(RLNAV_SOURCE_DIR) / "scenarios/navigation.yaml").string());
  EXPECT_EQ(by_path.code, 0) << by_path.err;
  EXPECT_NE(by_path.out.find("observation: 6, action: 2"), std::string::npos) << by_path.out;

  // A formation runs the multi-agent checks (PettingZoo's parallel_api_test, in C++).
  const CommandResult formation = Run("check triangle_thesis");
  EXPECT_EQ(formation.code, 0) << formation.err;
  EXPECT_NE(formation.out.find("agents: 2, observation: 26, action: 2"), std::string::npos)
      << formation.out;
  EXPECT_NE(formation.out.find("[passed] done_agents_frozen"), std::string::npos) << formation.out;
  EXPECT_NE(formation.out.find("[passed] clone"), std::string::npos) << formation.out;
  EXPECT_NE(formation.out.find("CheckEnv: passed"), std::string::npos) << formation.out;

  const CommandResult leader_agent = Run("check triangle_leader_agent");
  EXPECT_EQ(leader_agent.code, 0) << leader_agent.err;
  EXPECT_NE(leader_agent.out.find("agents: 3, observation: 22/26/26, action: 2"), std::string::npos)
      << leader_agent.out;
  EXPECT_NE(leader_agent.out.find("CheckEnv: passed"), std::string::npos) << leader_agent.out;
}

struct BadFile {
  const char* name;
  std::string text;
  std::string message;  // expected in stderr
};

TEST_F(CheckCommandTest, MalformedFilesExitTwoWithTheirMessage) {
  const BadFile cases[] = {
      {"unknown_key.yaml", "env: leader\nconfig: {max_step: 3}\n",
       "unknown_key.yaml:2:10: config.max_step: unknown key"},
      {"wrong_type.yaml", "env: leader\nconfig: {max_steps: [3]}\n",
       "wrong_type.yaml:2:10: config.max_steps: expected an integer, got a list of 1 item"},
      {"negative_radius.yaml",
       "env: leader\nconfig:\n  world:\n    obstacles: [{center: [1, 1], radius: -1}]\n",
       "negative_radius.yaml:4:42: config.world.obstacles[0].radius: expected 0.001 <= value <= "
       "10000000 (m)"},
      {"no_robot.yaml", "env: navigation\nconfig: {world: {robots: []}}\n",
       "no_robot.yaml:2:18: config.world.robots: expected at least one robot, got 0"},
      {"bad_base.yaml", "base: missing.yaml\n",
       "bad_base.yaml:1:7: base: cannot read base scenario: " + (dir_ / "missing.yaml").string() +
           ": cannot read file: No such file or directory"},
      {"cycle.yaml", "base: cycle.yaml\nenv: leader\n", "cycle.yaml:1:7: base: base cycle"},
  };
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.name);
    const CommandResult run = Run("check " + Write(c.name, c.text).string());
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.err.find(c.message), std::string::npos) << run.err;
  }
  const CommandResult missing = Run("check " + (dir_ / "does_not_exist.yaml").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("does_not_exist.yaml: cannot read file"), std::string::npos)
      << missing.err;
  const CommandResult unknown = Run("check no_such_builtin");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown scenario 'no_such_builtin' (built-in: "), std::string::npos)
      << unknown.err;
}

// Issue 29: `rlnav check /dev/zero` read until an allocation failed, without naming the file; an
// alias bomb of a few hundred bytes took gigabytes.
TEST_F(CheckCommandTest, DevicesHugeFilesAndAliasBombsExitTwoNamingTheFileAndTheLimit) {
  // /dev/null first: read as a file it is an empty scenario (another error), and the assertion
  // ends the test before /dev/zero, which would be read until the memory runs out.
  const CommandResult null = Run("check /dev/null");
  ASSERT_NE(null.err.find("/dev/null: cannot read file: is a character device, not a regular file"),
            std::string::npos)
      << null.err;
  const CommandResult zero = Run("check /dev/zero");
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("/dev/zero: cannot read file: is a character device, not a regular file"),
            std::string::npos)
      << zero.err;
  const std::filesystem::path big = Write("big.yaml", "#" + std::string(9 << 20, ' ') + "\n");
  const CommandResult huge = Run("check " + big.string());
  EXPECT_EQ(huge.code, 2);
  EXPECT_NE(huge.err.find(big.string() + ": 9437186 bytes, more than the 1 MiB a YAML file may "
                                         "have"),
            std::string::npos)
      << huge.err;
  // Anchors nested 6 deep, ten aliases each: 10^6 nodes once expanded, refused at the alias that
  // passes 100,000 (the 8th on line 5). The issue's bomb has 7 levels (10^7 nodes, 1.8 GB before
  // the limit) and fails at the same alias; 6 keep this test cheap even without the limit.
  std::string bomb = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (char level = 'b'; level <= 'f'; ++level) {
    const std::string alias = std::string("*") + static_cast<char>(level - 1);
    bomb += std::string(1, level) + ": &" + level + " [";
    for (int i = 0; i < 10; ++i)
      bomb += (i > 0 ? ", " : "") + alias;
    bomb += "]\n";
  }
  const CommandResult laughs = Run("check " + Write("bomb.yaml", bomb).string());
  EXPECT_EQ(laughs.code, 2);
  EXPECT_NE(laughs.err.find("bomb.yaml:5:36: the alias *d expands the document to more than "
                            "100000 nodes, the most a YAML document may have"),
            std::string::npos)
      << laughs.err;
}

// Issue 29: `inertia: 1e-300` passed `rlnav check` up to a reward of -inf (and made `rlnav run`
// abort blaming the action); a formation of 1,000 slots passed and then ran for minutes.
TEST_F(CheckCommandTest, UnphysicalBodiesAndHugeFormationsExitTwoAtTheKey) {
  const CommandResult inertia =
      Run("check " + Write("inertia.yaml", test::BaseScenario("navigation.yaml") +
                                               "config:\n  world:\n    robots:\n      - {name: "
                                               "robot, pose: [0, 0, 0], inertia: 1e-300}\n")
                         .string());
  EXPECT_EQ(inertia.code, 2);
  EXPECT_NE(inertia.err.find("inertia.yaml:5:49: config.world.robots[0].inertia: expected 1e-12 "
                             "<= value <= 1000000000 (kg m^2), got 1e-300"),
            std::string::npos)
      << inertia.err;

  std::string slots = test::BaseScenario("triangle_near_slots.yaml") + "config:\n  slots: [";
  for (int i = 0; i < 1000; ++i)
    slots += (i > 0 ? ", [-1, " : "[-1, ") + std::to_string(i % 20 - 10) + "]";
  const CommandResult formation = Run("check " + Write("slots.yaml", slots + "]\n").string());
  EXPECT_EQ(formation.code, 2);
  EXPECT_NE(formation.err.find("slots.yaml:3:3: config.slots: expected at most 16 slots (one "
                               "follower each), got 1000"),
            std::string::npos)
      << formation.err;
}

// Issue 29: a scenario `name:` with invalid UTF-8 was accepted and written raw into metrics.md.
TEST_F(CheckCommandTest, ANameThatIsNotUtf8IsRefusedAtItsLine) {
  const CommandResult run =
      Run("check " +
          Write("name.yaml", test::BaseScenario("navigation.yaml") + "name: bad\xff\xfename\n")
              .string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("name.yaml:2:7: name: expected UTF-8 text, got 'bad\\xff\\xfename' (byte "
                         "4 is not UTF-8)"),
            std::string::npos)
      << run.err;
}

TEST_F(CheckCommandTest, HelpAndMissingArgument) {
  const CommandResult help = Run("check --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("CheckEnv"), std::string::npos) << help.out;
  EXPECT_EQ(Run("check").code, 2);
}

}  // namespace
}  // namespace rlnav
