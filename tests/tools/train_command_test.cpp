// `rlnav train` end to end: the scenario's training section, flags, and what it writes.
#include <cmath>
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

}  // namespace
}  // namespace rlnav
