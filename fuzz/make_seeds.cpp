// Writes the generated seeds of fuzz/corpus/ (fuzz/make_corpus.py runs it): checkpoint_fuzz's
// checkpoints of the small trainer (checkpoint_setup.h) after its 2 episodes and at the first step
// of an interrupted run, and policy_fuzz's policies of small SAC, TD3 and DDPG agents (hidden
// layer of 8: a shipped policy is 140 kB, too long to mutate quickly).
//   make_seeds CHECKPOINT_DIR POLICY_DIR
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "checkpoint_setup.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CHECKPOINT_DIR POLICY_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path checkpoints = argv[1];
  const std::filesystem::path policies = argv[2];
  std::filesystem::create_directories(checkpoints);
  std::filesystem::create_directories(policies);
  const auto env = rlnav::fuzz::SmallTrainerEnv();
  {
    rlnav::fuzz::SmallTrainer t(*env);
    t.trainer->Run();
    t.trainer->SaveCheckpoint(checkpoints / "after_2_episodes.rlckpt");
    t.agent->SavePolicy(policies / "sac_trained.policy");
  }
  {
    rlnav::fuzz::SmallTrainer t(*env);
    const std::atomic<bool> stop{true};
    t.trainer->Run(&stop);
    t.trainer->SaveCheckpoint(checkpoints / "interrupted.rlckpt");
  }
  for (const std::string algorithm : {"td3", "ddpg"}) {
    rlnav::agents::AgentConfigs configs;
    configs.td3.hidden = {8, 4};
    configs.ddpg.hidden = {8};
    std::mt19937_64 rng(5);
    const auto agent = rlnav::agents::MakeAgent(algorithm, env->observation_space().size(),
                                                env->action_space().size(), configs, rng);
    agent->SavePolicy(policies / (algorithm + ".policy"));
  }
  return 0;
}
