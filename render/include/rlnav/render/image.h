#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "rlnav/render/style.h"

namespace rlnav::render {

/// An 8-bit RGB raster, row-major, 3 bytes per pixel, top row first.
struct Image {
  int width = 0;                  ///< Width in pixels.
  int height = 0;                 ///< Height in pixels.
  std::vector<std::uint8_t> rgb;  ///< (height x width x 3) bytes [r, g, b].

  /// Colour of pixel column `x`, row `y` (0-based, y down). Throws std::out_of_range outside.
  Color At(int x, int y) const;
};

/// Encodes `image` as PNG and writes it to `path` atomically: the bytes go to a temporary file in
/// the same directory, which is then renamed onto `path`. Throws std::invalid_argument for an empty
/// image or a missing directory, std::runtime_error when writing fails.
void WritePng(const Image& image, const std::filesystem::path& path);

/// Encodes `image` as PNG bytes (deterministic: same image, same bytes).
std::vector<std::uint8_t> EncodePng(const Image& image);

/// Reads a PNG (or any format OpenCV's imgcodecs decodes) into an RGB image. Throws
/// std::invalid_argument naming the path when it cannot be read.
Image ReadImage(const std::filesystem::path& path);

}  // namespace rlnav::render
