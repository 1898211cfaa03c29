#include "rlnav/io/input_error.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

TEST(InputErrorTest, MessageHasFileLineColumnKeyAndDetail) {
  const InputError e({"world.yaml", 12, 7}, "robots[1].mass", "expected > 0, got -1");
  EXPECT_EQ(std::string(e.what()), "world.yaml:12:7: robots[1].mass: expected > 0, got -1");
  EXPECT_EQ(e.location().file, "world.yaml");
  EXPECT_EQ(e.location().line, 12);
  EXPECT_EQ(e.location().column, 7);
  EXPECT_EQ(e.key(), "robots[1].mass");
  EXPECT_EQ(e.detail(), "expected > 0, got -1");
}

TEST(InputErrorTest, UnknownPartsAreLeftOut) {
  EXPECT_EQ(FormatInputError({"a.csv", 7, 0}, "a_torque", "bad"), "a.csv:7: a_torque: bad");
  EXPECT_EQ(FormatInputError({"a.csv", 0, 3}, "", "bad"), "a.csv: bad");
  EXPECT_EQ(FormatInputError({"a.csv", 2, 0}, "", "bad"), "a.csv:2: bad");
  EXPECT_EQ(FormatInputError({"", 0, 0}, "k", "bad"), "k: bad");
  EXPECT_EQ(FormatInputError({}, "", "bad"), "bad");
}

TEST(InputErrorTest, IsCaughtAsInvalidArgument) {
  // The CLI maps std::invalid_argument to exit code 2.
  EXPECT_THROW(throw InputError({"f", 1, 1}, "k", "d"), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav
