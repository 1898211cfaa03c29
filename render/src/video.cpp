#include "rlnav/render/video.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#if RLNAV_VIDEO
#include <opencv2/videoio.hpp>
#endif

#include "axes.h"
#include "canvas.h"
#include "files.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/text.h"
#include "rlnav/render/plots.h"
#include "scene_internal.h"
#include "world.h"

namespace rlnav::render {
namespace {

void ValidateOptions(const VideoOptions& o) {
  if (!(o.fps > 0 && o.fps <= kMaxVideoFps)) {
    throw std::invalid_argument(
        "VideoOptions.fps: expected 0 < fps <= " + std::to_string(static_cast<int>(kMaxVideoFps)) +
        ", got " + std::to_string(o.fps));
  }
  if (!(o.playback_speed > 0) || !std::isfinite(o.playback_speed)) {
    throw std::invalid_argument("VideoOptions.playback_speed must be positive, got " +
                                std::to_string(o.playback_speed));
  }
  if (!(o.trail_s >= 0)) {
    throw std::invalid_argument("VideoOptions.trail_s must be >= 0, got " +
                                std::to_string(o.trail_s));
  }
  if (o.width_px < 200 || o.height_px < 150 || o.width_px % 2 != 0 || o.height_px % 2 != 0) {
    throw std::invalid_argument(
        "VideoOptions.width_px x height_px must be even and at least "
        "200x150, got " +
        std::to_string(o.width_px) + "x" + std::to_string(o.height_px));
  }
}

double FrameStep(const VideoOptions& o) {
  return o.playback_speed / o.fps;
}

#if RLNAV_VIDEO
// OpenCV's writer does not report failed writes (a full disk leaves a truncated file), so the
// reason is asked of the file system: writes and flushes 1 MiB beside `path` and returns the
// error it meets ("No space left on device"), or "" if the probe succeeds.
std::string WriteProbeError(const std::filesystem::path& path) {
  const std::filesystem::path probe = TemporarySibling(path, ".probe");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) return std::strerror(errno);
  std::string error;
  const std::vector<char> block(1 << 16, 0);
  for (int i = 0; i < 16 && error.empty(); ++i) {
    std::size_t done = 0;
    while (done < block.size()) {
      const ssize_t n = ::write(fd, block.data() + done, block.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        error = std::strerror(errno);
        break;
      }
      done += static_cast<std::size_t>(n);
    }
  }
  if (error.empty() && ::fsync(fd) != 0) error = std::strerror(errno);
  ::close(fd);
  ::unlink(probe.c_str());
  return error;
}

// Removes the temporary unless the video was committed.
class TempVideo {
 public:
  explicit TempVideo(std::filesystem::path path) : path_(std::move(path)) {}
  ~TempVideo() {
    if (!committed_) ::unlink(path_.c_str());
  }
  TempVideo(const TempVideo&) = delete;
  TempVideo& operator=(const TempVideo&) = delete;
  const std::filesystem::path& path() const { return path_; }
  void Committed() { committed_ = true; }

 private:
  std::filesystem::path path_;
  bool committed_ = false;
};

// Decodes `file` and returns its number of frames (0 if it cannot be opened).
int CountFrames(const std::filesystem::path& file) {
  cv::VideoCapture capture(file.string(), cv::CAP_FFMPEG);
  if (!capture.isOpened()) return 0;
  int frames = 0;
  while (capture.grab())
    ++frames;
  return frames;
}

#endif  // RLNAV_VIDEO

}  // namespace

int VideoFrameCount(const Scene& scene, const VideoOptions& options) {
  ValidateOptions(options);
  ValidateScene(scene);
  const Eigen::Vector2d span = internal::TimeSpan(scene);
  // A small tolerance so that a span of exactly k frame steps gives k + 1 frames.
  const double frames = std::floor((span.y() - span.x()) / FrameStep(options) + 1e-9) + 1.0;
  if (!(frames <= kMaxVideoFrames)) {
    throw std::invalid_argument("video: expected at most " + std::to_string(kMaxVideoFrames) +
                                " frames, got " + FormatShortestDouble(frames) +
                                " (lower the fps or raise the playback speed)");
  }
  return static_cast<int>(frames);
}

bool VideoSupported() {
  return RLNAV_VIDEO != 0;
}

VideoInfo WriteEpisodeVideo(const Scene& scene, const std::filesystem::path& path,
                            const VideoOptions& options, const Style& style_in) {
  const int frames = VideoFrameCount(scene, options);
  internal::RequireWritableTarget(path);
  const std::string ext = path.extension().string();
  if (ext != ".avi" && ext != ".mp4") {
    throw std::invalid_argument("video path '" + path.string() +
                                "' must end in .avi (MJPG) or .mp4, got '" + ext + "'");
  }
#if !RLNAV_VIDEO
  (void)frames;
  (void)style_in;
  throw std::runtime_error("cannot write '" + path.string() + "': " + std::string(kNoVideoReason));
#else
  const std::vector<int> codecs =
      ext == ".avi" ? std::vector<int>{cv::VideoWriter::fourcc('M', 'J', 'P', 'G')}
                    : std::vector<int>{cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                                       cv::VideoWriter::fourcc('m', 'p', '4', 'v')};
  // The frame has its own size; the style's scale then applies to it as to any figure.
  Style style = style_in;
  style.width_px = options.width_px;
  style.height_px = options.height_px;
  style.scale = 1.0;
  const internal::Metrics m(style);
  const std::vector<Color> colors = SeriesColors(scene.robots, style, scene.legend.mode);

  std::vector<internal::LegendItem> items =
      internal::RobotLegend(scene.robots, colors, scene.legend, true);
  if (!scene.goals.empty()) items.push_back({"goal", style.goal, internal::SwatchKind::kCross});
  const double top = internal::TitleBand(scene.title, m);
  const internal::WorldLayout L = internal::LayoutWorld(scene, items, m.width, m.height, top, m);

  // Static layer once: grid, frame, obstacle paths, goals, legend, title.
  internal::Canvas base(m.width, m.height, style.background);
  internal::DrawPanelBackground(base, L.map, L.x, L.y, style, m, true);
  {
    internal::ClippedView view = internal::ClipTo(base, L.map);
    internal::DrawObstaclePaths(view.canvas, view.map, scene, style, m);
    internal::DrawGoals(view.canvas, view.map, scene, style, m);
  }
  internal::DrawFrame(base, L.map, L.x, L.y, style, m);
  internal::DrawTitle(base, scene.title, style, m);
  internal::DrawLegend(base, items, L.legend, L.legend_x, L.legend_y, style, m);

  // The encoder writes a temporary beside the (link-resolved) target; it is renamed into place
  // only after it has been read back whole.
  const std::filesystem::path target = ResolveOutputPath(path);
  TempVideo tmp(TemporarySibling(target, ext));
  cv::VideoWriter writer;
  for (int fourcc : codecs) {
    if (writer.open(tmp.path().string(), cv::CAP_FFMPEG, fourcc, options.fps,
                    cv::Size(m.width, m.height))) {
      break;
    }
  }
  if (!writer.isOpened()) {
    const std::string reason = WriteProbeError(target);
    throw std::runtime_error("cannot write '" + path.string() +
                             "': " + (reason.empty() ? "no video encoder available" : reason));
  }

  const Eigen::Vector2d span = internal::TimeSpan(scene);
  internal::Canvas frame(m.width, m.height, style.background);
  for (int f = 0; f < frames; ++f) {
    const double t = std::min(span.x() + f * FrameStep(options), span.y());
    base.mat().copyTo(frame.mat());
    {
      internal::ClippedView view = internal::ClipTo(frame, L.map);
      for (const Obstacle& o : scene.obstacles) {
        internal::DrawObstacle(view.canvas, view.map, o, o.CentreAt(t), style.obstacle,
                               &style.obstacle_fill, std::max(1.0, 0.75 * m.line), {});
      }
      const double t_begin =
          options.trail_s > 0 ? t - options.trail_s : -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < scene.robots.size(); ++i) {
        const RobotSeries& r = scene.robots[i];
        if (t >= r.times.front()) {
          view.canvas.Polyline(internal::PathPixels(view.map, r, t_begin, t), colors[i], m.line);
        }
      }
      for (std::size_t i = 0; i < scene.robots.size(); ++i) {
        internal::DrawRobot(view.canvas, view.map, internal::PoseAt(scene.robots[i], t),
                            scene.robot_radius, colors[i], internal::Shade(colors[i], 0.6), m);
      }
    }
    char stamp[64];
    std::snprintf(stamp, sizeof stamp, "t = %.2f s", t);
    // The time stamp goes under the legend, right of the plot, where nothing else is drawn.
    frame.Text(stamp, {L.legend_x + m.pad, L.legend_y + L.legend.height + 1.5 * m.font}, m.font,
               style.text, internal::HAlign::kLeft, internal::VAlign::kTop, true);
    writer.write(frame.mat());
  }
  writer.release();
  const int written = CountFrames(tmp.path());
  if (written != frames) {
    const std::string reason = WriteProbeError(target);
    throw std::runtime_error(
        "cannot write '" + path.string() +
        "': " + (reason.empty() ? "the video encoder" : reason + "; the encoder") +
        " left a file with " + std::to_string(written) + " of the " + std::to_string(frames) +
        " frames readable; nothing was written under the final name");
  }
  CommitTemporaryFile(tmp.path(), path);
  tmp.Committed();
  return {frames, span.y() - span.x()};
#endif  // RLNAV_VIDEO
}

}  // namespace rlnav::render
