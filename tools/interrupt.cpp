#include "interrupt.h"

#include <signal.h>

#include <string>

namespace rlnav::tools {
namespace {

std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

extern "C" void OnInterrupt(int signal) {
  g_signal.store(signal);
  g_requested.store(true);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_requested.store(false);
  g_signal.store(0);
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  // SA_RESETHAND: the handler runs once, a second Ctrl-C ends the process as usual.
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

int InterruptGuard::signal() const {
  return g_signal.load();
}

std::string InterruptGuard::signal_name() const {
  const int s = signal();
  if (s == SIGINT) return "SIGINT";
  if (s == SIGTERM) return "SIGTERM";
  return "signal " + std::to_string(s);
}

const std::atomic<bool>& InterruptGuard::flag() {
  return g_requested;
}

}  // namespace rlnav::tools
