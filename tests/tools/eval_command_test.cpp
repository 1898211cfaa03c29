// `rlnav eval` end to end: its images (issue 6) and the records behind them.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command_test_util.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/csv.h"
#include "rlnav/render/image.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

TEST(EvalCommandTest, WritesTrajectoryAndTimeSeriesImagesByDefault) {
  const fs::path dir = testing_util::CaseDirectory("rlnav_eval_");
  const testing_util::CommandResult run =
      testing_util::RunRlnav(dir, "eval navigation --policy go-to-goal --episodes 2 --out e");
  ASSERT_EQ(run.code, 0) << run.err;
  const render::Image trajectory = render::ReadImage(dir / "e" / "trajectory.png");
  EXPECT_EQ(trajectory.width, 1200);
  EXPECT_EQ(trajectory.height, 900);
  const render::Image series = render::ReadImage(dir / "e" / "timeseries.png");
  EXPECT_EQ(series.width, 1200);
  EXPECT_EQ(series.height, 5 * 160 + 120);  // x, y, theta, v, omega
  // Its own outputs are as before: the per-episode table and CSVs.
  CsvReader episodes = CsvReader::Load(dir / "e" / "episodes.csv");
  int rows = 0;
  while (episodes.Next())
    ++rows;
  EXPECT_EQ(rows, 2);
  EXPECT_TRUE(fs::exists(dir / "e" / "episodes" / "episode_001.csv"));
  EXPECT_NE(run.out.find("| go-to-goal |"), std::string::npos) << run.out;

  // Every episode also as a record directory; metrics.json is the library's aggregate of those
  // records (the format `rlnav metrics` writes and `rlnav plot bars` reads), and the printed
  // table shows the same values.
  std::vector<EpisodeMetrics> per_episode;
  for (int i = 0; i < 2; ++i) {
    const EpisodeRecord r = ReadEpisodeRecord(dir / "e" / "records" / ("ep00" + std::to_string(i)));
    EXPECT_EQ(r.env, "navigation");
    per_episode.push_back(ComputeEpisodeMetrics(r));
  }
  const AggregateMetrics expected = Aggregate(per_episode);
  const AggregateMetrics m = ReadMetricsJson(dir / "e" / "metrics.json");
  EXPECT_EQ(m.episodes, 2);
  EXPECT_EQ(m.success_rate, expected.success_rate);
  EXPECT_EQ(m.reward_mean, expected.reward_mean);
  EXPECT_EQ(m.final_distance_mean, expected.final_distance_mean);
  char reward[32];
  std::snprintf(reward, sizeof reward, "| %.2f |", m.reward_mean);
  EXPECT_NE(run.out.find(reward), std::string::npos) << run.out;
  const testing_util::CommandResult bars =
      testing_util::RunRlnav(dir, "plot bars e/metrics.json --metric reward_mean --out bars.png");
  EXPECT_EQ(bars.code, 0) << bars.err;
  fs::remove_all(dir);
}

TEST(EvalCommandTest, NoImagesFlagLeavesThemOut) {
  const fs::path dir = testing_util::CaseDirectory("rlnav_eval_");
  const testing_util::CommandResult run = testing_util::RunRlnav(
      dir, "eval navigation --policy go-to-goal --episodes 1 --out e --no-images");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir / "e" / "metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "e" / "trajectory.png"));
  EXPECT_FALSE(fs::exists(dir / "e" / "timeseries.png"));
  fs::remove_all(dir);
}

// `rlnav train` takes the scenario file's training section, and a flag overrides one key of it.
TEST(TrainCommandTest, TheScenarioFileSetsTheDefaultsAndFlagsOverride) {
  const fs::path dir = testing_util::CaseDirectory("rlnav_train_");
  std::string text = "base: ";
  text += RLNAV_SOURCE_DIR;
  text +=
      "/scenarios/navigation.yaml\nname: tiny\nagent: {algorithm: td3}\n"
      "training: {max_episodes: 2, batch_size: 64, eval_every: 0, checkpoint_every: 0, seed: 5}\n";
  WriteFileAtomically(dir / "tiny.yaml", text);
  testing_util::CommandResult run = testing_util::RunRlnav(dir, "train tiny.yaml --out t1 --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  std::string summary = ReadTextFile(dir / "t1" / "summary.json");
  EXPECT_NE(summary.find("\"algorithm\": \"td3\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"episodes\": 2,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"batch_size\": 64,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"seed\": 5,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"stop_score\": 495,"), std::string::npos) << summary;  // Table 4.4 TD3
  EXPECT_TRUE(fs::exists(dir / "t1" / "tiny_td3.policy"));

  run = testing_util::RunRlnav(dir,
                               "train tiny.yaml --algo sac --batch 32 --max-episodes 1 "
                               "--out t2 --quiet");
  ASSERT_EQ(run.code, 0) << run.err;
  summary = ReadTextFile(dir / "t2" / "summary.json");
  EXPECT_NE(summary.find("\"algorithm\": \"sac\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"episodes\": 1,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"batch_size\": 32,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"stop_score\": 505,"), std::string::npos) << summary;  // Table 4.4 SAC
  fs::remove_all(dir);
}

// `rlnav encoder dataset --config` draws the file's dataset; --samples and --seed override it.
TEST(EncoderDatasetCommandTest, ConfigFileSetsTheDataset) {
  const fs::path dir = testing_util::CaseDirectory("rlnav_dataset_");
  WriteFileAtomically(dir / "d.yaml", "dataset: {num_samples: 30, max_obstacles: 3}\nseed: 11\n");
  testing_util::CommandResult run =
      testing_util::RunRlnav(dir, "encoder dataset --config d.yaml --out a.csv");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("samples 30, seed 11"), std::string::npos) << run.out;
  run = testing_util::RunRlnav(dir,
                               "encoder dataset --config encoder_dataset --samples 20 "
                               "--seed 4 --out b.csv");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("samples 20, seed 4"), std::string::npos) << run.out;
  // The built-in file is the thesis recipe: the same rows as --recipe thesis.
  ASSERT_EQ(testing_util::RunRlnav(dir, "encoder dataset --samples 20 --seed 4 --out c.csv").code,
            0);
  EXPECT_EQ(ReadTextFile(dir / "b.csv"), ReadTextFile(dir / "c.csv"));
  WriteFileAtomically(dir / "bad.yaml", "dataset: {max_obstacles: 12}\n");
  run = testing_util::RunRlnav(dir, "encoder dataset --config bad.yaml --out x.csv");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("bad.yaml:1:26: dataset.max_obstacles: expected <= sensor.max_rows"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(testing_util::RunRlnav(dir,
                                   "encoder dataset --config d.yaml --recipe large --out "
                                   "x.csv")
                .code,
            2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rlnav
