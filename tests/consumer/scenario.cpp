// Built against the installed package by tests/consumer/run.sh: loads the built-in scenario named
// on the command line and builds its env, which reads the models it names (follower_train: the
// LSTM encoder and the leader's policy). Installed beside rlnav (PREFIX/bin), it finds both from
// where it runs, with $RLNAV_SCENARIO_DIR and $RLNAV_MODEL_DIR unset; it prints where they were.
#include <cstdio>
#include <exception>
#include <string>

#include <rlnav/scenarios/build.h>

int main(int argc, char** argv) {
  const char* name = argc > 1 ? argv[1] : "navigation";
  try {
    const rlnav::BuiltScenario built = rlnav::Build(rlnav::BuiltinScenario(name));
    std::printf("%s: env %s, scenario %s, models %s\n", name,
                std::string(built.env->name()).c_str(), rlnav::ScenarioPath(name).c_str(),
                rlnav::ModelDirectory().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scenario: %s\n", e.what());
    return 1;
  }
  return 0;
}
