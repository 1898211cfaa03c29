#include "rlnav/render/image.h"

#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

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

// Issue 14 items 1 and 3: PNGs go through io's atomic writer: a failed write names its reason
// (here the file size limit, as a full disk would) and keeps the old file; a link's target is
// replaced; a device is refused.
TEST(Image, AFailedWriteNamesTheReasonAndKeepsTheOldImage) {
  const auto dir = testing::FreshDir("image_full");
  WritePng(Gradient(8, 8), dir / "g.png");
  const Image old_image = ReadImage(dir / "g.png");
  struct rlimit old_limit {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  void (*old_handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limit = old_limit;
  limit.rlim_cur = 1024;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string error;
  try {
    WritePng(Gradient(400, 300), dir / "g.png");  // ~20 KB
  } catch (const std::system_error& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(error, "cannot write " + (dir / "g.png").string() + ": File too large");
  EXPECT_EQ(ReadImage(dir / "g.png").rgb, old_image.rgb);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir))
    ++files;
  EXPECT_EQ(files, 1);

  std::filesystem::create_symlink("g.png", dir / "link.png");
  WritePng(Gradient(40, 30), dir / "link.png");
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(dir / "link.png")));
  EXPECT_EQ(ReadImage(dir / "g.png").width, 40);
  EXPECT_THROW(WritePng(Gradient(4, 4), "/dev/null"), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::render
