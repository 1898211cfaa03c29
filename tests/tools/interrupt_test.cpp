#include "interrupt.h"

#include <signal.h>

#include <gtest/gtest.h>

namespace rlnav::tools {
namespace {

TEST(InterruptGuard, ASignalOnlySetsTheFlagWhileAGuardLives) {
  {
    InterruptGuard guard;
    EXPECT_FALSE(guard.requested());
    EXPECT_EQ(guard.signal(), 0);
    ASSERT_EQ(::raise(SIGTERM), 0);  // would end the process without the guard
    EXPECT_TRUE(guard.requested());
    EXPECT_TRUE(InterruptGuard::flag().load());
    EXPECT_EQ(guard.signal(), SIGTERM);
    EXPECT_EQ(guard.signal_name(), "SIGTERM");
  }
  // The previous handler is back.
  struct sigaction current {};
  ASSERT_EQ(::sigaction(SIGINT, nullptr, &current), 0);
  EXPECT_EQ(current.sa_handler, SIG_DFL);
  InterruptGuard next;
  EXPECT_FALSE(next.requested());  // a new guard starts clear
  ASSERT_EQ(::raise(SIGINT), 0);
  EXPECT_EQ(next.signal_name(), "SIGINT");
}

TEST(Interrupted, CarriesTheSignal) {
  const Interrupted e(SIGINT, "stopped");
  EXPECT_EQ(e.signal(), SIGINT);
  EXPECT_STREQ(e.what(), "stopped");
}

}  // namespace
}  // namespace rlnav::tools
