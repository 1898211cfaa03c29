// `rlnav train` end to end: the scenario's training section, flags, and what it writes.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/io/archive.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/training_log.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

// `rlnav train` takes the scenario file's training section, and a flag overrides one key of it.
class TrainCommandTest : public test::CommandTest {
 protected:
  // tiny.yaml: navigation trained with `algorithm` and the `training` section's keys.
  void WriteTiny(const std::string& algorithm, const std::string& training) const {
    Write("tiny.yaml", test::BaseScenario("navigation.yaml") + "name: tiny\nagent: {algorithm: " +
                           algorithm + "}\ntraining: {" + training + "}\n");
  }
};

TEST_F(TrainCommandTest, TheScenarioFileSetsTheDefaultsAndFlagsOverride) {
  const fs::path& dir = dir_;
  WriteTiny("td3", "max_episodes: 2, batch_size: 64, eval_every: 0, checkpoint_every: 0, seed: 5");
  test::CommandResult run = Run("train tiny.yaml --out t1 --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  std::string summary = ReadTextFile(dir / "t1" / "summary.json");
  EXPECT_NE(summary.find("\"algorithm\": \"td3\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"episodes\": 2,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"batch_size\": 64,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"seed\": 5,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"stop_score\": 495,"), std::string::npos) << summary;  // Table 4.4 TD3
  EXPECT_TRUE(fs::exists(dir / "t1" / "tiny_td3.policy"));

  run = Run("train tiny.yaml --algo sac --batch 32 --max-episodes 1 --out t2 --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  summary = ReadTextFile(dir / "t2" / "summary.json");
  EXPECT_NE(summary.find("\"algorithm\": \"sac\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"episodes\": 1,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"batch_size\": 32,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"stop_score\": 505,"), std::string::npos) << summary;  // Table 4.4 SAC
}

// A formation trains one follower among partners (training.partner_policy), and --warm-start
// starts a new run from another run's agent: with no update in the new run (batch larger than
// its steps), its policy is the warm agent's byte for byte.
TEST_F(TrainCommandTest, AFormationTrainsAmongPartnersAndAWarmStartTakesTheAgent) {
  const fs::path& dir = dir_;
  const std::string agent = "agent: {algorithm: sac, sac: {hidden: [16, 16]}}\n";
  const std::string formation = test::BaseScenario("triangle_thesis.yaml") +
                                "config: {max_steps: 30, stop_on_failure: true}\n" + agent;
  Write("a.yaml", formation +
                      "training: {max_episodes: 2, batch_size: 16, warmup_actions: 10, "
                      "eval_every: 0, seed: 3, partner_policy: follower_sac.policy}\n");
  test::CommandResult run = Run("train a.yaml --out a --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(ReadTextFile(dir / "a" / "summary.json").find("\"scenario\": \"a\""),
            std::string::npos);
  Write("b.yaml", formation +
                      "training: {max_episodes: 1, batch_size: 64, warmup_actions: 0, "
                      "eval_every: 0, seed: 4, partner_policy: follower_sac.policy}\n");
  run = Run("train b.yaml --out b --quiet --warm-start a/checkpoint.rlckpt");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("train: the agent starts from a/checkpoint.rlckpt"), std::string::npos)
      << run.err;
  EXPECT_NE(
      ReadTextFile(dir / "b" / "summary.json").find("\"warm_start\": \"a/checkpoint.rlckpt\""),
      std::string::npos);
  EXPECT_EQ(ReadTextFile(dir / "b" / "b_sac.policy"), ReadTextFile(dir / "a" / "a_sac.policy"));
  run = Run("train b.yaml --out c --quiet");  // cold: another agent
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(ReadTextFile(dir / "c" / "b_sac.policy"), ReadTextFile(dir / "a" / "a_sac.policy"));

  // What cannot work is an input error, before anything is written.
  run = Run("train b.yaml --out d --warm-start a/checkpoint.rlckpt --resume a/checkpoint.rlckpt");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--warm-start and --resume exclude each other"), std::string::npos)
      << run.err;
  run = Run("train b.yaml --out d --warm-start missing.rlckpt");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("--warm-start: "), std::string::npos) << run.err;
  Write("none.yaml", formation + "training: {max_episodes: 1}\n");
  run = Run("train none.yaml --out d");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("training.partner_policy: expected the policy file"), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir / "d"));
}

// The training log is the one row definition of io (rlnav/io/training_log.h): it reads back with
// the episodes the summary counts, and the checkpoint is a training checkpoint archive.
TEST_F(TrainCommandTest, TheLogAndCheckpointAreTheSharedFormats) {
  const fs::path& dir = dir_;
  WriteTiny("ddpg",
            "max_episodes: 3, batch_size: 32, eval_every: 2, eval_episodes: 1, "
            "checkpoint_every: 1, seed: 2");
  const test::CommandResult run = Run("train tiny.yaml --out t --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  const std::vector<TrainingLogRow> log = LoadTrainingLogCsv(dir / "t" / "train_log.csv");
  ASSERT_EQ(log.size(), 3u);
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(log[k].episode, static_cast<long>(k) + 1);
    EXPECT_GT(log[k].steps, 0);
    EXPECT_TRUE(std::isfinite(log[k].q0));
  }
  EXPECT_TRUE(std::isnan(log[0].eval_score));
  EXPECT_TRUE(std::isfinite(log[1].eval_score));  // eval_every 2
  const ArchiveReader checkpoint = ArchiveReader::Load(dir / "t" / "checkpoint.rlckpt");
  EXPECT_EQ(checkpoint.GetString("kind"), "rlnav-checkpoint");
  EXPECT_EQ(checkpoint.GetString("agent/algorithm"), "ddpg");
  EXPECT_EQ(checkpoint.DoubleCount("trainer/log"), 3u * kTrainingLogColumns.size());
}

// Issue 29 class 3: no output of a run may replace what it reads or another of its outputs; each
// is refused before anything is trained, removed or written.
TEST_F(TrainCommandTest, AnOutputThatWouldReplaceAnInputOrAnotherOutputIsRefused) {
  const fs::path& dir = dir_;
  WriteTiny("td3", "max_episodes: 2, batch_size: 64, eval_every: 0, checkpoint_every: 1");
  const auto refused = [&](const std::string& args, const std::string& message) {
    const test::CommandResult run = Run("train tiny.yaml --quiet " + args);
    EXPECT_EQ(run.code, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find(message), std::string::npos) << args << "\n" << run.err;
  };
  refused("--out new --model tiny.yaml",
          "--model: 'tiny.yaml' is also the scenario file; an output may not replace an input");
  EXPECT_FALSE(fs::exists(dir / "new"));

  // A run to continue: its checkpoint may be rewritten in place by --resume, not replaced by
  // another output, nor removed by --force before a warm start reads it.
  ASSERT_EQ(Run("train tiny.yaml --quiet --out clob").code, 0);
  const std::string checkpoint = ReadTextFile(dir / "clob" / "checkpoint.rlckpt");
  const std::string log = ReadTextFile(dir / "clob" / "train_log.csv");
  refused("--out clob --force --model clob/checkpoint.rlckpt",
          "--model: 'clob/checkpoint.rlckpt' is also --out's checkpoint.rlckpt; two outputs of "
          "one command may not be one file");
  refused("--out clob --force --model clob/train_log.csv",
          "--model: 'clob/train_log.csv' is also --out's train_log.csv");
  refused("--out clob --resume clob/checkpoint.rlckpt --model clob/checkpoint.rlckpt",
          "--model: 'clob/checkpoint.rlckpt' is also --resume; an output may not replace an "
          "input");
  refused("--out clob --resume clob/checkpoint.rlckpt --model clob/summary.json",
          "--model: 'clob/summary.json' is also --out's summary.json");
  refused("--out clob --force --warm-start clob/checkpoint.rlckpt",
          "--out's checkpoint.rlckpt: 'clob/checkpoint.rlckpt' is also --warm-start");
  EXPECT_EQ(ReadTextFile(dir / "clob" / "checkpoint.rlckpt"), checkpoint);
  EXPECT_EQ(ReadTextFile(dir / "clob" / "train_log.csv"), log);
  const test::CommandResult resumed =
      Run("train tiny.yaml --quiet --out clob --resume clob/checkpoint.rlckpt --max-episodes 3");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(ReadTextFile(dir / "clob" / "summary.json").find("\"episodes\": 3,"),
            std::string::npos);
  // --force replaces the run's own files only: a policy kept in --out that the run does not write
  // (a chosen snapshot, a partner) stays; the run's <scenario>_<algo>.policy is written again.
  WriteFileAtomically(dir / "clob" / "chosen.policy", "kept");
  ASSERT_EQ(Run("train tiny.yaml --quiet --out clob --force").code, 0);
  EXPECT_EQ(ReadTextFile(dir / "clob" / "chosen.policy"), "kept");
  EXPECT_TRUE(fs::exists(dir / "clob" / "tiny_td3.policy"));
}

// The checkpoint at `path` as one written before checkpoints kept their scenario: every entry but
// trainer/scenario, read by the archive layout of rlnav/io/archive.h.
void DropTheScenarioEntry(const fs::path& path) {
  const std::string bytes = ReadTextFile(path);
  std::size_t at = 12;  // magic "RLNAVCKP", u32 version
  const auto read = [&](std::size_t size) {
    std::uint64_t value = 0;
    std::memcpy(&value, bytes.data() + at, size);  // little-endian, as this machine
    at += size;
    return value;
  };
  ArchiveWriter out;
  const std::uint64_t count = read(4);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::size_t key_size = read(4);
    const std::string key = bytes.substr(at, key_size);
    at += key_size;
    const std::size_t value_size = read(8);
    if (key != "trainer/scenario") out.PutBytes(key, bytes.substr(at, value_size));
    at += value_size;
  }
  out.Save(path);
}

// Issue 29 class 4: the checkpoint keeps the whole task (TrainingScenarioText), and a resume on a
// scenario of the same env kind with another reward is refused unless the change is allowed; an
// older checkpoint without it resumes with a warning.
TEST_F(TrainCommandTest, AResumeOnAnotherScenarioIsRefusedUnlessTheChangeIsAllowed) {
  const fs::path& dir = dir_;
  WriteTiny("td3", "max_episodes: 2, batch_size: 64, eval_every: 0, checkpoint_every: 1");
  ASSERT_EQ(Run("train tiny.yaml --quiet --out t").code, 0);
  const ArchiveReader written = ArchiveReader::Load(dir / "t" / "checkpoint.rlckpt");
  EXPECT_NE(written.GetString("trainer/scenario").find("success: 500"), std::string::npos);
  Write("other.yaml", test::BaseScenario("navigation.yaml") +
                          "name: tiny\nagent: {algorithm: td3}\ntraining: {max_episodes: 2, "
                          "batch_size: 64, eval_every: 0, checkpoint_every: 1}\n"
                          "config: {reward: {success: 600}}\n");
  const std::string checkpoint = ReadTextFile(dir / "t" / "checkpoint.rlckpt");
  test::CommandResult run =
      Run("train other.yaml --quiet --out t --resume t/checkpoint.rlckpt --max-episodes 3");
  EXPECT_EQ(run.code, 2) << run.err;
  for (const char* piece :
       {"rlnav: error: --resume: t/checkpoint.rlckpt: the checkpoint was trained on another "
        "scenario (first difference at line ",
        ": 'success: 500' in the checkpoint, 'success: 600' now)",
        "pass --allow-scenario-change"}) {
    EXPECT_NE(run.err.find(piece), std::string::npos) << piece << "\n" << run.err;
  }
  EXPECT_EQ(ReadTextFile(dir / "t" / "checkpoint.rlckpt"), checkpoint);

  run =
      Run("train other.yaml --quiet --out t --resume t/checkpoint.rlckpt --max-episodes 3 "
          "--allow-scenario-change");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("train: warning: --allow-scenario-change: t/checkpoint.rlckpt was "
                         "trained on another scenario"),
            std::string::npos)
      << run.err;
  EXPECT_NE(ArchiveReader::Load(dir / "t" / "checkpoint.rlckpt")
                .GetString("trainer/scenario")
                .find("success: 600"),
            std::string::npos);

  // A checkpoint from before the scenario was kept: resumed, with a warning.
  DropTheScenarioEntry(dir / "t" / "checkpoint.rlckpt");
  ASSERT_FALSE(ArchiveReader::Load(dir / "t" / "checkpoint.rlckpt").Has("trainer/scenario"));
  run = Run("train tiny.yaml --quiet --out t --resume t/checkpoint.rlckpt --max-episodes 4");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.err.find("train: warning: --resume: t/checkpoint.rlckpt holds no scenario"),
            std::string::npos)
      << run.err;
}

// The log without its last column (wall_time, the only one that depends on the machine's speed).
std::string WithoutWallTime(const std::string& log) {
  std::string out;
  std::size_t start = 0;
  while (start < log.size()) {
    std::size_t end = log.find('\n', start);
    if (end == std::string::npos) end = log.size();
    const std::string line = log.substr(start, end - start);
    out += line.substr(0, line.rfind(',')) + "\n";
    start = end + 1;
  }
  return out;
}

// Issue 27, goal 2: a training run is a function of its scenario, seed and thread count, on any
// CPU that runs the binary. The first episodes of a navigation and a leader training (the thesis's
// settings, seed 1, one thread) are the committed golden logs, every column but the wall-clock:
// episode returns, steps, Q0, the critic and actor losses, alpha. The golden files were written on
// the AMD EPYC machine of docs/results.md; matrix products are blocked alike everywhere
// (rlnav/nn/product_blocking.h). A change that alters training numerics fails here, and the
// golden files are then regenerated with the command in tests/tools/data/golden/README.md.
TEST_F(TrainCommandTest, TheFirstEpisodesOfANavigationAndALeaderTrainingAreTheGoldenLogs) {
  const fs::path& dir = dir_;
  for (const auto& [scenario, episodes] : {std::pair<std::string, int>{"navigation", 3},
                                           std::pair<std::string, int>{"leader_train", 2}}) {
    SCOPED_TRACE(scenario);
    Write(scenario + ".yaml", test::BaseScenario(scenario + ".yaml"));
    const test::CommandResult run =
        Run("train " + scenario + ".yaml --seed 1 --threads 1 --max-episodes " +
            std::to_string(episodes) + " --quiet --out " + scenario);
    ASSERT_EQ(run.code, 0) << run.err;
    const std::string golden =
        ReadTextFile(fs::path(RLNAV_TEST_DATA_DIR) / "golden" / (scenario + "_train_log.csv"));
    EXPECT_EQ(WithoutWallTime(ReadTextFile(dir / scenario / "train_log.csv")),
              WithoutWallTime(golden));
  }
}

}  // namespace
}  // namespace rlnav
