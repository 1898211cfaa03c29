// Objects more than one thread reaches (run/src/concurrency.cpp): the guard that refuses a second
// thread and the policy any thread may call. A thread-stress test: under the sanitizers (ASan in
// the suite) a data race or a use of a half-updated buffer shows here.
#include "rlnav/run/concurrency.h"

#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/agents/agent.h"
#include "rlnav/run/policies.h"

namespace rlnav {
namespace {

TEST(ExclusiveUseTest, ASecondThreadIsRefusedWhileTheFirstIsInside) {
  ExclusiveUse use;
  std::string message;
  {
    const ExclusiveUse::Scope held(&use, "Env.step");
    std::thread other([&] {
      try {
        const ExclusiveUse::Scope second(&use, "Env.step");
      } catch (const std::runtime_error& e) {
        message = e.what();
      }
    });
    other.join();
  }
  EXPECT_EQ(message.find("Env.step: called while another thread is using this object; it is not "
                         "thread-safe: give each thread its own"),
            0u)
      << message;
  // Free again once the first scope ends, and a refused scope does not free it.
  EXPECT_NO_THROW(ExclusiveUse::Scope(&use, "Env.step"));
  const ExclusiveUse::Scope held(&use, "a");
  EXPECT_THROW(ExclusiveUse::Scope(&use, "b"), std::runtime_error);
  EXPECT_THROW(ExclusiveUse::Scope(&use, "c"), std::runtime_error);
}

TEST(ExclusiveUseTest, TwoThreadsSteppingOneGuardedEnvNeverStepItAtOnce) {
  std::unique_ptr<EnvBase> env = Build(BuiltinScenario("navigation")).TakeEnv();
  Env& single = dynamic_cast<Env&>(*env);
  single.Reset(1);
  ExclusiveUse use;
  std::atomic<int> inside{0}, overlaps{0}, steps{0}, refused{0};
  const auto drive = [&] {
    for (int i = 0; i < 4000; ++i) {
      try {
        const ExclusiveUse::Scope scope(&use, "step");
        if (inside.fetch_add(1) != 0) overlaps.fetch_add(1);
        const StepResult r = single.Step(Eigen::Vector2d(0.4, 0.2));
        if (r.terminated || r.truncated) single.Reset();
        steps.fetch_add(1);
        inside.fetch_sub(1);
      } catch (const std::runtime_error&) {
        refused.fetch_add(1);
      }
    }
  };
  std::thread a(drive), b(drive);
  a.join();
  b.join();
  EXPECT_EQ(overlaps.load(), 0);
  EXPECT_EQ(steps.load() + refused.load(), 8000);
  EXPECT_GT(steps.load(), 0);
}

TEST(SharedPolicyTest, TwoThreadsGetTheirOwnActions) {
  NamedPolicy named = MakeNamedPolicy("navigation_sac.policy", 6);
  SharedPolicy shared(std::move(named.policy));
  const Eigen::VectorXd obs[2] = {
      (Eigen::VectorXd(6) << 0.5, -0.3, 0.1, 0.0, 1.0, 0.0).finished(),
      (Eigen::VectorXd(6) << -1.2, 0.8, 0.4, -0.5, 0.0, -1.0).finished()};
  Eigen::VectorXd expected[2] = {Eigen::VectorXd(2), Eigen::VectorXd(2)};
  for (int k = 0; k < 2; ++k)
    shared.Act(PolicyInput{obs[k], nullptr}, expected[k]);
  ASSERT_NE(expected[0], expected[1]);
  std::atomic<int> wrong{0};
  const auto call = [&](int k) {
    Eigen::VectorXd action(2);
    for (int i = 0; i < 20000; ++i) {
      shared.Act(PolicyInput{obs[k], nullptr}, action);
      if (action != expected[k]) wrong.fetch_add(1);
    }
  };
  std::thread a(call, 0), b(call, 1);
  a.join();
  b.join();
  EXPECT_EQ(wrong.load(), 0);
}

}  // namespace
}  // namespace rlnav
