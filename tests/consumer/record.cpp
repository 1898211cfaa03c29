// Built against the installed package by tests/consumer/run.sh: runs one `navigation` episode
// through rlnav::eval's episode runner (the env's EnvSpec and EnvBase interface only) and checks
// that the record has one row per step plus the reset and starts where it was told.
#include <array>
#include <cstdio>

#include <rlnav/env/navigation_env.h>
#include <rlnav/eval/episode_runner.h>

namespace {

// Full force straight ahead: from (1, 0) facing the origin the robot reaches the goal or
// overshoots it and leaves the 5 x 5 m workspace on the far side.
class Straight final : public rlnav::Policy {
 public:
  void Act(const rlnav::PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override {
    action << 1.0, 0.0;
  }
};

}  // namespace

int main() {
  rlnav::NavigationEnv env;
  Straight policy;
  rlnav::EpisodeRecorder recorder;
  const std::array<rlnav::Pose2, 1> start{rlnav::Pose2{1.0, 0.0, 3.141592653589793}};
  const rlnav::EpisodeRecord record = rlnav::RunEpisode(env, policy, 1, start, recorder);
  std::printf("%s: %d rows, reason %s\n", record.env.c_str(), record.num_steps(),
              std::string(rlnav::ToString(record.reason)).c_str());
  const bool ok = record.env == env.spec().name && record.num_steps() >= 2 &&
                  record.robots.size() == 1 && record.robots[0].samples[0].x == 1.0 &&
                  (record.reason == rlnav::TerminationReason::kSuccess ||
                   record.reason == rlnav::TerminationReason::kBoundary);
  return ok ? 0 : 1;
}
