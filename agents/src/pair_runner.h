// Runs the two halves of a twin-critic update at once: task(1) on one persistent worker thread,
// task(0) on the caller. Each task touches only its own critic's data, so the results are
// bit-identical to running task(0) then task(1), whatever the thread count.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace rlnav::agents::internal {

class PairRunner {
 public:
  PairRunner() = default;
  PairRunner(const PairRunner&) = delete;
  PairRunner& operator=(const PairRunner&) = delete;
  ~PairRunner() { SetThreaded(false); }

  /// true: a worker thread runs task(1) alongside the caller's task(0); false: one after the other.
  void SetThreaded(bool threaded);
  bool threaded() const { return worker_.joinable(); }

  /// Runs task(0) and task(1) and returns when both have; rethrows the first exception.
  void Run(const std::function<void(int)>& task);

 private:
  void Loop();

  std::thread worker_;
  std::mutex mutex_;
  std::condition_variable wake_;
  // Work is posted by bumping posted_ (under mutex_, so a sleeping worker cannot miss it) and
  // finished when finished_ catches up. Between tasks the worker spins briefly before it sleeps:
  // an update posts several tasks back to back, and waking a sleeping thread on this VM costs
  // about as much as a whole batch-128 half-update.
  std::atomic<std::uint64_t> posted_{0};
  std::atomic<std::uint64_t> finished_{0};
  bool quit_ = false;                               // guarded by mutex_
  const std::function<void(int)>* task_ = nullptr;  // written before posted_ is bumped
  std::exception_ptr error_;                        // written before finished_ is bumped
};

}  // namespace rlnav::agents::internal
