#include "rlnav/io/text.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

enum class Fruit { kApple, kPear, kPlum };

constexpr EnumNames<Fruit, 3> kFruitNames{{{
    {Fruit::kApple, "apple"},
    {Fruit::kPear, "pear"},
    {Fruit::kPlum, "plum"},
}}};

TEST(Text, QuoteShowsTheValueInSingleQuotes) {
  EXPECT_EQ(Quote("a b"), "'a b'");
  EXPECT_EQ(Quote(""), "''");
  EXPECT_EQ(Quote("it's"), "'it's'");  // as found: no escaping
}

// Issue 29: `eval --seeds` given a binary file echoed 4 KB of raw bytes to the terminal.
TEST(Text, QuoteExcerptShowsAShortPrintableExcerptOfWhatAFileHolds) {
  EXPECT_EQ(QuoteExcerpt("1.5"), "'1.5'");
  EXPECT_EQ(QuoteExcerpt(std::string("a\0b\x1b[2J\x7f", 8)), "'a\\x00b\\x1b[2J\\x7f'");
  EXPECT_EQ(QuoteExcerpt("\t\r\n"), "'\\t\\r\\n'");
  // Valid UTF-8 is kept, C1 controls and invalid bytes are escaped byte by byte.
  EXPECT_EQ(QuoteExcerpt("caf\xc3\xa9 20\xc2\xb0"), "'caf\xc3\xa9 20\xc2\xb0'");
  EXPECT_EQ(QuoteExcerpt("\xc2\x9b"
                         "6n"),
            "'\\xc2\\x9b6n'");
  EXPECT_EQ(QuoteExcerpt("\xff\xfe"
                         "a\xc3"),
            "'\\xff\\xfea\\xc3'");
  EXPECT_EQ(
      QuoteExcerpt("\xc0\xaf\xed\xa0\x80\xf4\x90\x80\x80"),  // overlong, surrogate, > U+10FFFF
      "'\\xc0\\xaf\\xed\\xa0\\x80\\xf4\\x90\\x80\\x80'");
  // At most kMaxExcerptBytes bytes of the text, cut between characters, then its length.
  const std::string binary(4096, '\x01');
  // (Built by appending: GCC 12 warns falsely about "'" + std::string(...) here.)
  std::string escaped = "'";
  for (std::size_t i = 0; i < kMaxExcerptBytes; ++i)
    escaped += "\\x01";
  escaped += "'... (4096 bytes)";
  EXPECT_EQ(QuoteExcerpt(binary), escaped);
  // Built by appending: GCC 12 at -O3 warns falsely (-Warray-bounds) on string(n, c) + "literal".
  std::string long_text(kMaxExcerptBytes - 1, 'a');
  long_text += "\xc3\xa9zz";
  std::string cut = "'";
  cut.append(kMaxExcerptBytes - 1, 'a');
  cut += "'... (" + std::to_string(kMaxExcerptBytes + 3) + " bytes)";
  EXPECT_EQ(QuoteExcerpt(long_text), cut);
  std::string whole = "'";
  whole.append(kMaxExcerptBytes, 'b');
  whole += "'";
  EXPECT_EQ(QuoteExcerpt(std::string(kMaxExcerptBytes, 'b')), whole);
  // Quote escapes alike but shows the whole text (a path or a name).
  std::string path = "'";
  path.append(100, 'p');
  path += "\\n'";
  std::string text(100, 'p');
  text += '\n';
  EXPECT_EQ(Quote(text), path);
}

TEST(Text, FindInvalidUtf8GivesTheOffsetOfTheFirstBadByte) {
  EXPECT_EQ(FindInvalidUtf8(""), std::string_view::npos);
  EXPECT_EQ(FindInvalidUtf8("plain caf\xc3\xa9 \xf0\x9f\x99\x82"), std::string_view::npos);
  EXPECT_EQ(FindInvalidUtf8("bad\xff\xfename"), 3u);
  EXPECT_EQ(FindInvalidUtf8("x\xc3"), 1u);             // truncated
  EXPECT_EQ(FindInvalidUtf8("ab\xe0\x80\x80"), 2u);    // overlong
  EXPECT_EQ(FindInvalidUtf8("\xed\xa0\x80"), 0u);      // a UTF-16 surrogate
  EXPECT_EQ(FindInvalidUtf8("\xf4\x90\x80\x80"), 0u);  // past U+10FFFF
}

TEST(Text, TrimDropsSpacesAndTabsAtTheEndsOnly) {
  EXPECT_EQ(Trim(" \t a b\t "), "a b");
  EXPECT_EQ(Trim("x"), "x");
  EXPECT_EQ(Trim(" \t "), "");
  EXPECT_EQ(Trim("\na\n"), "\na\n");  // only spaces and tabs
}

TEST(Text, ExpectedGotAndFailExpectedSpellTheRejectedValue) {
  EXPECT_EQ(ExpectedGot("robots[1].mass", "a finite value > 0", "-1"),
            "robots[1].mass: expected a finite value > 0, got -1");
  try {
    FailExpected("Config.rate", "in (0, 1]", 0.1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    // The shortest text that reads back as the same double.
    EXPECT_STREQ(e.what(), "Config.rate: expected in (0, 1], got 0.1");
  }
}

TEST(Text, FormatShortestDoubleReadsBackAsTheSameDouble) {
  EXPECT_EQ(FormatShortestDouble(0.1), "0.1");
  EXPECT_EQ(FormatShortestDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatShortestDouble(-2.5), "-2.5");
  EXPECT_EQ(FormatShortestDouble(1e6), "1e+06");
  EXPECT_EQ(FormatShortestDouble(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatShortestDouble(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatShortestDouble(std::nan("")), "nan");
  for (double v : {1.0 / 3.0, 6.02214076e23, 5e-324, -0.0, 123456789.125}) {
    EXPECT_EQ(std::strtod(FormatShortestDouble(v).c_str(), nullptr), v) << FormatShortestDouble(v);
  }
}

TEST(Text, EnumNamesMapBothWaysAndListTheChoices) {
  static_assert(kFruitNames.Name(Fruit::kPear) == "pear");
  static_assert(kFruitNames.Find("plum") == Fruit::kPlum);
  EXPECT_EQ(kFruitNames.Find("kiwi"), std::nullopt);
  EXPECT_EQ(kFruitNames.Name(static_cast<Fruit>(7)), "");
  EXPECT_EQ(kFruitNames.Join(", ", " or "), "apple, pear or plum");
  EXPECT_EQ(kFruitNames.Join(", "), "apple, pear, plum");
}

}  // namespace
}  // namespace rlnav
