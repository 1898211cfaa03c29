#include "rlnav/io/binary.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

TEST(BinaryTest, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(Crc32(""), 0u);
  // Incremental use gives the same result.
  EXPECT_EQ(Crc32("56789", Crc32("1234")), 0xCBF43926u);
}

TEST(BinaryTest, WriterIsLittleEndianWithIeeeBitPatterns) {
  BinaryWriter out;
  out.U32(0x01020304u);
  out.U64(0x0A0B0C0D0E0F1011ull);
  out.F32(1.0f);  // 0x3F800000
  out.F64(-2.0);  // 0xC000000000000000
  out.Bytes("ab");
  const std::string expected =
      std::string("\x04\x03\x02\x01", 4) + std::string("\x11\x10\x0F\x0E\x0D\x0C\x0B\x0A", 8) +
      std::string("\x00\x00\x80\x3F", 4) + std::string("\0\0\0\0\0\0\x00\xC0", 8) + "ab";
  EXPECT_EQ(out.bytes(), expected);
  EXPECT_EQ(out.size(), 26u);
}

TEST(BinaryTest, ReaderReadsBackWhatTheWriterWrote) {
  BinaryWriter out;
  out.U32(7);
  out.U64(std::numeric_limits<std::uint64_t>::max());
  out.F32(-0.0f);
  out.F64(std::numeric_limits<double>::quiet_NaN());
  out.F64(0.1);
  out.Bytes("xyz");
  BinaryReader in(out.bytes());
  EXPECT_EQ(in.U32(), 7u);
  EXPECT_EQ(in.U64(), std::numeric_limits<std::uint64_t>::max());
  const float z = in.F32();
  EXPECT_EQ(z, 0.0f);
  EXPECT_TRUE(std::signbit(z));
  EXPECT_TRUE(std::isnan(in.F64()));
  EXPECT_EQ(in.F64(), 0.1);
  EXPECT_EQ(in.remaining(), 3u);
  EXPECT_EQ(in.Bytes(3), "xyz");
  EXPECT_EQ(in.position(), out.size());
  EXPECT_THROW(in.U32(), std::out_of_range);
}

TEST(BinaryTest, PatchU64OverwritesInPlaceAndRejectsARangePastTheEnd) {
  BinaryWriter out;
  out.U32(1);
  out.U64(0);
  out.PatchU64(4, 258);
  EXPECT_EQ(LoadU64(out.bytes().data() + 4), 258u);
  EXPECT_EQ(LoadU32(out.bytes().data()), 1u);
  EXPECT_THROW(out.PatchU64(5, 1), std::out_of_range);
}

TEST(BinaryTest, TrailerCheckFindsEveryFlippedBit) {
  BinaryWriter out;
  out.Bytes("payload");
  out.AppendCrc32();
  std::uint32_t stored = 0;
  std::uint32_t computed = 0;
  EXPECT_TRUE(Crc32TrailerMatches(out.bytes(), &stored, &computed));
  EXPECT_EQ(stored, Crc32("payload"));
  EXPECT_EQ(computed, stored);
  for (std::size_t k = 0; k < out.size() * 8; ++k) {
    std::string bad = out.bytes();
    bad[k / 8] = static_cast<char>(bad[k / 8] ^ (1 << (k % 8)));
    EXPECT_FALSE(Crc32TrailerMatches(bad)) << "bit " << k;
  }
  EXPECT_FALSE(Crc32TrailerMatches("abc"));
}

}  // namespace
}  // namespace rlnav
