// The C++ side of the binding-overhead benchmark: a reset/step-sized call with no physics in it, so
// that what is timed from Python is the binding's own cost (argument conversion, the array and
// tuple built for the result, the info dict). Shaped like rlnav's navigation env: a 2-element
// action in, a 6-element observation, a reward, two flags and six named reward terms out.
#pragma once

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rlnav::bench {

inline constexpr int kObservationSize = 6;
inline constexpr int kNumTerms = 6;
inline const std::array<std::string, kNumTerms> kTermNames = {"r_s", "r_c", "r_p",
                                                              "r_d", "r_v", "r_w"};

/// A toy "env" whose step is a few arithmetic operations on its state.
class StepShape {
 public:
  /// Checks the action (2 finite values, as the envs do) and advances the toy state.
  void Step(const double* action, long size) {
    if (size != 2)
      throw std::invalid_argument("action: expected 2 values, got " + std::to_string(size));
    if (!std::isfinite(action[0]) || !std::isfinite(action[1]))
      throw std::invalid_argument("action: expected finite values");
    for (int i = 0; i < kObservationSize; ++i)
      observation[i] = 0.5 * observation[i] + action[i % 2];
    for (int j = 0; j < kNumTerms; ++j)
      terms[j] = observation[j] * 0.1;
    reward = terms[0] + terms[1];
    ++step;
    terminated = step % 300 == 0;
  }

  std::array<double, kObservationSize> observation{};
  std::array<double, kNumTerms> terms{};
  double reward = 0.0;
  double d_min = 0.25;
  long step = 0;
  bool terminated = false;
  bool truncated = false;
};

}  // namespace rlnav::bench
