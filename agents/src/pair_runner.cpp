#include "pair_runner.h"

#include <chrono>

namespace rlnav::agents::internal {
namespace {

// How long the worker keeps spinning for the next task before it sleeps on the condition
// variable: longer than the gap between the tasks of one update and between the updates of a
// training step (an env step, ~10 us), far shorter than anything a user would notice.
constexpr std::chrono::microseconds kSpin{2000};

// One poll of a spin loop: a pause, and every 64th poll a yield, so that on a machine with more
// runnable threads than cores the spinner hands its core to the thread it is waiting for.
inline void Relax(int& polls) {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
  if (++polls % 64 == 0) std::this_thread::yield();
}

}  // namespace

void PairRunner::SetThreaded(bool threaded) {
  if (threaded == worker_.joinable()) return;
  if (threaded) {
    quit_ = false;
    worker_ = std::thread([this] { Loop(); });
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_one();
  worker_.join();
}

void PairRunner::Run(const std::function<void(int)>& task) {
  if (!worker_.joinable()) {
    task(0);
    task(1);
    return;
  }
  std::uint64_t ticket = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    error_ = nullptr;
    ticket = posted_.load(std::memory_order_relaxed) + 1;
    posted_.store(ticket, std::memory_order_release);
  }
  wake_.notify_one();
  std::exception_ptr mine;
  try {
    task(0);
  } catch (...) {
    mine = std::current_exception();
  }
  int polls = 0;
  while (finished_.load(std::memory_order_acquire) != ticket)
    Relax(polls);
  task_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

void PairRunner::Loop() {
  std::uint64_t seen = 0;
  while (true) {
    // Spin for the next task, then sleep until one is posted or the runner stops.
    const auto until = std::chrono::steady_clock::now() + kSpin;
    int polls = 0;
    while (posted_.load(std::memory_order_acquire) == seen) {
      Relax(polls);
      if (polls % 256 == 0 && std::chrono::steady_clock::now() > until) break;
    }
    if (posted_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || posted_.load(std::memory_order_acquire) != seen; });
      if (quit_) return;
    }
    seen = posted_.load(std::memory_order_acquire);
    std::exception_ptr error;
    try {
      (*task_)(1);
    } catch (...) {
      error = std::current_exception();
    }
    error_ = error;
    finished_.store(seen, std::memory_order_release);
  }
}

}  // namespace rlnav::agents::internal
