#include "rlnav/io/archive.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/io/binary.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

TEST(ArchiveTest, RoundTripKeepsEveryEntryBitExact) {
  ArchiveWriter out;
  out.PutInt("a/int", -1234567890123LL);
  out.PutDouble("a/double", 0.1);
  out.PutDoubles("a/nan", std::vector<double>{std::numeric_limits<double>::quiet_NaN(), -0.0});
  out.PutFloats("f", std::vector<float>{1.5f, -0.0f, std::numeric_limits<float>::infinity()});
  out.PutString("s", "hello\nworld");
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "mem");
  EXPECT_EQ(in.GetInt("a/int"), -1234567890123LL);
  EXPECT_EQ(in.GetDouble("a/double"), 0.1);
  std::vector<double> d(2);
  in.GetDoubles("a/nan", d);
  EXPECT_TRUE(std::isnan(d[0]));
  EXPECT_TRUE(std::signbit(d[1]));
  EXPECT_EQ(in.DoubleCount("a/nan"), 2u);
  std::vector<float> f(3);
  in.GetFloats("f", f);
  EXPECT_EQ(f[0], 1.5f);
  EXPECT_TRUE(std::signbit(f[1]));
  EXPECT_TRUE(std::isinf(f[2]));
  EXPECT_EQ(in.GetString("s"), "hello\nworld");
  EXPECT_TRUE(in.Has("s"));
  EXPECT_FALSE(in.Has("t"));
  std::vector<float> three(2);
  EXPECT_THROW(in.GetFloats("f", three), ArchiveError);
  EXPECT_THROW(in.GetInt("s"), ArchiveError);  // 11 bytes, not an 8-byte integer
}

TEST(ArchiveTest, MissingEntryNamesTheFileAndTheKey) {
  ArchiveWriter out;
  out.PutInt("k", 1);
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "ckpt.rlckpt");
  try {
    in.GetInt("missing");
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_STREQ(e.what(), "ckpt.rlckpt: entry 'missing': missing");
  }
  try {
    std::vector<double> two(2);
    in.GetDoubles("k", two);
    FAIL();
  } catch (const ArchiveError& e) {
    EXPECT_STREQ(e.what(), "ckpt.rlckpt: entry 'k': expected 2 doubles, found 1");
  }
}

// The layout docs/agents.md gives, byte by byte: entries in key order whatever the Put order.
TEST(ArchiveTest, BytesFollowTheDocumentedLayout) {
  ArchiveWriter out;
  out.PutString("b", "xy");
  out.PutInt("a", 258);
  const std::string bytes = out.Bytes();
  std::string expected("RLNAVCKP", 8);
  expected += std::string("\x01\0\0\0", 4);  // version 1
  expected += std::string("\x02\0\0\0", 4);  // two entries
  expected += std::string("\x01\0\0\0", 4) + "a" + std::string("\x08\0\0\0\0\0\0\0", 8);
  expected += std::string("\x02\x01\0\0\0\0\0\0", 8);  // 258
  expected += std::string("\x01\0\0\0", 4) + "b" + std::string("\x02\0\0\0\0\0\0\0", 8) + "xy";
  ASSERT_EQ(bytes.size(), expected.size() + 4);
  EXPECT_EQ(bytes.substr(0, expected.size()), expected);
  EXPECT_EQ(LoadU32(bytes.data() + expected.size()), Crc32(expected));
}

TEST(ArchiveTest, EveryFlippedByteIsDetected) {
  ArchiveWriter out;
  out.PutDoubles("x", std::vector<double>{1, 2, 3});
  out.PutString("y", "abc");
  const std::string bytes = out.Bytes();
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    std::string bad = bytes;
    bad[k] = static_cast<char>(bad[k] ^ 0x04);
    EXPECT_THROW(ArchiveReader::Parse(bad, "mem"), ArchiveError) << "byte " << k;
  }
  EXPECT_THROW(ArchiveReader::Parse(bytes.substr(0, bytes.size() - 1), "mem"), ArchiveError);
}

TEST(ArchiveTest, SaveIsAtomicAndLoadNamesTheFile) {
  const auto dir = test::CaseDirectory("rlnav_archive_");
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
  } catch (const ArchiveError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.rlckpt"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rlnav
