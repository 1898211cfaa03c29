#include "rlnav/agents/archive.h"

#include <unistd.h>

#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

namespace rlnav::agents {
namespace {

TEST(ArchiveTest, RoundTripKeepsEveryEntryBitExact) {
  ArchiveWriter out;
  out.PutInt("a/int", -1234567890123LL);
  out.PutDouble("a/double", 0.1);
  out.PutDoubles("a/nan", std::vector<double>{std::numeric_limits<double>::quiet_NaN(), -0.0});
  nn::Matrix<float> m(2, 3);
  m << 1, 2, 3, 4, 5, 6.5f;
  out.PutMatrix("m", m);
  out.PutString("s", "hello\nworld");
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "mem");
  EXPECT_EQ(in.GetInt("a/int"), -1234567890123LL);
  EXPECT_EQ(in.GetDouble("a/double"), 0.1);
  std::vector<double> d(2);
  in.GetDoubles("a/nan", d);
  EXPECT_TRUE(std::isnan(d[0]));
  EXPECT_TRUE(std::signbit(d[1]));
  nn::Matrix<float> back;
  in.GetMatrix("m", back);
  EXPECT_EQ(back, m);
  EXPECT_EQ(in.GetString("s"), "hello\nworld");
  nn::Matrix<float> wrong(3, 2);
  EXPECT_THROW(in.GetMatrix("m", wrong), CheckpointError);
  EXPECT_THROW(in.GetInt("missing"), CheckpointError);
}

TEST(ArchiveTest, EveryFlippedByteIsDetected) {
  ArchiveWriter out;
  out.PutDoubles("x", std::vector<double>{1, 2, 3});
  out.PutString("y", "abc");
  const std::string bytes = out.Bytes();
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    std::string bad = bytes;
    bad[k] = static_cast<char>(bad[k] ^ 0x04);
    EXPECT_THROW(ArchiveReader::Parse(bad, "mem"), CheckpointError) << "byte " << k;
  }
  EXPECT_THROW(ArchiveReader::Parse(bytes.substr(0, bytes.size() - 1), "mem"), CheckpointError);
}

TEST(ArchiveTest, SaveIsAtomicAndLoadNamesTheFile) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rlnav_archive_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  ArchiveWriter out;
  out.PutInt("k", 5);
  out.Save(dir / "a.rlckpt");
  EXPECT_EQ(ArchiveReader::Load(dir / "a.rlckpt").GetInt("k"), 5);
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir))
    ++files;
  EXPECT_EQ(files, 1);  // no temporary left behind
  try {
    ArchiveReader::Load(dir / "missing.rlckpt");
    FAIL();
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.rlckpt"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rlnav::agents
