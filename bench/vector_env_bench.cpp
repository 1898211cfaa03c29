// Gym-env throughput (issue "Gym environments": navigation >= 120k steps/s single-threaded;
// VectorEnv >= 1.8x from 1 to 2 threads). items_per_second = env steps per second of wall time.
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "rlnav/env/navigation_env.h"
#include "rlnav/env/vector_env.h"

namespace {

using namespace rlnav;

constexpr int kActionTable = 1024;  // random actions, cycled, drawn once outside the timing

Eigen::MatrixXd ActionTable(int rows) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(rows, kActionTable);
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      a(i, j) = u(rng);
  }
  return a;
}

// The bare env: Step with random actions, Reset when an episode ends (counted as part of the
// loop, as a training loop would see it).
void BM_NavigationStep(benchmark::State& state) {
  NavigationEnv env;
  const Eigen::MatrixXd actions = ActionTable(2);
  ResetResult reset;
  StepResult step;
  env.ResetInto(1, &reset);
  long k = 0;
  for (auto _ : state) {
    env.StepInto(actions.col(k++ % kActionTable), &step);
    if (step.terminated || step.truncated) env.ResetInto(std::nullopt, &reset);
    benchmark::DoNotOptimize(step.reward);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NavigationStep)->Name("navigation/step")->UseRealTime();

// N navigation envs in a VectorEnv; args: N, threads, spin rounds.
void BM_VectorEnvStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  VectorEnv v(NavigationEnv(), {.num_envs = n,
                                .num_threads = static_cast<int>(state.range(1)),
                                .spin_rounds = static_cast<int>(state.range(2))});
  // One (2 x N) block per table column group: env i takes rows 2i, 2i + 1.
  const Eigen::MatrixXd table = ActionTable(2 * n);
  std::vector<Eigen::MatrixXd> actions;
  for (int j = 0; j < 64; ++j)
    actions.push_back(table.col(j).reshaped(2, n));
  v.Reset(1);
  long k = 0;
  for (auto _ : state) {
    v.Step(actions[static_cast<std::size_t>(k++ % 64)]);
    benchmark::DoNotOptimize(v.rewards().data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_VectorEnvStep)
    ->Name("vector_env/navigation")
    ->ArgNames({"envs", "threads", "spin"})
    ->Args({8, 1, 1000})
    ->Args({8, 2, 1000})
    ->Args({8, 2, 0})
    ->Args({16, 1, 1000})
    ->Args({16, 2, 1000})
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
