// `rlnav eval` end to end: its images (issue 6) and the records behind them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/image.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

TEST(EvalCommandTest, WritesTrajectoryAndTimeSeriesImagesByDefault) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  const test::CommandResult run =
      test::RunRlnav(dir, "eval navigation --policy go-to-goal --episodes 2 --out e");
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
  // One layout with `rlnav run`: records under episodes/, no observations unless asked for.
  EXPECT_FALSE(fs::exists(dir / "e" / "records"));
  EXPECT_FALSE(fs::exists(dir / "e" / "episodes" / "ep001" / kObservationsCsv));
  EXPECT_NE(run.out.find("| go-to-goal |"), std::string::npos) << run.out;

  // Every episode also as a record directory; metrics.json is the library's aggregate of those
  // records (the format `rlnav metrics` writes and `rlnav plot bars` reads), and the printed
  // table shows the same values.
  std::vector<EpisodeMetrics> per_episode;
  for (int i = 0; i < 2; ++i) {
    const EpisodeRecord r =
        ReadEpisodeRecord(dir / "e" / "episodes" / ("ep00" + std::to_string(i)));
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
  const test::CommandResult bars =
      test::RunRlnav(dir, "plot bars e/metrics.json --metric reward_mean --out bars.png");
  EXPECT_EQ(bars.code, 0) << bars.err;
  fs::remove_all(dir);
}

// --observations: each step's observation beside the record, written with it; for navigation
// (Eq. 3.5: x, y, v, omega, cos theta, sin theta) the record's own state of that step.
TEST(EvalCommandTest, ObservationsAreWrittenInsideEachRecordWhenAskedFor) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  const test::CommandResult run = test::RunRlnav(
      dir, "eval navigation --policy go-to-goal --episodes 2 --out e --no-images --observations");
  ASSERT_EQ(run.code, 0) << run.err;
  for (int i = 0; i < 2; ++i) {
    const fs::path record = dir / "e" / "episodes" / ("ep00" + std::to_string(i));
    const EpisodeRecord r = ReadEpisodeRecord(record);  // the extra file does not disturb it
    CsvReader obs = CsvReader::Load(record / kObservationsCsv);
    ASSERT_EQ(obs.header(), (std::vector<std::string>{"step", "o0", "o1", "o2", "o3", "o4", "o5"}));
    const std::vector<RobotSample>& samples = r.robots[0].samples;
    std::size_t rows = 0;
    while (obs.Next()) {
      ++rows;
      ASSERT_LT(rows, samples.size());
      EXPECT_EQ(obs.Double(0), static_cast<double>(rows));
      const RobotSample& s = samples[rows];  // row 0 of the record is the reset
      EXPECT_EQ(obs.Double(1), s.x);
      EXPECT_EQ(obs.Double(2), s.y);
      EXPECT_EQ(obs.Double(3), s.v);
      EXPECT_EQ(obs.Double(4), s.omega);
      EXPECT_NEAR(std::atan2(obs.Double(6), obs.Double(5)), s.theta, 1e-12);
    }
    EXPECT_EQ(rows + 1, samples.size());
  }
  fs::remove_all(dir);
}

// An evaluation of the layout before issue 28 (records/epNNN beside episodes/episode_NNN.csv) is
// refused like any earlier run, and --force replaces it whole with the one layout.
TEST(EvalCommandTest, ForceReplacesAnEvaluationOfTheEarlierLayout) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  fs::create_directories(dir / "e" / "records" / "ep000");
  fs::create_directories(dir / "e" / "episodes");
  WriteFileAtomically(dir / "e" / "records" / "ep000" / "episode.csv", "stale");
  WriteFileAtomically(dir / "e" / "episodes" / "episode_000.csv", "stale");
  WriteFileAtomically(dir / "e" / "notes.txt", "mine");
  const std::string command =
      "eval navigation --policy go-to-goal --episodes 1 --out e --no-images";
  EXPECT_EQ(test::RunRlnav(dir, command).code, 2);
  const test::CommandResult run = test::RunRlnav(dir, command + " --force");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_FALSE(fs::exists(dir / "e" / "records"));
  std::vector<std::string> episodes;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "e" / "episodes"))
    episodes.push_back(e.path().filename().string());
  EXPECT_EQ(episodes, std::vector<std::string>{"ep000"});
  EXPECT_EQ(ReadEpisodeRecord(dir / "e" / "episodes" / "ep000").env, "navigation");
  EXPECT_TRUE(fs::exists(dir / "e" / "notes.txt"));
  fs::remove_all(dir);
}

// episodes.csv's path_length is the agent robot's path in the world, as metrics.json's: for a
// follower too, whose observation holds its slot error rather than its position (it was 0).
TEST(EvalCommandTest, APathLengthIsTheAgentsPathInTheWorldForAFollowerToo) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  const test::CommandResult run =
      test::RunRlnav(dir, "eval follower_deploy --policy follow --episodes 1 --out e --no-images");
  ASSERT_EQ(run.code, 0) << run.err;
  const EpisodeMetrics m =
      ComputeEpisodeMetrics(ReadEpisodeRecord(dir / "e" / "episodes" / "ep000"));
  const auto follower = std::find_if(m.robots.begin(), m.robots.end(), [](const RobotMetrics& r) {
    return r.role == RobotRole::kFollower;
  });
  ASSERT_NE(follower, m.robots.end());
  EXPECT_GT(follower->path_length, 0.5);
  CsvReader episodes = CsvReader::Load(dir / "e" / "episodes.csv");
  const int column = episodes.RequireColumn("path_length");
  ASSERT_TRUE(episodes.Next());
  EXPECT_NEAR(episodes.FiniteDouble(column), follower->path_length, 1e-9);
  fs::remove_all(dir);
}

// follower_deploy's follower shield: trial 2 (seed 5301) of the shipped follower ends in a contact
// with the leader (the follower starts ahead-left of it and the leader turns into it); inside the
// shield it succeeds. --no-shield evaluates the policy alone. (Tied to the shipped models: a new
// follower or leader may need another trial here.)
TEST(EvalCommandTest, TheFollowerShieldTurnsTrialTwoIntoASuccess) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  const test::CommandResult on = test::RunRlnav(
      dir, "eval follower_deploy --policy follower_sac.policy --episodes 2 --out on --no-images");
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_NE(on.out.find("| follower_sac.policy + shield | 100.0 |"), std::string::npos) << on.out;
  EXPECT_NE(on.err.find("eval: follower_shield replaced "), std::string::npos) << on.err;
  const test::CommandResult off = test::RunRlnav(
      dir,
      "eval follower_deploy --policy follower_sac.policy --episodes 2 --no-shield --out off "
      "--no-images");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_NE(off.out.find("| follower_sac.policy | 50.0 |"), std::string::npos) << off.out;
  CsvReader episodes = CsvReader::Load(dir / "off" / "episodes.csv");
  const int reason = episodes.RequireColumn("reason");
  ASSERT_TRUE(episodes.Next());
  ASSERT_TRUE(episodes.Next());
  EXPECT_EQ(episodes.Field(reason), "collision");
  fs::remove_all(dir);
}

TEST(EvalCommandTest, NoImagesFlagLeavesThemOut) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  const test::CommandResult run =
      test::RunRlnav(dir, "eval navigation --policy go-to-goal --episodes 1 --out e --no-images");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(fs::exists(dir / "e" / "metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "e" / "trajectory.png"));
  EXPECT_FALSE(fs::exists(dir / "e" / "timeseries.png"));
  fs::remove_all(dir);
}

TEST(EvalCommandTest, DefaultsToTheShippedPolicyAndRefusesOutputsThatAreInputs) {
  const fs::path dir = test::CaseDirectory("rlnav_eval_");
  // --policy defaults to the best shipped policy, as `rlnav run` takes it.
  const test::CommandResult run = test::RunRlnav(dir, "eval navigation --episodes 1 --out e");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("| navigation_sac.policy |"), std::string::npos) << run.out;
  // --out defaults to a dated run directory, as `rlnav run`'s (it was required).
  const test::CommandResult dated = test::RunRlnav(dir, "eval navigation --episodes 1");
  ASSERT_EQ(dated.code, 0) << dated.err;
  int runs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "runs")) {
    EXPECT_EQ(e.path().filename().string().rfind("navigation-eval-", 0), 0u) << e.path();
    EXPECT_EQ(e.path().filename().string().size(), std::string("navigation-eval-").size() + 15);
    EXPECT_TRUE(fs::exists(e.path() / "metrics.json"));
    ++runs;
  }
  EXPECT_EQ(runs, 1);

  // A policy file where eval would write metrics.json is refused before anything is written.
  fs::create_directories(dir / "clob");
  fs::copy_file(fs::path(RLNAV_SOURCE_DIR) / "models" / "navigation_sac.policy",
                dir / "clob" / "metrics.json");
  const test::CommandResult clob = test::RunRlnav(
      dir, "eval navigation --policy clob/metrics.json --episodes 1 --out clob --force");
  EXPECT_EQ(clob.code, 2);
  EXPECT_NE(clob.err.find("--out's metrics.json: 'clob/metrics.json' is also --policy ("),
            std::string::npos)
      << clob.err;
  EXPECT_NE(clob.err.find("); an output may not replace an input"), std::string::npos) << clob.err;
  EXPECT_EQ(fs::file_size(dir / "clob" / "metrics.json"),
            fs::file_size(fs::path(RLNAV_SOURCE_DIR) / "models" / "navigation_sac.policy"));
}

}  // namespace
}  // namespace rlnav
