#include "rlnav/render/image.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "pixels.h"

namespace rlnav::render {
namespace {

Image Gradient(int w, int h) {
  Image img{w, h, std::vector<std::uint8_t>(std::size_t(w * h * 3))};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t((y * w + x) * 3);
      img.rgb[i] = std::uint8_t(x);
      img.rgb[i + 1] = std::uint8_t(y);
      img.rgb[i + 2] = std::uint8_t(x ^ y);
    }
  }
  return img;
}

TEST(Image, AtReadsRowMajorRgbAndChecksBounds) {
  const Image img = Gradient(7, 5);
  EXPECT_EQ(img.At(3, 4), (Color{3, 4, 3 ^ 4}));
  EXPECT_THROW(img.At(7, 0), std::out_of_range);
  EXPECT_THROW(img.At(0, -1), std::out_of_range);
}

TEST(Image, PngRoundTripsAndIsWrittenAtomically) {
  const auto dir = testing::FreshDir("image");
  const Image img = Gradient(40, 30);
  WritePng(img, dir / "g.png");
  const Image back = ReadImage(dir / "g.png");
  EXPECT_EQ(back.width, 40);
  EXPECT_EQ(back.height, 30);
  EXPECT_EQ(back.rgb, img.rgb);
  // Only the target is left in the directory: the temporary was renamed.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "g.png");
  }
  EXPECT_EQ(files, 1);
  EXPECT_EQ(EncodePng(img), EncodePng(img));
}

TEST(Image, BadInputIsRejectedWithAReason) {
  EXPECT_THROW(EncodePng(Image{}), std::invalid_argument);
  Image wrong = Gradient(4, 4);
  wrong.rgb.pop_back();
  EXPECT_THROW(EncodePng(wrong), std::invalid_argument);
  try {
    WritePng(Gradient(4, 4), "/nonexistent_dir_rlnav/x.png");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nonexistent_dir_rlnav"), std::string::npos);
  }
  EXPECT_THROW(ReadImage("/nonexistent_dir_rlnav/x.png"), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::render
