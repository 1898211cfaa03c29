#include "progress.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace rlnav::tools {
namespace {

TEST(ProgressBar, FormatDurationIsForHumans) {
  EXPECT_EQ(ProgressBar::FormatDuration(3.24), "3.2 s");
  EXPECT_EQ(ProgressBar::FormatDuration(245.0), "4 min 05 s");
  EXPECT_EQ(ProgressBar::FormatDuration(3720.0), "1 h 02 min");
}

// Without a terminal (logs, CI, pipes) the bar prints plain lines: the final one with the total.
TEST(ProgressBar, WithoutATerminalPrintsPlainLinesEndingInTheTotal) {
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("run test", 4, "episodes", 1000.0, /*terminal=*/false);
    bar.Update(1);
    bar.Update(2);
    bar.Update(4);
    bar.Finish();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("run test"), std::string::npos) << err;
  EXPECT_NE(err.find("4/4 episodes"), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;  // no in-place redraw
  EXPECT_EQ(err.back(), '\n');
  EXPECT_EQ(err.find("1/4"), std::string::npos) << err;  // within the line interval: no line
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("every", 2, "steps", 0.0, /*terminal=*/false);
    bar.Update(1);
    bar.Update(2);
    bar.Finish();
  }
  const std::string every = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(every.rfind("every: 1/2 steps", 0), 0u) << every;
  EXPECT_NE(every.find("\nevery: 2/2 steps"), std::string::npos) << every;
}

// On a terminal the bar is redrawn in place on one line, which ends with the total.
TEST(ProgressBar, OnATerminalRedrawsOneLineInPlace) {
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("run test", 4, "episodes", 1000.0, /*terminal=*/true);
    bar.Update(2);
    bar.Update(4);
    bar.Finish();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.rfind("\rrun test [", 0), 0u) << err;
  EXPECT_NE(err.find("[##############################] 4/4 episodes"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << err;  // one line, ended once, at the end
}

// Interrupted: the final line says how many completed, not the total (issue 28: after Ctrl-C at
// 2,105 of 10,000 episodes it read 10000/10000).
TEST(ProgressBar, AnInterruptedRunEndsAtWhatWasDone) {
  ::testing::internal::CaptureStderr();
  {
    ProgressBar bar("eval x", 10000, "episodes", 1000.0, /*terminal=*/false);
    bar.Update(2105);
    bar.Finish();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("2105/10000 episodes"), std::string::npos) << err;
  EXPECT_EQ(err.find("10000/10000"), std::string::npos) << err;
}

}  // namespace
}  // namespace rlnav::tools
