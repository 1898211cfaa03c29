// `rlnav bench SCENARIO [--steps N]`: env steps per second of a scenario under random actions.
#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "progress.h"
#include "rlnav/scenarios/build.h"

namespace rlnav::tools {
namespace {

struct BenchOptions {
  std::string scenario;
  long steps = 10000;
  std::uint64_t seed = 1;
};

// Progress is reported every this many steps (a clock read per step would be timed too).
constexpr long kProgressEvery = 1024;

// Steps `env` `steps` times with uniform random actions in [-1, 1] for every agent, resetting
// when the episode ends (every agent done); returns the episodes started. Reports to `progress`
// if it is given.
long RunEpisodes(EnvBase& env, long steps, std::mt19937_64& rng, ProgressBar* progress = nullptr) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<ResetResult> reset;
  std::vector<StepResult> step;
  env.ResetAgentsInto(rng(), &reset);
  long episodes = 1;
  Eigen::MatrixXd actions(env.action_space().size(), env.num_agents());
  for (long i = 0; i < steps; ++i) {
    for (Eigen::Index j = 0; j < actions.size(); ++j)
      actions.data()[j] = uniform(rng);
    env.StepAgentsInto(actions, &step);
    bool all_done = true;
    for (const StepResult& agent : step)
      all_done = all_done && (agent.terminated || agent.truncated);
    if (all_done) {
      env.ResetAgentsInto(std::nullopt, &reset);
      ++episodes;
    }
    if (progress != nullptr && (i + 1) % kProgressEvery == 0) progress->Update(i + 1);
  }
  return episodes;
}

void RunBench(const BenchOptions& o) {
  // 10^9 steps are hours even for the fastest env; more is a typo, not a benchmark.
  constexpr long kMaxSteps = 1'000'000'000;
  if (o.steps < 1 || o.steps > kMaxSteps) {
    throw UsageError("--steps: expected 1 to " + std::to_string(kMaxSteps) + ", got " +
                     std::to_string(o.steps));
  }
  const Scenario s = LoadScenarioByName(o.scenario);
  std::mt19937_64 rng(o.seed);
  std::unique_ptr<EnvBase> env = Build(s).TakeEnv();
  RunEpisodes(*env, 100, rng);  // a short warm-up so that first-episode allocations are not timed
  ProgressBar progress("bench " + s.name, o.steps, "steps");
  const auto start = std::chrono::steady_clock::now();
  const long episodes = RunEpisodes(*env, o.steps, rng, &progress);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.Update(o.steps);  // every step ran (the loop reports every kProgressEvery)
  progress.Finish();
  std::cout << "scenario: " << s.name << " (" << ToString(s.kind()) << ", "
            << s.world().obstacles.size() << " obstacles)\n";
  std::cout << "steps: " << o.steps << " in " << episodes << " episodes, " << seconds << " s\n";
  std::cout << "steps/s: " << static_cast<long>(static_cast<double>(o.steps) / seconds) << "\n";
}

}  // namespace

void RegisterBench(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Env steps per second of a scenario (a .yaml path or a built-in name) under uniform random "
      "actions, single thread, resetting whenever an episode ends");
  auto options = std::make_shared<BenchOptions>();
  cmd->add_option("SCENARIO", options->scenario, "Scenario file or built-in name")->required();
  cmd->add_option("--steps", options->steps, "Control steps to time (default 10000)");
  cmd->add_option("--seed", options->seed, "Seed of the actions and resets (default 1)");
  cmd->callback([options] { RunBench(*options); });
}

}  // namespace rlnav::tools
