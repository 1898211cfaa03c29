// `rlnav plot ...`, `rlnav video` and `rlnav metrics` end to end: a navigation episode driven by a
// proportional controller is recorded and written, then every command runs on it; the PNGs are
// decoded and measured, the AVI's frames counted, and bad input must exit with code 2.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "command.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/from_records.h"
#include "rlnav/render/image.h"
#include "rlnav/render/plots.h"
#include "rlnav/render/video.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

// Proportional go-to-goal controller on the navigation observation [X, Y, v, w, cos, sin].
Eigen::Vector2d GoToGoal(const Eigen::VectorXd& obs, double gain) {
  const double theta = std::atan2(obs[5], obs[4]);
  const double d = std::hypot(obs[0], obs[1]);
  const double alpha = WrapAngle(std::atan2(-obs[1], -obs[0]) - theta);
  const double force = gain * d * std::cos(alpha) - 2.0 * obs[2];
  const double torque = 2.0 * alpha - obs[3];
  return {std::clamp(force, -1.0, 1.0), std::clamp(torque, -1.0, 1.0)};
}

// Records one navigation episode from `start` and writes it to `dir`.
EpisodeRecord RecordEpisode(const Pose2& start, double gain, const fs::path& dir) {
  NavigationEnv env;
  EpisodeRecorder recorder;
  recorder.Reserve(env.config().max_steps);
  env.SetNextStart(start);
  ResetResult reset;
  env.ResetInto(17, &reset);
  recorder.Begin(*env.world(), reset.info, env.name(), 17);
  Eigen::VectorXd obs = reset.observation;
  StepResult step;
  do {
    const Eigen::Vector2d a = GoToGoal(obs, gain);
    env.StepInto(a, &step);
    recorder.Append(*env.world(), step.info, a);
    obs = step.observation;
  } while (!step.terminated && !step.truncated);
  WriteEpisodeRecord(recorder.record(), dir);
  return recorder.record();
}

class PlotCommandTest : public test::CommandTest {
 protected:
  void ExpectUsageError(const std::string& args, const std::string& message) {
    const test::CommandResult run = Run(args);
    EXPECT_EQ(run.code, 2) << args << "\n" << run.err;
    EXPECT_NE(run.err.find(message), std::string::npos) << args << "\n" << run.err;
  }
};

TEST_F(PlotCommandTest, EveryCommandOnARecordedNavigationEpisode) {
  // Two "algorithms", one episode each: a firm and a gentle controller from the same start.
  fs::create_directories(dir_ / "firm");
  fs::create_directories(dir_ / "gentle");
  const EpisodeRecord firm = RecordEpisode({1.6, 1.2, -2.0}, 1.5, dir_ / "firm" / "ep0");
  const EpisodeRecord gentle = RecordEpisode({1.6, 1.2, -2.0}, 0.6, dir_ / "gentle" / "ep0");
  ASSERT_TRUE(firm.success);
  ASSERT_TRUE(gentle.success);
  ASSERT_NE(firm.num_steps(), gentle.num_steps());

  // metrics: metrics.json per directory, and the markdown table on stdout.
  for (const char* algo : {"firm", "gentle"}) {
    std::string args = "metrics ";
    args += algo;
    args += "/ep0 --out ";
    args += algo;
    args += "/metrics.json";
    const test::CommandResult run = Run(args);
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.out.find(std::string("| ") + algo + " | 1 | 100.00 |"), std::string::npos)
        << run.out;
  }
  const AggregateMetrics m = ReadMetricsJson(dir_ / "firm" / "metrics.json");
  EXPECT_EQ(m.episodes, 1);
  EXPECT_EQ(m.success_rate, 1.0);
  EXPECT_EQ(m.settling_time_mean, firm.times.back());
  EXPECT_EQ(m.reward_mean, ComputeEpisodeMetrics(firm).robots[0].total_reward);

  // plot trajectory: 1200 x 900 by default, other sizes on request.
  test::CommandResult run =
      Run("plot trajectory firm/ep0 gentle/ep0 --labels firm,gentle --out traj.png");
  ASSERT_EQ(run.code, 0) << run.err;
  render::Image image = render::ReadImage(dir_ / "traj.png");
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 900);
  run = Run("plot trajectory firm/ep0 --out small.png --width 640 --height 480 --title Firm");
  ASSERT_EQ(run.code, 0) << run.err;
  image = render::ReadImage(dir_ / "small.png");
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 480);

  // plot timeseries, default and chosen panels.
  run = Run("plot timeseries firm/ep0 gentle/ep0 --out series.png");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(render::ReadImage(dir_ / "series.png").width, 1200);
  run = Run("plot timeseries firm/ep0 --panels v,omega --out vw.png --height 600");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(render::ReadImage(dir_ / "vw.png").height, 600);

  // plot training: two logs stacked into one image.
  std::ofstream(dir_ / "log.csv") << "episode,reward,running_average,eval_score,q0,steps\n"
                                     "1,-50,-50,,10,300\n2,20,-15,30,12,250\n3,120,30,,15,90\n"
                                     "4,300,97.5,310,40,60\n";
  run = Run("plot training log.csv log.csv --labels a,b --threshold 250 --out training.png");
  ASSERT_EQ(run.code, 0) << run.err;
  image = render::ReadImage(dir_ / "training.png");
  EXPECT_EQ(image.width, 1200);
  EXPECT_EQ(image.height, 1800);

  // plot bars: one bar per metrics.json, labelled by its directory.
  run =
      Run("plot bars firm/metrics.json gentle/metrics.json --metric settling_time_mean --metric "
          "reward_mean --out bars.png");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(render::ReadImage(dir_ / "bars.png").width, 1200);

  // video: the frame count of VideoFrameCount, read back from the file.
  run = Run("video firm/ep0 --out episode.avi");
  ASSERT_EQ(run.code, 0) << run.err;
  const std::vector<EpisodeRecord> one{firm};
  const int frames = render::VideoFrameCount(render::SceneFromRecords(one), {});
  EXPECT_EQ(frames, firm.num_steps());  // 10 fps at real time: one frame per 0.1 s step
  cv::VideoCapture video((dir_ / "episode.avi").string());
  ASSERT_TRUE(video.isOpened());
  int decoded = 0;
  cv::Mat frame;
  while (video.read(frame)) {
    EXPECT_EQ(frame.cols, 960);
    EXPECT_EQ(frame.rows, 720);
    ++decoded;
  }
  EXPECT_EQ(decoded, frames);
  EXPECT_NE(run.out.find(std::to_string(frames) + " frames"), std::string::npos) << run.out;
}

TEST_F(PlotCommandTest, BadInputExitsWithCodeTwo) {
  RecordEpisode({-1.5, 0.5, 0.0}, 1.5, dir_ / "ep");
  ExpectUsageError("plot trajectory missing --out t.png", "'missing' is not a record directory");
  ExpectUsageError("plot trajectory ep --out t.jpg", "--out: expected a .png file, got 't.jpg'");
  ExpectUsageError("plot trajectory ep --out nodir/t.png", "directory 'nodir' does not exist");
  ExpectUsageError("plot trajectory ep --labels a,b --out t.png",
                   "--labels: expected one label per input (1), got 2");
  // A comma escaped as '\,' stays in its label; the option may be repeated.
  ExpectUsageError("plot trajectory ep --labels 'a,b\\,c,d' --out t.png",
                   "--labels: expected one label per input (1), got 3");
  ExpectUsageError("plot trajectory ep --labels a --labels 'b\\,c' --out t.png",
                   "--labels: expected one label per input (1), got 2");
  const test::CommandResult comma =
      Run("plot trajectory ep --labels 'east\\, west' --out comma.png");
  EXPECT_EQ(comma.code, 0) << comma.err;
  ExpectUsageError("plot trajectory --out t.png", "records is required");
  ExpectUsageError("plot timeseries ep --panels x,speed --out t.png",
                   "--panels: unknown quantity 'speed'");
  // A navigation record has no follower: x_rel has no data.
  ExpectUsageError("plot timeseries ep --panels x_rel --out t.png", "x_rel");
  ExpectUsageError("plot trajectory ep --out t.png --width 10", "--width x --height");
  ExpectUsageError("video ep --out e.avi --fps 0", "--fps: expected 0 < fps <= 240, got 0");
  ExpectUsageError("video ep --out e.mkv", "e.mkv");
  ExpectUsageError("plot training nolog.csv --out t.png", "nolog.csv");

  // A malformed record names the file, line and column.
  std::string robots = ReadTextFile(dir_ / "ep" / "robots.csv");
  robots.replace(robots.find("\n1,"), 3, "\n7,");
  std::ofstream(dir_ / "ep" / "robots.csv", std::ios::trunc) << robots;
  ExpectUsageError("plot trajectory ep --out t.png", "robots.csv:3: step: expected step 1, got 7");
  ExpectUsageError("video ep --out e.avi", "robots.csv:3: step");
  ExpectUsageError("metrics ep --out m.json", "robots.csv:3: step");
  EXPECT_FALSE(fs::exists(dir_ / "t.png"));

  // metrics.json: unknown metric, null metric, malformed file.
  RecordEpisode({-1.5, 0.5, 0.0}, 1.5, dir_ / "ep");
  ASSERT_EQ(Run("metrics ep --out m.json").code, 0);
  ExpectUsageError("plot bars m.json --metric speed --out b.png",
                   "--metric: unknown metric 'speed'");
  ExpectUsageError("plot bars m.json --metric tracking_error_mean --out b.png",
                   "metric 'tracking_error_mean' of '");
  ExpectUsageError("plot bars m.json --out b.png", "--metric is required");
  std::ofstream(dir_ / "bad.json") << "{\n  \"episodes\": 1,\n  \"success_rate\": yes\n}\n";
  ExpectUsageError("plot bars bad.json --metric success_rate --out b.png",
                   "bad.json:3:19: success_rate: expected a number or null, got 'yes'");
  ExpectUsageError("metrics ep --robot nobody --out m.json", "has no robot 'nobody'");
}

// Issue 29 class 3: an output may not replace a file of a record it reads (a link into the
// record, a path inside it) or another output; the record stays as it was.
TEST_F(PlotCommandTest, AnOutputThatIsARecordFileOrAnotherOutputIsRefused) {
  RecordEpisode({-1.5, 0.5, 0.0}, 1.5, dir_ / "ep");
  const std::string robots = ReadTextFile(dir_ / "ep" / "robots.csv");
  fs::create_symlink("ep/robots.csv", dir_ / "m.json");
  ExpectUsageError("metrics ep --out m.json",
                   "--out: 'm.json' is also record 'ep' ('ep/robots.csv'); an output may not "
                   "replace an input");
  fs::create_symlink("ep/episode.csv", dir_ / "t.png");
  ExpectUsageError("plot trajectory ep --out t.png", "--out: 't.png' is also record 'ep'");
  ExpectUsageError("plot timeseries ep --out t.png", "--out: 't.png' is also record 'ep'");
  ExpectUsageError("video ep --out ep/obstacles.csv",
                   "--out: 'ep/obstacles.csv' is also record 'ep'; an output may not");
  fs::create_symlink("n.json", dir_ / "n.md");
  ExpectUsageError("metrics ep --out n.json --markdown n.md",
                   "--markdown: 'n.md' is also --out ('n.json'); two outputs of one command may "
                   "not be one file");
  EXPECT_EQ(ReadTextFile(dir_ / "ep" / "robots.csv"), robots);
  EXPECT_FALSE(fs::exists(dir_ / "n.json"));
}

// Issue 29 class 4: a non-finite or absurd value in a record is an input error naming the file,
// line and column in every command that reads records (was: exit 0, a null metric, a dropped
// track), and so are records of two env kinds in one metrics row.
TEST_F(PlotCommandTest, ANonFiniteValueOrRecordsOfTwoEnvKindsAreInputErrors) {
  const EpisodeRecord good = RecordEpisode({-1.5, 0.5, 0.0}, 1.5, dir_ / "good");
  const auto write = [&](const std::string& name, const std::function<void(EpisodeRecord&)>& f) {
    EpisodeRecord r = good;
    f(r);
    WriteEpisodeRecord(r, dir_ / name);
  };
  write("nan_x", [](EpisodeRecord& r) { r.robots[0].samples[1].x = std::nan(""); });
  for (const char* command : {"metrics nan_x --out m.json", "plot trajectory nan_x --out t.png",
                              "plot timeseries nan_x --out t.png", "video nan_x --out v.avi"}) {
    ExpectUsageError(command,
                     "nan_x/robots.csv:3: x: expected a finite number in [-1e+07, 1e+07] (m), "
                     "got 'nan'");
  }
  write("huge_reward", [](EpisodeRecord& r) { r.robots[0].samples[2].reward = 1e308; });
  ExpectUsageError("metrics huge_reward --out m.json",
                   "huge_reward/robots.csv:4: reward: expected a finite number in [-1e+12, "
                   "1e+12], got '1e+308'");
  write("nan_goal", [](EpisodeRecord& r) { r.robots[0].samples[1].d_goal = std::nan(""); });
  ExpectUsageError("metrics nan_goal --out m.json", "nan_goal/robots.csv:3: d_goal: ");
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
  EXPECT_FALSE(fs::exists(dir_ / "t.png"));
  EXPECT_FALSE(fs::exists(dir_ / "v.avi"));

  // The same episode under another env kind: two kinds in one row are refused.
  write("follower", [](EpisodeRecord& r) { r.env = "follower"; });
  ExpectUsageError("metrics good follower --out m.json",
                   "records 'good' (env 'navigation') and 'follower' (env 'follower') are of "
                   "different env kinds");
  EXPECT_FALSE(fs::exists(dir_ / "m.json"));
  EXPECT_EQ(Run("metrics good --out m.json").code, 0);
}

// Issue 29: `rlnav video` on a record that cannot be drawn (there: a half extent of 0, which the
// reader now refuses; here a box of size 0, a robot of radius 0, a time that goes back) blamed
// --fps. The reader names the record's file, line and field, and nothing is written.
TEST_F(PlotCommandTest, ARecordThatCannotBeDrawnNamesItsFieldNotTheFlags) {
  const EpisodeRecord good = RecordEpisode({-1.5, 0.5, 0.0}, 1.5, dir_ / "good");
  const auto write = [&](const std::string& name, const std::function<void(EpisodeRecord&)>& f) {
    EpisodeRecord r = good;
    f(r);
    WriteEpisodeRecord(r, dir_ / name);
  };
  const auto with_obstacle = [&](ObstacleShape shape, double radius, Eigen::Vector2d size) {
    return [=](EpisodeRecord& r) {
      ObstacleTrack track;
      track.shape = shape;
      ObstacleSample sample;
      sample.center = {1.0, 1.0};
      sample.radius = radius;
      sample.size = size;
      track.samples.assign(r.times.size(), sample);
      r.obstacles = {track};
    };
  };
  write("flat_box", with_obstacle(ObstacleShape::kBox, 0.0, {0.0, 1.0}));
  write("point_circle", with_obstacle(ObstacleShape::kCircle, 0.0, {0.0, 0.0}));
  write("point_robot", [](EpisodeRecord& r) { r.robots[0].radius = 0.0; });
  write("back_in_time", [](EpisodeRecord& r) { r.times[2] = r.times[1]; });
  const std::pair<std::string, std::string> cases[] = {
      {"flat_box", "flat_box/obstacles.csv:2: size_x: expected a size > 0 (m) for a box, got 0"},
      {"point_circle",
       "point_circle/obstacles.csv:2: radius: expected a radius > 0 (m) for a circle, got 0"},
      {"point_robot", "point_robot/robots.csv:2: radius: expected a radius > 0 (m), got 0"},
      {"back_in_time", "back_in_time/robots.csv:4: t: expected a time after step 1's 0.1"},
  };
  for (const auto& [record, message] : cases) {
    for (const std::string& command :
         {"video " + record + " --out v.avi", "plot trajectory " + record + " --out t.png"}) {
      ExpectUsageError(command, message);
      EXPECT_EQ(Run(command).err.find("--fps"), std::string::npos) << command;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "v.avi"));
  EXPECT_FALSE(fs::exists(dir_ / "t.png"));
  // The good record draws; an fps that makes too many frames is still the flags'.
  EXPECT_EQ(Run("video good --out v.avi").code, 0);
  ExpectUsageError("video good --out w.avi --speed 1e-9",
                   "--fps, --speed: video: expected at most 1000000 frames, got ");
}

// Issue 28: plot, video and metrics take the run directory of `rlnav run` or `rlnav eval`
// (episodes/epNNN; records/epNNN of an eval before the one layout): all its episodes, or
// --episodes. Pointed at one they failed with
// ".../episode.csv: cannot read file".
TEST_F(PlotCommandTest, ARunDirectoryStandsForItsEpisodes) {
  RunExpecting(0, "run navigation --policy go-to-goal --episodes 3 --out r --no-images");
  RunExpecting(0, "eval navigation --policy go-to-goal --episodes 2 --out e --no-images");
  RunExpecting(0, "plot trajectory r --out all.png");
  RunExpecting(0,
               "plot trajectory r/episodes/ep000 r/episodes/ep001 r/episodes/ep002 --out "
               "each.png");
  EXPECT_EQ(render::ReadImage(dir_ / "all.png").rgb, render::ReadImage(dir_ / "each.png").rgb);
  RunExpecting(0, "plot timeseries r --episodes 0,2 --out two.png");
  RunExpecting(0, "plot timeseries r/episodes/ep000 r/episodes/ep002 --out two_each.png");
  EXPECT_EQ(render::ReadImage(dir_ / "two.png").rgb, render::ReadImage(dir_ / "two_each.png").rgb);
  // metrics over the run directory: the run's own metrics.json, byte for byte.
  RunExpecting(0, "metrics r --out m.json");
  EXPECT_EQ(ReadTextFile(dir_ / "m.json"), ReadTextFile(dir_ / "r" / "metrics.json"));
  RunExpecting(0, "metrics e --out em.json");
  EXPECT_EQ(ReadTextFile(dir_ / "em.json"), ReadTextFile(dir_ / "e" / "metrics.json"));
  ExpectUsageError("video r --out v.avi", "'r' holds 3 episodes: choose one with --episodes N");
  RunExpecting(0, "video e --episodes 1 --out v.avi --fps 5");
  EXPECT_TRUE(fs::exists(dir_ / "v.avi"));
  ExpectUsageError("plot trajectory e --episodes 5 --out x.png",
                   "--episodes: 'e' holds episodes 0 to 1, not 5");
  ExpectUsageError("plot trajectory r/episodes/ep000 --episodes 0 --out x.png",
                   "--episodes: 'r/episodes/ep000' is one record, not a run directory");
  fs::create_directories(dir_ / "empty");
  ExpectUsageError("metrics empty --out x.json",
                   "'empty' is neither a record directory (episode.csv, robots.csv and "
                   "obstacles.csv inside) nor a run directory");
}

// Issue 28: a 20-episode run gave a legend of 40 entries, and default labels were the path for
// a record whose name another shared and "ep001" for the next. The command draws what the library
// draws: SceneFromRecords (one legend entry per robot role past kMaxLegendSeries series) with
// PathLabels' labels, one rule for every record: "ep003" alone or among its run's episodes,
// "<run>/ep003" for all of them beside another run's.
TEST_F(PlotCommandTest, ManyEpisodesAreGroupedAndEveryRecordIsLabelledAlike) {
  RunExpecting(0, "run navigation --policy go-to-goal --episodes 12 --out r --no-images");
  std::vector<fs::path> paths;
  std::vector<EpisodeRecord> records;
  for (int i = 0; i < 12; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "ep%03d", i);
    paths.push_back(dir_ / "r" / "episodes" / name);
    records.push_back(ReadEpisodeRecord(paths.back()));
  }
  const std::vector<std::string> labels = render::PathLabels(paths, 1);
  EXPECT_EQ(labels[0], "ep000");
  EXPECT_EQ(labels[11], "ep011");
  const render::Scene scene = render::SceneFromRecords(records, labels);
  ASSERT_EQ(scene.legend.mode, render::LegendMode::kGroups);
  const render::Figure figure = render::DrawTrajectoryPlot(scene);
  ASSERT_GE(figure.legend.size(), 3u);
  EXPECT_EQ(figure.legend[0].label, "robot");
  EXPECT_EQ(figure.legend[1].label, "ep000 (dark)");
  EXPECT_EQ(figure.legend[2].label, "ep011 (light)");
  RunExpecting(0, "plot trajectory r --out all.png");
  EXPECT_EQ(render::ReadImage(dir_ / "all.png").rgb, figure.image.rgb);

  // One record alone: labelled as among the others.
  RunExpecting(0, "plot trajectory r/episodes/ep003 --out one.png");
  const std::vector<EpisodeRecord> one{records[3]};
  const std::vector<std::string> one_label{"ep003"};
  EXPECT_EQ(render::ReadImage(dir_ / "one.png").rgb,
            render::DrawTrajectoryPlot(render::SceneFromRecords(one, one_label)).image.rgb);
  // Beside another run's ep000 and ep001, every record names its run (was: the path as given for
  // the two that collide, "ep002" for the next).
  RunExpecting(0, "run navigation --policy go-to-goal --episodes 2 --out s --no-images");
  RunExpecting(0, "plot trajectory s r --episodes 0,1 --out mixed.png");
  std::vector<EpisodeRecord> mixed{ReadEpisodeRecord(dir_ / "s" / "episodes" / "ep000"),
                                   ReadEpisodeRecord(dir_ / "s" / "episodes" / "ep001"), records[0],
                                   records[1]};
  const std::vector<std::string> mixed_labels{"s/ep000", "s/ep001", "r/ep000", "r/ep001"};
  EXPECT_EQ(render::ReadImage(dir_ / "mixed.png").rgb,
            render::DrawTrajectoryPlot(render::SceneFromRecords(mixed, mixed_labels)).image.rgb);

  // plot bars labels each metrics.json by its directory, long names included.
  const std::vector<std::string> runs{"sac_precise_scratch_s1", "sac_precise_scratch_s2",
                                      "td3_baseline_long_name", "ddpg_matlab_defaults"};
  std::string args = "plot bars";
  std::vector<LabeledMetrics> metrics;
  for (const std::string& run : runs) {
    fs::create_directories(dir_ / run);
    fs::copy_file(dir_ / "r" / "metrics.json", dir_ / run / "metrics.json");
    args += ' ';
    args += run;
    args += "/metrics.json";
    metrics.push_back({run, ReadMetricsJson(dir_ / run / "metrics.json")});
  }
  args += " --metric success_rate --metric path_length_mean --out bars.png";
  RunExpecting(0, args);
  const std::vector<std::string> names{"success_rate", "path_length_mean"};
  const render::Figure bars = render::DrawBarChart(render::BarChartFromMetrics(metrics, names));
  EXPECT_EQ(render::ReadImage(dir_ / "bars.png").rgb, bars.image.rgb);
  ASSERT_EQ(bars.bar_labels.size(), 8u);
  std::string first = bars.bar_labels[0].text;  // whole, on one or more lines
  first.erase(std::remove(first.begin(), first.end(), '\n'), first.end());
  EXPECT_EQ(first, "sac_precise_scratch_s1");
}

}  // namespace
}  // namespace rlnav
