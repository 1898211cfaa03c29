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
