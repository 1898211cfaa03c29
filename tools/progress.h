// Progress of long command-line work on stderr: a bar with rate and ETA redrawn in place on a
// terminal (isatty(stderr)), and a plain line every few seconds otherwise (logs, CI, pipes).
#pragma once

#include <chrono>
#include <string>

namespace rlnav::tools {

class ProgressBar {
 public:
  /// `what` starts every line ("run follower_deploy"), `total` units of `unit` ("episodes") are
  /// expected. With `terminal` (by default: stderr is one) the bar is redrawn in place; without,
  /// a line is printed at most every `line_seconds` s.
  ProgressBar(std::string what, long total, std::string unit, double line_seconds = 10.0,
              bool terminal = StderrIsATerminal());
  /// Reports `done` of the total units completed (redraws at most 10 times a second).
  void Update(long done);
  /// Prints the final state (the last Update's count: the total when every unit completed,
  /// fewer after an interrupt) and ends the line.
  void Finish();

  /// Whether stderr is a terminal (isatty), the default of the constructor's `terminal`.
  static bool StderrIsATerminal();

  /// "3.2 s", "4 min 05 s", "1 h 02 min": a duration for humans.
  static std::string FormatDuration(double seconds);

 private:
  using Clock = std::chrono::steady_clock;
  void Print(long done, bool final);

  std::string what_;
  long total_;
  std::string unit_;
  double line_seconds_;
  bool tty_;
  Clock::time_point start_;
  Clock::time_point last_;
  long done_ = 0;
  bool finished_ = false;
};

}  // namespace rlnav::tools
