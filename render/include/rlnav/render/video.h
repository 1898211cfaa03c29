#pragma once

#include <filesystem>

#include "rlnav/render/scene.h"
#include "rlnav/render/style.h"

namespace rlnav::render {

/// How an episode video is timed and sized.
struct VideoOptions {
  double fps = 10.0;            ///< Frames per second of the file, > 0.
  double playback_speed = 1.0;  ///< Simulated seconds per second of video, > 0.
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
/// to the latest robot time stamp, both included.
int VideoFrameCount(const Scene& scene, const VideoOptions& options);

/// Writes an episode video of `scene` to `path`: robots and obstacles moving, trails and a time
/// stamp. The container follows the extension: ".avi" uses MJPG, ".mp4" uses the first available of
/// H.264 and MPEG-4 part 2. Written atomically (temporary name in the same directory, then
/// renamed). Throws std::invalid_argument for bad input or an unknown extension, std::runtime_error
/// when no encoder for the container is available.
VideoInfo WriteEpisodeVideo(const Scene& scene, const std::filesystem::path& path,
                            const VideoOptions& options = {}, const Style& style = {});

}  // namespace rlnav::render
