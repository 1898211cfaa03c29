#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <utility>

namespace rlnav::tools {

ProgressBar::ProgressBar(std::string what, long total, std::string unit, double line_seconds,
                         bool terminal)
    : what_(std::move(what)),
      total_(std::max(total, 1L)),
      unit_(std::move(unit)),
      line_seconds_(line_seconds),
      tty_(terminal),
      start_(Clock::now()),
      last_(start_) {}

bool ProgressBar::StderrIsATerminal() {
  return isatty(STDERR_FILENO) != 0;
}

std::string ProgressBar::FormatDuration(double seconds) {
  char buffer[48];
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  if (seconds < 60.0) {
    std::snprintf(buffer, sizeof buffer, "%.1f s", seconds);
  } else if (seconds < 3600.0) {
    const long s = std::lround(seconds);
    std::snprintf(buffer, sizeof buffer, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60.0);
    std::snprintf(buffer, sizeof buffer, "%ld h %02ld min", m / 60, m % 60);
  }
  return buffer;
}

void ProgressBar::Update(long done) {
  done_ = std::clamp(done, 0L, total_);
  const Clock::time_point now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.1 : line_seconds_)) return;
  last_ = now;
  Print(done_, false);
}

void ProgressBar::Finish() {
  if (finished_) return;
  finished_ = true;
  // What was done: after Ctrl-C at 2,105 of 10,000 the line read 10000/10000.
  Print(done_, true);
}

void ProgressBar::Print(long done, bool final) {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0.0 ? static_cast<double>(total_ - done) / rate : NAN;
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, "%ld/%ld %s  %.2f %s/s  %s %s", done, total_,
                unit_.c_str(), rate, unit_.c_str(), final ? "took" : "ETA",
                FormatDuration(final ? elapsed : eta).c_str());
  if (tty_) {
    constexpr long kWidth = 30;
    const long filled = kWidth * done / total_;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '.');
    std::cerr << "\r" << what_ << " [" << bar << "] " << numbers << "   ";
    if (final) std::cerr << "\n";
    std::cerr << std::flush;
  } else {
    std::cerr << what_ << ": " << numbers << "\n" << std::flush;
  }
}

}  // namespace rlnav::tools
