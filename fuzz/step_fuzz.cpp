// EnvBase::StepAgentsInto of every env kind with arbitrary actions. Byte 0 picks the env
// (navigation, leader_deploy, follower_deploy, triangle_thesis), byte 1 the reset seed; then each
// byte is one action component: below 224 a value in [-2.2, 2.2] (beyond the action space, which is
// clipped), otherwise one of the extremes below. A non-finite action must be refused with
// std::invalid_argument; every accepted step must give a finite observation, reward and reward
// terms; a finished episode is reset (with the next byte as seed) and stepping goes on.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fuzz_support.h"
#include "rlnav/env/gym.h"
#include "rlnav/scenarios/build.h"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kExtremes[32] = {std::numeric_limits<double>::quiet_NaN(),
                                  kInf,
                                  -kInf,
                                  std::numeric_limits<double>::max(),
                                  std::numeric_limits<double>::lowest(),
                                  std::numeric_limits<double>::denorm_min(),
                                  -std::numeric_limits<double>::denorm_min(),
                                  std::numeric_limits<double>::min(),
                                  0.0,
                                  -0.0,
                                  1.0,
                                  -1.0,
                                  1.0 + 1e-15,
                                  -1.0 - 1e-15,
                                  1e300,
                                  -1e300,
                                  1e-300,
                                  0.5,
                                  -0.5,
                                  1e9,
                                  -1e9,
                                  3.0,
                                  -3.0,
                                  std::numeric_limits<double>::signaling_NaN(),
                                  -std::numeric_limits<double>::quiet_NaN(),
                                  0.99999999999999989,
                                  -0.99999999999999989,
                                  100.0,
                                  -100.0,
                                  1e-9,
                                  -1e-9,
                                  2.0};

double Component(std::uint8_t b) {
  if (b < 224) return (static_cast<double>(b) - 111.5) / 50.0;
  return kExtremes[b - 224];
}

void CheckFinite(const Eigen::VectorXd& v, const char* what) {
  if (!v.allFinite()) rlnav::fuzz::ContractViolation(std::string("non-finite ") + what);
}

void CheckInfo(const rlnav::Info& info) {
  CheckFinite(info.terms, "reward term");
  if (std::isnan(info.d_min) || !std::isfinite(info.d_goal) || !std::isfinite(info.time)) {
    rlnav::fuzz::ContractViolation("non-finite d_min, d_goal or time in info");
  }
}

struct Input {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t at = 0;
  bool empty() const { return at >= size; }
  std::uint8_t Next() { return at < size ? data[at++] : 0; }
};

// Every env through its EnvBase interface, one action column per agent: only the columns of
// agents still acting are read, so only their finiteness decides whether the step is refused.
void Drive(rlnav::EnvBase& env, Input& in) {
  std::vector<rlnav::ResetResult> reset;
  std::vector<rlnav::StepResult> step;
  const int agents = env.num_agents();
  const int dim = env.action_space().size();
  std::vector<bool> done(static_cast<std::size_t>(agents), false);
  const auto start = [&] {
    env.ResetAgentsInto(in.Next(), &reset);
    for (const rlnav::ResetResult& r : reset)
      CheckFinite(r.observation, "reset observation");
    std::fill(done.begin(), done.end(), false);
  };
  start();
  Eigen::MatrixXd actions(dim, agents);
  while (!in.empty()) {
    bool finite = true;
    for (int a = 0; a < agents; ++a) {
      for (int i = 0; i < dim; ++i) {
        actions(i, a) = Component(in.Next());
        finite = finite && (done[static_cast<std::size_t>(a)] || std::isfinite(actions(i, a)));
      }
    }
    try {
      env.StepAgentsInto(actions, &step);
    } catch (const std::invalid_argument& e) {
      if (finite)
        rlnav::fuzz::ContractViolation(std::string("a finite action refused: ") + e.what());
      continue;
    }
    if (!finite) rlnav::fuzz::ContractViolation("a non-finite action was accepted");
    if (step.size() != static_cast<std::size_t>(agents)) {
      rlnav::fuzz::ContractViolation("a step result per agent expected");
    }
    bool all_done = true;
    for (std::size_t a = 0; a < step.size(); ++a) {
      CheckFinite(step[a].observation, "observation");
      if (!std::isfinite(step[a].reward)) rlnav::fuzz::ContractViolation("non-finite reward");
      CheckInfo(step[a].info);
      done[a] = step[a].terminated || step[a].truncated;
      all_done = all_done && done[a];
    }
    if (all_done) start();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto make = [](const char* name) {
    return rlnav::Build(rlnav::BuiltinScenario(name)).TakeEnv();
  };
  static const std::unique_ptr<rlnav::EnvBase> envs[4] = {
      make("navigation"), make("leader_deploy"), make("follower_deploy"), make("triangle_thesis")};
  Input in{data, size, 0};
  Drive(*envs[in.Next() % 4], in);
  return 0;
}
