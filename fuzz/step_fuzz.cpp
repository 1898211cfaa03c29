// Env::Step / FormationEnv::Step with arbitrary actions. Byte 0 picks the env (navigation,
// leader_deploy, follower_deploy, triangle_thesis), byte 1 the reset seed; then each byte is one
// action component: below 224 a value in [-2.2, 2.2] (beyond the action space, which is clipped),
// otherwise one of the extremes below. A non-finite action must be refused with
// std::invalid_argument; every accepted step must give a finite observation, reward and reward
// terms; a finished episode is reset (with the next byte as seed) and stepping goes on.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "fuzz_support.h"
#include "rlnav/env/formation_env.h"
#include "rlnav/env/gym.h"
#include "rlnav/scenarios/scenario.h"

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

void DriveSingle(rlnav::Env& env, Input& in) {
  rlnav::ResetResult reset;
  rlnav::StepResult step;
  env.ResetInto(in.Next(), &reset);
  CheckFinite(reset.observation, "reset observation");
  const int dim = env.action_space().size();
  Eigen::VectorXd action(dim);
  while (!in.empty()) {
    bool finite = true;
    for (int i = 0; i < dim; ++i) {
      action[i] = Component(in.Next());
      finite = finite && std::isfinite(action[i]);
    }
    try {
      env.StepInto(action, &step);
    } catch (const std::invalid_argument& e) {
      if (finite)
        rlnav::fuzz::ContractViolation(std::string("a finite action refused: ") + e.what());
      continue;
    }
    if (!finite) rlnav::fuzz::ContractViolation("a non-finite action was accepted");
    CheckFinite(step.observation, "observation");
    if (!std::isfinite(step.reward)) rlnav::fuzz::ContractViolation("non-finite reward");
    CheckInfo(step.info);
    if (step.terminated || step.truncated) {
      env.ResetInto(in.Next(), &reset);
      CheckFinite(reset.observation, "reset observation");
    }
  }
}

void DriveFormation(rlnav::FormationEnv& env, Input& in) {
  rlnav::MultiResetResult reset;
  rlnav::MultiStepResult step;
  env.ResetInto(in.Next(), &reset);
  const int agents = env.num_agents();
  const int dim = env.action_space().size();
  Eigen::MatrixXd actions(dim, agents);
  while (!in.empty()) {
    bool finite = true;
    for (int a = 0; a < agents; ++a) {
      for (int i = 0; i < dim; ++i) {
        actions(i, a) = Component(in.Next());
        // Only the actions of agents still acting are read.
        finite = finite && (env.done(a) || std::isfinite(actions(i, a)));
      }
    }
    try {
      env.StepInto(actions, &step);
    } catch (const std::invalid_argument& e) {
      if (finite)
        rlnav::fuzz::ContractViolation(std::string("a finite action refused: ") + e.what());
      continue;
    }
    if (!finite) rlnav::fuzz::ContractViolation("a non-finite action was accepted");
    for (int a = 0; a < agents; ++a) {
      CheckFinite(step.observations[static_cast<std::size_t>(a)], "observation");
      if (!std::isfinite(step.rewards[static_cast<std::size_t>(a)])) {
        rlnav::fuzz::ContractViolation("non-finite reward");
      }
      CheckInfo(step.infos[static_cast<std::size_t>(a)]);
    }
    if (step.all_done) env.ResetInto(in.Next(), &reset);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::unique_ptr<rlnav::Env> navigation =
      rlnav::MakeEnv(rlnav::BuiltinScenario("navigation"));
  static const std::unique_ptr<rlnav::Env> leader =
      rlnav::MakeEnv(rlnav::BuiltinScenario("leader_deploy"));
  static const std::unique_ptr<rlnav::Env> follower =
      rlnav::MakeEnv(rlnav::BuiltinScenario("follower_deploy"));
  static const std::unique_ptr<rlnav::FormationEnv> formation =
      rlnav::MakeFormationEnv(rlnav::BuiltinScenario("triangle_thesis"));
  Input in{data, size, 0};
  switch (in.Next() % 4) {
    case 0:
      DriveSingle(*navigation, in);
      break;
    case 1:
      DriveSingle(*leader, in);
      break;
    case 2:
      DriveSingle(*follower, in);
      break;
    default:
      DriveFormation(*formation, in);
      break;
  }
  return 0;
}
