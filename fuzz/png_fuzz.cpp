// PNG files (render::ReadImage, render/src/png.cpp: rlnav's own decoder, which `rlnav plot`'s
// tests and any user's figures go through): either an RGB image within the size limits whose
// pixels fill it exactly and that encodes and decodes back to itself, or std::invalid_argument
// naming the file; nothing else.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/image.h"

namespace {

// `bytes` with every chunk's CRC recomputed (big-endian, over type and data, as PNG defines it),
// as far as the chunk lengths stay inside the input: so that mutations reach the chunk contents
// and the image data behind the checksums.
std::string WithValidChunkCrcs(std::string_view bytes) {
  std::string out(bytes);
  std::size_t at = 8;  // after the signature
  while (out.size() >= at + 12) {
    const auto* p = reinterpret_cast<const unsigned char*>(out.data()) + at;
    const std::size_t length = (std::size_t{p[0]} << 24) | (std::size_t{p[1]} << 16) |
                               (std::size_t{p[2]} << 8) | std::size_t{p[3]};
    if (length > out.size() - at - 12) break;
    const std::uint32_t crc = rlnav::fuzz::Crc32({p + 4, length + 4});
    for (int i = 0; i < 4; ++i)
      out[at + 8 + length + static_cast<std::size_t>(i)] =
          static_cast<char>((crc >> (24 - 8 * i)) & 0xFFu);
    at += length + 12;
  }
  return out;
}

void Read(std::string_view bytes) {
  const auto path = rlnav::fuzz::AsFile(bytes, "image.png");
  rlnav::render::Image image;
  try {
    image = rlnav::render::ReadImage(path);
  } catch (const std::invalid_argument& e) {
    rlnav::fuzz::CheckNamesFile(e, "image.png");
    return;
  }
  if (image.width < 1 || image.height < 1 || image.width > rlnav::render::kMaxImageSide ||
      image.height > rlnav::render::kMaxImageSide ||
      long{image.width} * image.height > rlnav::render::kMaxImagePixels ||
      image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3) {
    rlnav::fuzz::ContractViolation("an image outside the limits or of the wrong size was read");
  }
  // What was read encodes, and the encoding reads back to the same pixels.
  const auto png = rlnav::render::EncodePng(image);
  const auto again = rlnav::fuzz::AsFile(
      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), "again.png");
  if (rlnav::render::ReadImage(again).rgb != image.rgb) {
    rlnav::fuzz::ContractViolation("an image read did not survive EncodePng and ReadImage");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  Read(bytes);
  Read(WithValidChunkCrcs(bytes));
  return 0;
}
