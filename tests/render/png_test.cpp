// The PNG codec of render/src/png.cpp against an independent one (OpenCV's imgcodecs, which the
// library no longer links), PNGs built by hand (palette, grey), and damaged or hostile files.
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "pixels.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/bar_chart.h"
#include "rlnav/render/image.h"
#include "rlnav/render/plots.h"

namespace rlnav::render {
namespace {

namespace fs = std::filesystem;

Image Noise(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  Image img{w, h, std::vector<std::uint8_t>(std::size_t(w) * std::size_t(h) * 3)};
  for (std::uint8_t& v : img.rgb)
    v = static_cast<std::uint8_t>(rng() % 7 == 0 ? rng() : 200);  // runs and noise: every filter
  return img;
}

// One chunk: length, type, data, CRC.
void Chunk(std::string& png, const std::string& type, const std::string& data) {
  for (int s = 24; s >= 0; s -= 8)
    png.push_back(static_cast<char>((data.size() >> s) & 0xFF));
  const std::string body = type + data;
  png += body;
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size())));
  for (int s = 24; s >= 0; s -= 8)
    png.push_back(static_cast<char>((crc >> s) & 0xFF));
}

std::string Be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A PNG of `w` x `h` with colour type `color_type` (bit depth `depth`), whose filtered rows are
// `rows` (each a filter byte and the row's bytes), with a PLTE of `palette` if not empty.
std::string HandMade(std::uint32_t w, std::uint32_t h, int color_type, const std::string& rows,
                     const std::string& palette = "", int depth = 8, int interlace = 0) {
  std::string png = "\x89PNG\r\n\x1a\n";
  Chunk(png, "IHDR",
        Be32(w) + Be32(h) +
            std::string{static_cast<char>(depth), static_cast<char>(color_type), 0, 0,
                        static_cast<char>(interlace)});
  if (!palette.empty()) Chunk(png, "PLTE", palette);
  uLongf size = compressBound(static_cast<uLong>(rows.size()));
  std::string deflated(size, '\0');
  EXPECT_EQ(
      compress2(reinterpret_cast<Bytef*>(deflated.data()), &size,
                reinterpret_cast<const Bytef*>(rows.data()), static_cast<uLong>(rows.size()), 9),
      Z_OK);
  deflated.resize(size);
  Chunk(png, "tEXt", std::string("Comment\0ancillary, skipped", 26));
  Chunk(png, "IDAT", deflated);
  Chunk(png, "IEND", "");
  return png;
}

Image Read(const fs::path& dir, const std::string& name, const std::string& bytes) {
  WriteFileAtomically(dir / name, bytes);
  return ReadImage(dir / name);
}

std::string ErrorOf(const fs::path& dir, const std::string& name, const std::string& bytes) {
  WriteFileAtomically(dir / name, bytes);
  try {
    ReadImage(dir / name);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Png, AnIndependentDecoderReadsWhatItWritesPixelForPixel) {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{257, 131}}) {
    const Image img = Noise(w, h, static_cast<unsigned>(w * 7 + h));
    const std::vector<std::uint8_t> png = EncodePng(img);
    const cv::Mat bgr = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(bgr.type(), CV_8UC3);
    ASSERT_EQ(bgr.cols, w);
    ASSERT_EQ(bgr.rows, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        const Color c = img.At(x, y);
        ASSERT_EQ((Color{p[2], p[1], p[0]}), c) << x << "," << y;
      }
    }
  }
}

TEST(Png, ItReadsWhatAnIndependentEncoderWritesInEveryColourTypeOfEightBits) {
  const auto dir = testing::FreshDir("png_read");
  const Image img = Noise(33, 17, 5);
  cv::Mat bgr(img.height, img.width, CV_8UC3);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const Color c = img.At(x, y);
      bgr.at<cv::Vec3b>(y, x) = {c.b, c.g, c.r};
    }
  }
  for (int level : {0, 9}) {  // stored and fully compressed deflate blocks
    std::vector<std::uint8_t> png;
    ASSERT_TRUE(cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, level}));
    EXPECT_EQ(Read(dir, "rgb.png", std::string(png.begin(), png.end())).rgb, img.rgb);
  }
  cv::Mat bgra, grey;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", bgra, png));
  EXPECT_EQ(Read(dir, "rgba.png", std::string(png.begin(), png.end())).rgb, img.rgb);
  ASSERT_TRUE(cv::imencode(".png", grey, png));
  const Image g = Read(dir, "grey.png", std::string(png.begin(), png.end()));
  ASSERT_EQ(g.width, 33);
  EXPECT_EQ(g.At(4, 3), (Color{grey.at<std::uint8_t>(3, 4), grey.at<std::uint8_t>(3, 4),
                               grey.at<std::uint8_t>(3, 4)}));
  fs::remove_all(dir);
}

TEST(Png, PaletteAndGreyWithAlphaImagesAndEveryFilterType) {
  const auto dir = testing::FreshDir("png_hand");
  // 3 x 2 palette image, rows filtered None and Up: indices 0 1 2 / 2 1 0.
  const std::string palette = std::string("\xff\x00\x00\x00\xff\x00\x00\x00\xff", 9);
  const Image p =
      Read(dir, "p.png", HandMade(3, 2, 3, std::string("\0\0\1\2\2\2\0\xfe", 8), palette));
  EXPECT_EQ(p.At(0, 0), (Color{255, 0, 0}));
  EXPECT_EQ(p.At(2, 0), (Color{0, 0, 255}));
  EXPECT_EQ(p.At(0, 1), (Color{0, 0, 255}));
  EXPECT_EQ(p.At(1, 1), (Color{0, 255, 0}));
  EXPECT_EQ(p.At(2, 1), (Color{255, 0, 0}));
  // Grey + alpha, 2 x 5, one row per filter (None, Sub, Up, Average, Paeth): the greys decoded by
  // hand from the filter definitions; alpha bytes are ignored.
  const std::string rows = std::string(
      "\0"
      "\x0a\xff"
      "\x14\xff"  // 10 20
      "\1"
      "\x1e\x00"
      "\x05\x00"  // Sub: 30, 30+5=35
      "\2"
      "\x01\x00"
      "\x02\x00"  // Up: 31, 37
      "\3"
      "\x01\x00"
      "\x01\x00"  // Average: 1+31/2=16, 1+(16+37)/2=27
      "\4"
      "\x02\x00"
      "\x03\x00",  // Paeth: a=0,b=16,c=0 -> b: 18; a=18,b=27,c=16 -> p=29 -> b: 30
      25);
  const Image ga = Read(dir, "ga.png", HandMade(2, 5, 4, rows));
  const int expected[5][2] = {{10, 20}, {30, 35}, {31, 37}, {16, 27}, {18, 30}};
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 2; ++x) {
      const auto v = static_cast<std::uint8_t>(expected[y][x]);
      EXPECT_EQ(ga.At(x, y), (Color{v, v, v})) << x << "," << y;
    }
  }
  fs::remove_all(dir);
}

TEST(Png, DamagedUnsupportedAndHostileFilesAreClearErrors) {
  const auto dir = testing::FreshDir("png_bad");
  const std::string good = HandMade(2, 1, 2, std::string("\0\1\2\3\4\5\6", 7));
  ASSERT_EQ(Read(dir, "good.png", good).At(1, 0), (Color{4, 5, 6}));
  const auto has = [&](const std::string& name, const std::string& bytes, const std::string& what) {
    const std::string error = ErrorOf(dir, name, bytes);
    EXPECT_EQ(error.rfind("cannot read image '" + (dir / name).string() + "': ", 0), 0u) << error;
    EXPECT_NE(error.find(what), std::string::npos) << error;
  };
  has("text.png", "hello, world", "not a PNG file (no PNG signature)");
  has("short.png", good.substr(0, good.size() - 20), "chunk IDAT at byte");
  std::string crc = good;
  crc[crc.find("IDAT") + 6] ^= 0x40;
  has("crc.png", crc, "fails its CRC");
  has("big.png", HandMade(20000, 20000, 2, std::string(10, '\0')),
      "20000x20000 pixels (expected 1 to 16384 a side");
  // 8192 x 8193: within the side limit, over the pixel limit, refused before any allocation.
  has("many.png", HandMade(8192, 8193, 0, std::string(10, '\0')), "8192x8193 pixels");
  // 8192 x 8192 RGBA (256 MiB of rows) claimed by 10 bytes of image data: refused before the rows
  // are allocated.
  has("bomb.png", HandMade(8192, 8192, 6, std::string(10, '\0')),
      "image data too short for its size");
  std::string twice = good;
  twice.insert(8 + 25, good.substr(8, 25));  // the IHDR chunk again
  has("twice.png", twice, "a second IHDR at byte 33");
  has("deep.png", HandMade(2, 1, 2, std::string(13, '\0'), "", 16), "bit depth 16");
  has("laced.png", HandMade(2, 1, 2, std::string(7, '\0'), "", 8, 1), "interlaced");
  has("small.png", HandMade(2, 2, 2, std::string(7, '\0')), "image data of the wrong size");
  has("filter.png", HandMade(2, 1, 2, std::string("\7\0\0\0\0\0\0", 7)), "filter type 7");
  has("index.png", HandMade(2, 1, 3, std::string("\0\0\5", 3), std::string(6, '\0')),
      "palette index 5 outside its PLTE");
  has("noplte.png", HandMade(2, 1, 3, std::string("\0\0\0", 3)), "a palette image without PLTE");
  has("missing.png", "", "not a PNG file");
  fs::remove_all(dir);
  EXPECT_THROW(ReadImage(dir / "none.png"), std::invalid_argument);
}

TEST(Png, AFigureOrAnImageBeyondTheSizeLimitIsRefusedBeforeItIsDrawn) {
  Image wide{kMaxImageSide + 1, 1, std::vector<std::uint8_t>(std::size_t(kMaxImageSide + 1) * 3)};
  EXPECT_THROW(EncodePng(wide), std::invalid_argument);
  Style style;
  style.width_px = 100000;
  style.height_px = 100000;
  BarChart chart;
  chart.metrics.push_back({"reward", "", {{"SAC", 1.0}, {"TD3", 2.0}}});
  try {
    DrawBarChart(chart, style);
    FAIL() << "a 100000 x 100000 figure was drawn";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected at most 16384 a side and 67108864 pixels"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace rlnav::render
