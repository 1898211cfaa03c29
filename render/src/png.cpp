// PNG (ISO/IEC 15948) written and read with zlib alone: 8-bit RGB images out; 8-bit grey, grey +
// alpha, RGB, RGBA and palette images, not interlaced, in. Before issue 28 this went through
// OpenCV's imgcodecs, whose Debian build links GDAL, GDCM and OpenEXR (about 150 libraries): a
// wheel that bundled them would have been over 100 MB for writing a plot.
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/io/file_io.h"
#include "rlnav/render/image.h"

namespace rlnav::render {
namespace {

constexpr std::array<std::uint8_t, 8> kSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
constexpr std::uint32_t kMaxSide = kMaxImageSide;
constexpr std::uint64_t kMaxPixels = kMaxImagePixels;
/// The largest PNG file ReadImage reads.
constexpr FileSizeLimit kPngFileSizeLimit{std::uintmax_t{256} << 20, "a PNG file"};

void PutU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

std::uint32_t GetU32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

void PutChunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data,
              std::size_t size) {
  PutU32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  PutU32(out, static_cast<std::uint32_t>(
                  crc32(0L, out.data() + start, static_cast<uInt>(out.size() - start))));
}

int Paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// What filter `type` predicts byte i of a row to be (`bpp` bytes a pixel), from the unfiltered
// bytes left of it in `row`, above it in `up` (zeros for the first row) and above-left: the encoder
// subtracts it, the decoder adds it back.
int Predict(int type, const std::uint8_t* row, const std::uint8_t* up, std::size_t i,
            std::size_t bpp) {
  const int a = i >= bpp ? row[i - bpp] : 0;
  const int b = up[i];
  const int c = i >= bpp ? up[i - bpp] : 0;
  switch (type) {
    case 1:
      return a;
    case 2:
      return b;
    case 3:
      return (a + b) / 2;
    case 4:
      return Paeth(a, b, c);
    default:
      return 0;
  }
}

// Filter type `type` of one row against the row above (`up`) into `out`.
void FilterRow(int type, const std::uint8_t* row, const std::uint8_t* up, std::size_t size,
               std::size_t bpp, std::uint8_t* out) {
  for (std::size_t i = 0; i < size; ++i)
    out[i] = static_cast<std::uint8_t>(row[i] - Predict(type, row, up, i, bpp));
}

[[noreturn]] void Bad(const std::string& path, const std::string& what) {
  throw std::invalid_argument("cannot read image '" + path + "': " + what);
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != std::size_t(image.width) * std::size_t(image.height) * 3) {
    throw std::invalid_argument("EncodePng: image is empty or its rgb size (" +
                                std::to_string(image.rgb.size()) + ") is not width*height*3");
  }
  if (std::uint32_t(image.width) > kMaxSide || std::uint32_t(image.height) > kMaxSide ||
      std::uint64_t(image.width) * std::uint64_t(image.height) > kMaxPixels) {
    throw std::invalid_argument("EncodePng: " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + ": expected at most " +
                                std::to_string(kMaxSide) + " pixels a side and " +
                                std::to_string(kMaxPixels) + " in all");
  }
  // Each row with the filter whose bytes, read as signed, sum smallest in magnitude (the usual
  // heuristic), then deflated at level 6: the same pixels give the same bytes.
  const std::size_t stride = std::size_t(image.width) * 3;
  std::vector<std::uint8_t> filtered((stride + 1) * std::size_t(image.height));
  std::vector<std::uint8_t> zeros(stride, 0), trial(stride);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* row = image.rgb.data() + std::size_t(y) * stride;
    const std::uint8_t* up = y > 0 ? row - stride : zeros.data();
    std::uint8_t* out = filtered.data() + std::size_t(y) * (stride + 1);
    long best_cost = std::numeric_limits<long>::max();
    for (int type = 0; type <= 4; ++type) {
      FilterRow(type, row, up, stride, 3, trial.data());
      long cost = 0;
      for (std::uint8_t v : trial)
        cost += std::abs(static_cast<int>(static_cast<std::int8_t>(v)));
      if (cost < best_cost) {
        best_cost = cost;
        out[0] = static_cast<std::uint8_t>(type);
        std::copy(trial.begin(), trial.end(), out + 1);
      }
    }
  }
  uLongf deflated_size = compressBound(static_cast<uLong>(filtered.size()));
  std::vector<std::uint8_t> deflated(deflated_size);
  if (compress2(deflated.data(), &deflated_size, filtered.data(),
                static_cast<uLong>(filtered.size()), 6) != Z_OK) {
    throw std::runtime_error("PNG encoding failed (zlib)");
  }

  std::vector<std::uint8_t> png(kSignature.begin(), kSignature.end());
  std::vector<std::uint8_t> header;
  PutU32(header, static_cast<std::uint32_t>(image.width));
  PutU32(header, static_cast<std::uint32_t>(image.height));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, adaptive, no interlace
  PutChunk(png, "IHDR", header.data(), header.size());
  PutChunk(png, "IDAT", deflated.data(), deflated_size);
  PutChunk(png, "IEND", nullptr, 0);
  return png;
}

namespace {

Image DecodePng(std::string_view bytes, const std::string& path) {
  const auto* data = reinterpret_cast<const std::uint8_t*>(bytes.data());
  if (bytes.size() < kSignature.size() || !std::equal(kSignature.begin(), kSignature.end(), data)) {
    Bad(path, "not a PNG file (no PNG signature)");
  }
  std::size_t at = kSignature.size();
  std::uint32_t width = 0, height = 0;
  int color_type = -1;
  std::vector<std::uint8_t> palette, compressed;
  bool ended = false;
  while (!ended) {
    if (bytes.size() - at < 12) Bad(path, "truncated at byte " + std::to_string(at));
    const std::uint32_t size = GetU32(data + at);
    const std::string type(bytes.substr(at + 4, 4));
    if (size > bytes.size() - at - 12) {
      Bad(path, "chunk " + type + " at byte " + std::to_string(at) + " runs past the end");
    }
    const std::uint8_t* body = data + at + 8;
    const std::uint32_t crc = static_cast<std::uint32_t>(crc32(0L, data + at + 4, size + 4));
    if (crc != GetU32(body + size)) {
      Bad(path, "chunk " + type + " at byte " + std::to_string(at) + " fails its CRC");
    }
    if (at == kSignature.size() && type != "IHDR") Bad(path, "the first chunk is not IHDR");
    if (type == "IHDR") {
      if (at != kSignature.size()) Bad(path, "a second IHDR at byte " + std::to_string(at));
      if (size != 13) Bad(path, "IHDR of " + std::to_string(size) + " bytes, not 13");
      width = GetU32(body);
      height = GetU32(body + 4);
      const int depth = body[8];
      color_type = body[9];
      if (width == 0 || height == 0 || width > kMaxSide || height > kMaxSide ||
          std::uint64_t{width} * height > kMaxPixels) {
        Bad(path, std::to_string(width) + "x" + std::to_string(height) + " pixels (expected 1 to " +
                      std::to_string(kMaxSide) + " a side and at most " +
                      std::to_string(kMaxPixels) + " in all)");
      }
      if (depth != 8 || (color_type != 0 && color_type != 2 && color_type != 3 && color_type != 4 &&
                         color_type != 6)) {
        Bad(path, "bit depth " + std::to_string(depth) + ", colour type " +
                      std::to_string(color_type) +
                      " (supported: 8 bits of grey, grey + alpha, RGB, RGBA or a palette)");
      }
      if (body[10] != 0 || body[11] != 0) Bad(path, "unknown compression or filter method");
      if (body[12] != 0) Bad(path, "interlaced (supported: not interlaced)");
    } else if (type == "PLTE") {
      if (size == 0 || size % 3 != 0 || size > 768)
        Bad(path, "a PLTE of " + std::to_string(size) + " bytes");
      palette.assign(body, body + size);
    } else if (type == "IDAT") {
      compressed.insert(compressed.end(), body, body + size);
    } else if (type == "IEND") {
      ended = true;
    } else if ((type[0] & 0x20) == 0) {
      Bad(path, "unknown critical chunk " + type);
    }
    at += std::size_t{size} + 12;
  }
  if (color_type == 3 && palette.empty()) Bad(path, "a palette image without PLTE");
  const std::size_t channels = color_type == 2 ? 3 : color_type == 4 ? 2 : color_type == 6 ? 4 : 1;
  const std::size_t stride = std::size_t{width} * channels;
  // Deflate packs at most 1032 bytes into one (258-byte matches in 2 bits): image data too short
  // for the size the header claims is refused before the rows are allocated, so that a small
  // file cannot make the reader reserve hundreds of MiB.
  const std::size_t raw_bytes = (stride + 1) * height;
  if (compressed.size() < raw_bytes / 1032) Bad(path, "image data too short for its size");
  std::vector<std::uint8_t> raw(raw_bytes);
  uLongf raw_size = static_cast<uLongf>(raw.size());
  const int z =
      uncompress(raw.data(), &raw_size, compressed.data(), static_cast<uLong>(compressed.size()));
  if (z != Z_OK || raw_size != raw.size()) {
    Bad(path, z == Z_OK || z == Z_BUF_ERROR ? "image data of the wrong size"
                                            : "corrupt image data (zlib)");
  }
  // Unfilter in place, row by row.
  std::vector<std::uint8_t> zeros(stride, 0);
  for (std::uint32_t y = 0; y < height; ++y) {
    std::uint8_t* line = raw.data() + std::size_t{y} * (stride + 1);
    const int type = line[0];
    if (type > 4)
      Bad(path, "row " + std::to_string(y) + " has filter type " + std::to_string(type));
    std::uint8_t* row = line + 1;
    const std::uint8_t* up = y > 0 ? row - (stride + 1) : zeros.data();
    // Left to right, so that the bytes left of i are unfiltered when it is.
    for (std::size_t i = 0; i < stride; ++i)
      row[i] = static_cast<std::uint8_t>(row[i] + Predict(type, row, up, i, channels));
  }
  Image image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.rgb.resize(std::size_t{width} * height * 3);
  for (std::uint32_t y = 0; y < height; ++y) {
    const std::uint8_t* row = raw.data() + std::size_t{y} * (stride + 1) + 1;
    std::uint8_t* out = image.rgb.data() + std::size_t{y} * width * 3;
    for (std::uint32_t x = 0; x < width; ++x, out += 3) {
      const std::uint8_t* p = row + std::size_t{x} * channels;
      if (color_type == 3) {
        if (std::size_t{p[0]} * 3 + 2 >= palette.size()) {
          Bad(path, "palette index " + std::to_string(p[0]) + " outside its PLTE");
        }
        std::copy_n(palette.data() + std::size_t{p[0]} * 3, 3, out);
      } else if (channels <= 2) {
        out[0] = out[1] = out[2] = p[0];  // grey; alpha is dropped
      } else {
        std::copy_n(p, 3, out);  // RGB; alpha is dropped
      }
    }
  }
  return image;
}

}  // namespace

Image ReadImage(const std::filesystem::path& path) {
  std::string bytes;
  try {
    bytes = ReadTextFile(path, kPngFileSizeLimit);
  } catch (const std::exception& e) {
    // "<path>: cannot read file: No such file or directory" and the like, as every reader says.
    throw std::invalid_argument("cannot read image '" + path.string() + "': " + e.what());
  }
  return DecodePng(bytes, path.string());
}

}  // namespace rlnav::render
