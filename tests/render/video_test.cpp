#include "rlnav/render/video.h"

#include <sys/resource.h>
#include <sys/stat.h>

#include <csignal>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "pixels.h"

namespace rlnav::render {
namespace {

Scene ShortEpisode() {
  Scene s;
  s.half_extents = {5, 5};
  RobotSeries r;
  r.name = "leader";
  for (int k = 0; k <= 20; ++k) {  // 2 s at 10 Hz
    r.times.push_back(0.1 * k);
    r.poses.emplace_back(-4 + 0.2 * k, 0.0, 0.0);
  }
  s.robots.push_back(r);
  Obstacle o;
  o.centre = {0, -3};
  o.radius = 0.5;
  o.path_times = {0, 2};
  o.path = {{0, -3}, {0, 3}};
  s.obstacles.push_back(o);
  return s;
}

// Decodes the video at `path` and expects `count` frames of width x height pixels.
void ExpectFramesOfSize(const std::filesystem::path& path, int count, int width, int height) {
  cv::VideoCapture cap(path.string());
  ASSERT_TRUE(cap.isOpened()) << path;
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) {
    EXPECT_EQ(f.cols, width);
    EXPECT_EQ(f.rows, height);
    ++frames;
  }
  EXPECT_EQ(frames, count) << path;
}

int RegularFiles(const std::filesystem::path& dir) {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files += e.is_regular_file();
  return files;
}

VideoOptions Small() {
  VideoOptions v;
  v.width_px = 480;
  v.height_px = 360;
  return v;
}

TEST(Video, AviHasOneFramePerFrameStepAndTheFrameSize) {
  const auto dir = testing::FreshDir("video");
  const Scene s = ShortEpisode();
  VideoOptions opt = Small();
  EXPECT_EQ(VideoFrameCount(s, opt), 21);
  opt.playback_speed = 2.0;  // 0.2 s of episode per frame
  EXPECT_EQ(VideoFrameCount(s, opt), 11);
  const VideoInfo info = WriteEpisodeVideo(s, dir / "ep.avi", opt);
  EXPECT_EQ(info.frames, 11);
  EXPECT_DOUBLE_EQ(info.duration_s, 2.0);
  ExpectFramesOfSize(dir / "ep.avi", 11, 480, 360);
  EXPECT_EQ(RegularFiles(dir), 1);  // the temporary was renamed away
}

// MP4 (Debian's OpenCV encodes through FFmpeg: "avc1" if its FFmpeg has an H.264 encoder, else
// MPEG-4 part 2 "mp4v", which Debian's FFmpeg always has).
TEST(Video, Mp4HasTheFrameCountAndSize) {
  const auto dir = testing::FreshDir("video_mp4");
  const Scene s = ShortEpisode();
  const std::filesystem::path out = dir / "ep.mp4";
  const VideoInfo info = WriteEpisodeVideo(s, out, Small());
  EXPECT_EQ(info.frames, 21);
  ExpectFramesOfSize(out, 21, 480, 360);
  EXPECT_EQ(RegularFiles(dir), 1);  // the temporary was renamed away
}

TEST(Video, BadInputIsRejected) {
  const auto dir = testing::FreshDir("video_bad");
  EXPECT_THROW(WriteEpisodeVideo(ShortEpisode(), dir / "ep.gif", Small()), std::invalid_argument);
  VideoOptions odd = Small();
  odd.width_px = 481;
  EXPECT_THROW(WriteEpisodeVideo(ShortEpisode(), dir / "ep.avi", odd), std::invalid_argument);
  VideoOptions fps = Small();
  fps.fps = 0;
  EXPECT_THROW(VideoFrameCount(ShortEpisode(), fps), std::invalid_argument);
  EXPECT_THROW(WriteEpisodeVideo(Scene{}, dir / "ep.avi", Small()), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

// Issue 14 item 5: --fps 1e9 gave -2147483647 frames and "success".
TEST(Video, FpsAndFrameCountAreBounded) {
  VideoOptions o = Small();
  o.fps = 1e9;
  EXPECT_THROW(VideoFrameCount(ShortEpisode(), o), std::invalid_argument);
  o.fps = kMaxVideoFps;
  EXPECT_EQ(VideoFrameCount(ShortEpisode(), o), 481);  // 2 s at 240 fps, both ends
  o.playback_speed = 1e-6;                             // 2 s of episode over 23 days of video
  EXPECT_THROW(VideoFrameCount(ShortEpisode(), o), std::invalid_argument);
}

// Issue 14 item 3: OpenCV's writer ignores failed writes; on a full disk (here: the file size
// limit, which fails writes the same way) the video is read back, found short, and nothing is left
// under the final name or beside it.
TEST(Video, AVideoThatCannotBeWrittenWholeIsAnErrorWithTheReason) {
  const auto dir = testing::FreshDir("video_full");
  struct rlimit old_limit {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limit = old_limit;
  limit.rlim_cur = 16 * 1024;  // a few frames of the ~500 KB video
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string error;
  try {
    WriteEpisodeVideo(ShortEpisode(), dir / "ep.avi", Small());
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("cannot write '" + (dir / "ep.avi").string() + "': File too large"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find(" of the 21 frames readable; nothing was written under the final name"),
            std::string::npos)
      << error;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

// Issue 14 item 1: the video goes to a link's target; a FIFO is refused.
TEST(Video, WritesThroughALinkAndRefusesAFifo) {
  const auto dir = testing::FreshDir("video_link");
  std::filesystem::create_symlink("real.avi", dir / "link.avi");
  WriteEpisodeVideo(ShortEpisode(), dir / "link.avi", Small());
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(dir / "link.avi")));
  ExpectFramesOfSize(dir / "real.avi", 21, 480, 360);
  ASSERT_EQ(::mkfifo((dir / "pipe.avi").c_str(), 0600), 0);
  EXPECT_THROW(WriteEpisodeVideo(ShortEpisode(), dir / "pipe.avi", Small()), std::invalid_argument);
  EXPECT_TRUE(std::filesystem::is_fifo(std::filesystem::symlink_status(dir / "pipe.avi")));
  EXPECT_EQ(RegularFiles(dir), 2);  // real.avi, and the link to it: no temporary
}

}  // namespace
}  // namespace rlnav::render
