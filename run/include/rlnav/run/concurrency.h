// Objects that more than one thread may reach: a guard that refuses a second thread inside an
// object that is not thread-safe (an env, a vector env, a shield, a runner), and a policy that
// any number of threads may call. The Python binding holds them for its objects, whose calls let
// go of the GIL while they compute (docs/python.md, "Threads").
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "rlnav/env/gym.h"

namespace rlnav {

/// Refuses a second thread inside an object that one thread is using: each call that touches the
/// object's state holds a Scope for its whole length, and a Scope made while another is held
/// throws std::runtime_error "<what>: called while another thread is using this object; ...".
/// Costs one atomic exchange per call; never blocks.
class ExclusiveUse {
 public:
  class Scope {
   public:
    Scope(ExclusiveUse* use, const char* what);
    ~Scope() { use_->busy_.store(false, std::memory_order_release); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    ExclusiveUse* use_;
  };

 private:
  std::atomic<bool> busy_{false};
};

/// A policy that any number of threads may call at once: the wrapped policy's Act (whose network
/// keeps scratch buffers) runs under a mutex, and every call writes only its own `action`. A call
/// takes 1-2 us for the shipped agents, so threads wait little.
class SharedPolicy final : public Policy {
 public:
  explicit SharedPolicy(std::unique_ptr<Policy> policy) : policy_(std::move(policy)) {}

  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    policy_->Act(input, action);
  }
  void Reset() override {
    const std::lock_guard<std::mutex> lock(mutex_);
    policy_->Reset();
  }
  /// The wrapped policy (its own calls are not guarded).
  const Policy& inner() const { return *policy_; }

 private:
  std::unique_ptr<Policy> policy_;
  std::mutex mutex_;
};

}  // namespace rlnav
