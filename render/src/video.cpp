#include "rlnav/render/video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <opencv2/videoio.hpp>

#include "axes.h"
#include "canvas.h"
#include "files.h"
#include "rlnav/render/plots.h"
#include "scene_internal.h"
#include "world.h"

namespace rlnav::render {
namespace {

void ValidateOptions(const VideoOptions& o) {
  if (!(o.fps > 0) || !std::isfinite(o.fps)) {
    throw std::invalid_argument("VideoOptions.fps must be positive, got " + std::to_string(o.fps));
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

}  // namespace

int VideoFrameCount(const Scene& scene, const VideoOptions& options) {
  ValidateOptions(options);
  internal::ValidateScene(scene);
  const Eigen::Vector2d span = internal::TimeSpan(scene);
  // A small tolerance so that a span of exactly k frame steps gives k + 1 frames.
  return int(std::floor((span.y() - span.x()) / FrameStep(options) + 1e-9)) + 1;
}

VideoInfo WriteEpisodeVideo(const Scene& scene, const std::filesystem::path& path,
                            const VideoOptions& options, const Style& style_in) {
  const int frames = VideoFrameCount(scene, options);
  internal::RequireWritableTarget(path);
  std::vector<int> codecs;
  const std::string ext = path.extension().string();
  if (ext == ".avi") {
    codecs = {cv::VideoWriter::fourcc('M', 'J', 'P', 'G')};
  } else if (ext == ".mp4") {
    codecs = {cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
              cv::VideoWriter::fourcc('m', 'p', '4', 'v')};
  } else {
    throw std::invalid_argument("video path '" + path.string() +
                                "' must end in .avi (MJPG) or .mp4, got '" + ext + "'");
  }
  // The frame has its own size; the style's scale then applies to it as to any figure.
  Style style = style_in;
  style.width_px = options.width_px;
  style.height_px = options.height_px;
  style.scale = 1.0;
  const internal::Metrics m(style);
  const std::vector<Color> colors = SeriesColors(scene.robots, style);

  std::vector<internal::LegendItem> items;
  for (std::size_t i = 0; i < scene.robots.size(); ++i) {
    items.push_back(
        {scene.robots[i].name.empty() ? "robot " + std::to_string(i + 1) : scene.robots[i].name,
         colors[i], internal::SwatchKind::kDisc, internal::Shade(colors[i], 0.6)});
  }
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

  const std::filesystem::path tmp = internal::TempSibling(path);
  cv::VideoWriter writer;
  for (int fourcc : codecs) {
    if (writer.open(tmp.string(), cv::CAP_FFMPEG, fourcc, options.fps,
                    cv::Size(m.width, m.height))) {
      break;
    }
  }
  if (!writer.isOpened()) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("no video encoder available for '" + path.string() + "'");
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
  std::filesystem::rename(tmp, path);
  return {frames, span.y() - span.x()};
}

}  // namespace rlnav::render
