#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "rlnav/render/style.h"

namespace rlnav::render {

/// The largest image drawn, written or read: 16384 pixels a side and 2^26 pixels in all (8192 x
/// 8192). It bounds the memory a figure's size or a PNG can claim: at most 256 MiB of decoded
/// rows and 192 MiB of RGB, and those only for a file whose image data could hold them (deflate
/// packs at most 1032 bytes into one, so at least 256 KiB of it).
inline constexpr int kMaxImageSide = 16384;
inline constexpr long kMaxImagePixels = 1L << 26;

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

/// Encodes `image` as PNG bytes: 8-bit RGB, adaptive filtering, deflate level 6 (zlib); the same
/// image gives the same bytes with one zlib. Throws std::invalid_argument beyond kMaxImageSide or
/// kMaxImagePixels.
std::vector<std::uint8_t> EncodePng(const Image& image);

/// Reads a PNG into an RGB image: 8-bit grey, grey + alpha, RGB, RGBA or palette, not interlaced
/// (alpha is dropped), within kMaxImageSide and kMaxImagePixels, a file of at most 256 MiB.
/// Throws std::invalid_argument "cannot read image '<path>': <why>" when it cannot be read, is no
/// PNG, is damaged (a chunk's CRC, truncation, corrupt data) or is of another kind.
Image ReadImage(const std::filesystem::path& path);

}  // namespace rlnav::render
