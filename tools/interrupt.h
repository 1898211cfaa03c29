// Ctrl-C for long commands: while an InterruptGuard lives, SIGINT and SIGTERM only set a flag
// that the command polls between episodes (or env steps), so that it can finish what it is
// writing, write the results of what completed and then end with Interrupted (exit 128 + signal,
// 130 for SIGINT). A second signal ends the process at once, as without the guard.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace rlnav::tools {

/// Thrown by a command that stopped early on a signal after writing what completed; main() prints
/// the message and exits with 128 + signal().
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Catches SIGINT and SIGTERM for its lifetime (one guard at a time); the previous handlers are
/// restored on destruction.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// True once a signal arrived.
  bool requested() const { return flag().load(); }
  /// The signal that arrived (SIGINT, SIGTERM), 0 if none.
  int signal() const;
  /// "SIGINT" or "SIGTERM".
  std::string signal_name() const;
  /// The flag the handler sets, for code that polls an std::atomic<bool> (agents::Trainer::Run).
  static const std::atomic<bool>& flag();
};

}  // namespace rlnav::tools
