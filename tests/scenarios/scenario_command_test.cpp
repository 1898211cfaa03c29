// `rlnav check` and `rlnav bench` end to end: exit codes and messages of the real binary.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "rlnav/io/file_io.h"

namespace rlnav {
namespace {

struct CommandResult {
  int code = -1;
  std::string out;
  std::string err;
};

// One directory per test case: ctest runs the cases as parallel processes, and a shared directory
// let one case read another's stdout.
std::filesystem::path WorkDir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "rlnav_scenario_command_";
  name += info->test_suite_name();
  name += "_";
  name += info->name();
  return std::filesystem::path(::testing::TempDir()) / name;
}

CommandResult Rlnav(const std::string& args) {
  const std::filesystem::path work = WorkDir();
  std::filesystem::create_directories(work);
  const std::filesystem::path out = work / "stdout.txt";
  const std::filesystem::path err = work / "stderr.txt";
  std::string command = RLNAV_BINARY;
  command += " ";
  command += args;
  command += " > " + out.string() + " 2> " + err.string();
  const int status = std::system(command.c_str());
  CommandResult run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadTextFile(out);
  run.err = ReadTextFile(err);
  return run;
}

std::filesystem::path WriteScenario(const std::string& name, const std::string& text) {
  const std::filesystem::path work = WorkDir();
  std::filesystem::create_directories(work);
  const std::filesystem::path path = work / name;
  WriteFileAtomically(path, text);
  return path;
}

TEST(CheckCommandTest, BuiltinNameAndPathPassWithExitZero) {
  const CommandResult by_name = Rlnav("check leader_deploy");
  EXPECT_EQ(by_name.code, 0) << by_name.err;
  EXPECT_NE(by_name.out.find("scenario: leader_deploy"), std::string::npos) << by_name.out;
  EXPECT_NE(by_name.out.find("4 obstacles"), std::string::npos) << by_name.out;
  EXPECT_NE(by_name.out.find("[passed] reset_determinism"), std::string::npos) << by_name.out;
  EXPECT_NE(by_name.out.find("CheckEnv: passed"), std::string::npos) << by_name.out;

  const CommandResult by_path = Rlnav(
      "check " + (std::filesystem::path(RLNAV_SOURCE_DIR) / "scenarios/navigation.yaml").string());
  EXPECT_EQ(by_path.code, 0) << by_path.err;
  EXPECT_NE(by_path.out.find("observation: 6, action: 2"), std::string::npos) << by_path.out;

  const CommandResult formation = Rlnav("check triangle_thesis");
  EXPECT_EQ(formation.code, 0) << formation.err;
  EXPECT_NE(formation.out.find("formation: 2 followers"), std::string::npos) << formation.out;
}

struct BadFile {
  const char* name;
  std::string text;
  std::string message;  // expected in stderr
};

TEST(CheckCommandTest, MalformedFilesExitTwoWithTheirMessage) {
  const BadFile cases[] = {
      {"unknown_key.yaml", "env: leader\nconfig: {max_step: 3}\n",
       "unknown_key.yaml:2:10: config.max_step: unknown key"},
      {"wrong_type.yaml", "env: leader\nconfig: {max_steps: [3]}\n",
       "wrong_type.yaml:2:10: config.max_steps: expected an integer, got a list of 1 item"},
      {"negative_radius.yaml",
       "env: leader\nconfig:\n  world:\n    obstacles: [{center: [1, 1], radius: -1}]\n",
       "negative_radius.yaml:4:42: config.world.obstacles[0].radius: expected a finite value > 0"},
      {"no_robot.yaml", "env: navigation\nconfig: {world: {robots: []}}\n",
       "no_robot.yaml:2:18: config.world.robots: expected at least one robot, got 0"},
      {"bad_base.yaml", "base: missing.yaml\n",
       "bad_base.yaml:1:7: base: cannot read base scenario: cannot read file"},
      {"cycle.yaml", "base: cycle.yaml\nenv: leader\n", "cycle.yaml:1:7: base: base cycle"},
  };
  for (const BadFile& c : cases) {
    SCOPED_TRACE(c.name);
    const CommandResult run = Rlnav("check " + WriteScenario(c.name, c.text).string());
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.err.find(c.message), std::string::npos) << run.err;
  }
  const CommandResult missing = Rlnav("check " + (WorkDir() / "does_not_exist.yaml").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("does_not_exist.yaml: cannot read file"), std::string::npos)
      << missing.err;
  const CommandResult unknown = Rlnav("check no_such_builtin");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown scenario 'no_such_builtin' (built-in: "), std::string::npos)
      << unknown.err;
}

TEST(CheckCommandTest, HelpAndMissingArgument) {
  const CommandResult help = Rlnav("check --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("CheckEnv"), std::string::npos) << help.out;
  EXPECT_EQ(Rlnav("check").code, 2);
}

TEST(BenchCommandTest, PrintsStepsPerSecond) {
  const CommandResult run = Rlnav("bench dense_moving --steps 300");
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("scenario: dense_moving (leader, 14 obstacles)"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("steps: 300 in "), std::string::npos) << run.out;
  const std::size_t at = run.out.find("steps/s: ");
  ASSERT_NE(at, std::string::npos) << run.out;
  EXPECT_GT(std::stol(run.out.substr(at + 9)), 0);

  const CommandResult formation = Rlnav("bench triangle_near_slots --steps 100");
  EXPECT_EQ(formation.code, 0) << formation.err;
  EXPECT_NE(formation.out.find("steps/s: "), std::string::npos) << formation.out;

  const CommandResult zero = Rlnav("bench navigation --steps 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("--steps: expected 1 to 1000000000, got 0"), std::string::npos)
      << zero.err;
  const CommandResult help = Rlnav("bench --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--steps"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace rlnav
