// Agent costs at the thesis's sizes (Table 4.3): one gradient update at batch 512 with 3x128
// networks and the navigation observation (6), and batch-1 action selection.
#include <memory>
#include <random>

#include <benchmark/benchmark.h>

#include "rlnav/agents/factory.h"

namespace {

using rlnav::agents::AgentConfigs;
using rlnav::agents::Batch;
using rlnav::agents::MakeAgent;

Batch RandomBatch(int obs, int act, int size, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto fill = [&](int rows) {
    rlnav::nn::Matrix<float> m(rows, size);
    for (rlnav::nn::Index e = 0; e < m.size(); ++e)
      m.data()[e] = u(rng);
    return m;
  };
  Batch b;
  b.observations = fill(obs);
  b.actions = fill(act);
  b.rewards = fill(1);
  b.next_observations = fill(obs);
  b.terminals = rlnav::nn::Matrix<float>::Zero(1, size);
  return b;
}

void Update(benchmark::State& state, const char* algorithm) {
  std::mt19937_64 rng(1);
  auto agent = MakeAgent(algorithm, 6, 2, AgentConfigs{}, rng);
  const Batch batch = RandomBatch(6, 2, 512, rng);
  agent->Update(batch, rng);  // size the buffers
  for (auto _ : state) {
    auto stats = agent->Update(batch, rng);
    benchmark::DoNotOptimize(stats);
  }
}

void Act(benchmark::State& state, const char* algorithm) {
  std::mt19937_64 rng(1);
  auto agent = MakeAgent(algorithm, 6, 2, AgentConfigs{}, rng);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(6, 0.3), action(2);
  for (auto _ : state) {
    agent->Act(rlnav::PolicyInput{obs, nullptr}, action);
    benchmark::DoNotOptimize(action.data());
  }
}

void Explore(benchmark::State& state, const char* algorithm) {
  std::mt19937_64 rng(1);
  auto agent = MakeAgent(algorithm, 6, 2, AgentConfigs{}, rng);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(6, 0.3), action(2);
  for (auto _ : state) {
    agent->Explore(obs, rng, action);
    benchmark::DoNotOptimize(action.data());
  }
}

BENCHMARK_CAPTURE(Update, sac_batch512, "sac")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Update, td3_batch512, "td3")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Update, ddpg_batch512, "ddpg")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Act, sac, "sac")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Act, td3, "td3")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Explore, sac, "sac")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
