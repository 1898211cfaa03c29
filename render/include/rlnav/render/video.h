#pragma once

#include <filesystem>
#include <string_view>

#include "rlnav/render/scene.h"
#include "rlnav/render/style.h"

namespace rlnav::render {

/// The most frames per second a video may have (players and encoders handle up to a few hundred).
inline constexpr double kMaxVideoFps = 240.0;
/// The most frames one video may hold: about 28 h at 10 fps, well beyond any episode.
inline constexpr int kMaxVideoFrames = 1'000'000;

/// How an episode video is timed and sized.
struct VideoOptions {
  double fps = 10.0;            ///< Frames per second of the file, 0 < fps <= kMaxVideoFps.
  double playback_speed = 1.0;  ///< Simulated seconds per second of video, finite > 0.
  double trail_s = 0.0;         ///< Length of the trail behind each robot, seconds (0: whole past).
  int width_px = 960;           ///< Frame width, pixels (even).
  int height_px = 720;          ///< Frame height, pixels (even).
};

/// Summary of a written video.
struct VideoInfo {
  int frames = 0;           ///< Number of frames written.
  double duration_s = 0.0;  ///< Simulated time covered, seconds.
};

/// Number of frames WriteEpisodeVideo writes for `scene`: one per 1/fps of video from the earliest
/// to the latest robot time stamp, both included. Throws std::invalid_argument for options out of
/// range or more than kMaxVideoFrames frames.
int VideoFrameCount(const Scene& scene, const VideoOptions& options);

/// Whether this build writes videos: false for a build with RLNAV_VIDEO=OFF (the wheel), whose
/// WriteEpisodeVideo throws std::runtime_error "cannot write '<path>': " + kNoVideoReason after
/// checking the scene, the options, the target and its extension as a video build does.
bool VideoSupported();
inline constexpr std::string_view kNoVideoReason =
    "this rlnav is built without video (RLNAV_VIDEO=OFF, as the Python wheel is, which leaves out "
    "OpenCV's video I/O and the FFmpeg libraries it links); build rlnav from source for videos "
    "(README, \"From source\"), or draw the episodes with `rlnav plot`";

/// Writes an episode video of `scene` to `path`: robots and obstacles moving, trails and a time
/// stamp. The container follows the extension: ".avi" uses MJPG, ".mp4" uses the first available of
/// H.264 and MPEG-4 part 2. Written atomically: the encoder fills a temporary in the directory of
/// the target (a symbolic link's target), which is read back and renamed into place only if it
/// holds every frame. Throws std::invalid_argument for bad input, an unknown extension or a target
/// that is not a regular file, std::runtime_error with the reason (e.g. "No space left on device")
/// when the file cannot be written whole or no encoder for the container is available; nothing is
/// then left under `path` or beside it.
VideoInfo WriteEpisodeVideo(const Scene& scene, const std::filesystem::path& path,
                            const VideoOptions& options = {}, const Style& style = {});

}  // namespace rlnav::render
