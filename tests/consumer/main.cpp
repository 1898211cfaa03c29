// Built against the installed package by tests/consumer/run.sh: drives one robot with a constant
// force for one control step and checks the semi-implicit Euler result x = a h^2 n (n + 1) / 2.
#include <cmath>
#include <cstdio>

#include <rlnav/env/world.h>

int main() {
  rlnav::WorldConfig config;
  config.robots.push_back(rlnav::RobotConfig{});
  rlnav::World world(config);
  world.SetAction(0, 1.0, 0.0);
  world.Step();
  const rlnav::RobotState s = world.robot_state(0);
  std::printf("x = %.17g\n", s.x);
  return std::abs(s.x - 0.0055) < 1e-15 ? 0 : 1;
}
