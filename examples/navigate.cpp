// The README's example: a navigation env driven by your own controller.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <rlnav/env/navigation_env.h>

int main() {
  rlnav::NavigationEnv env;  // the thesis's 5 x 5 m benchmark (Section 4.3)
  rlnav::ResetResult reset = env.Reset(/*seed=*/42);
  Eigen::VectorXd obs = reset.observation;  // [X, Y, v, w, cos th, sin th] (Eq. 3.5)
  double total = 0.0;
  for (;;) {
    // A proportional controller: turn towards the origin, push while roughly facing it.
    const double x = obs[0], y = obs[1], v = obs[2], w = obs[3];
    const double heading = std::atan2(obs[5], obs[4]);
    const double bearing = std::remainder(std::atan2(-y, -x) - heading, 2.0 * std::numbers::pi);
    const double distance = std::hypot(x, y);
    Eigen::Vector2d action(1.5 * distance * std::cos(bearing) - 2.0 * v, 4.0 * bearing - 1.0 * w);
    const rlnav::StepResult step = env.Step(action);  // clipped to [-1, 1]
    total += step.reward;
    obs = step.observation;
    if (step.terminated || step.truncated) {
      std::printf("%s after %.1f s, reward %.2f (last step: r_s %.0f, r_p %.4f), d = %.3f m\n",
                  std::string(rlnav::ToString(step.info.reason)).c_str(), step.info.time, total,
                  step.info.term("r_s"), step.info.term("r_p"), step.info.d_goal);
      return step.info.reason == rlnav::TerminationReason::kSuccess ? 0 : 1;
    }
  }
}
