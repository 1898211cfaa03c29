// Agent costs at the thesis's sizes (Table 4.3): one gradient update at batch 512 with 3x128
// networks and the navigation observation (6), and batch-1 action selection; then the phases of
// one `leader_train` training step (Section 4.4.2: the env step, the LSTM encoder inside it, the
// exploration action, the replay sample, the SAC update at the batch sizes used, on 1 and 2
// threads), so that where a leader training step goes is measured, not guessed. Last, the follower
// shield's cost per step (agents::ContactShield) next to the follower policy's own batch-1 action.
// The update benchmarks report their FLOPs, the achieved GFLOP/s and one core's peak (CountFlops).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "rlnav/agents/controllers.h"
#include "rlnav/agents/factory.h"
#include "rlnav/agents/replay_buffer.h"
#include "rlnav/encoder/frozen_encoder.h"
#include "rlnav/env/edge_sensor.h"
#include "rlnav/env/leader_env.h"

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

// --- FLOP accounting (issue 27, goal 4) ---
//
// The floating-point operations of one update, counted from the network shapes: a dense layer of
// `in` inputs and `out` outputs costs 2 in out FLOP per sample forward (a multiply and an add per
// weight) and 4 in out backward (the weight gradient and the input gradient); the activations, the
// losses, Adam and the target updates are left out (each well under 1 % at these sizes). Per
// sample, with A and C the multiply-adds of one actor and one critic forward pass:
// - SAC: the target (actor forward on s', two target critics) 2A + 4C; the two critic fits
//   2 (2C + 4C); the actor step (actor forward, both critics forward and backward to the action,
//   actor backward) 2A + 4C + 8C + 4A: 8A + 28C.
// - DDPG: target 2A + 2C, one critic fit 6C, the actor step 2A + 2C + 4C + 4A: 8A + 14C.
// - TD3: target 2A + 4C, two fits 12C, the actor step (2A + 2C + 4C + 4A) every policy_delay (2)
//   updates: 5A + 19C.
double MultiplyAdds(int in, const std::vector<int>& hidden, int out) {
  double total = 0.0;
  int width = in;
  for (int h : hidden) {
    total += static_cast<double>(width) * h;
    width = h;
  }
  return total + static_cast<double>(width) * out;
}

double UpdateFlops(const std::string& algorithm, int obs, int act, int batch) {
  const AgentConfigs configs;
  const double critic_in = obs + act;
  if (algorithm == "sac") {
    const double a = MultiplyAdds(obs, configs.sac.hidden, 2 * act);  // [mean; log_std]
    const double c = MultiplyAdds(static_cast<int>(critic_in), configs.sac.hidden, 1);
    return batch * (8 * a + 28 * c);
  }
  const std::vector<int>& hidden = algorithm == "td3" ? configs.td3.hidden : configs.ddpg.hidden;
  const double a = MultiplyAdds(obs, hidden, act);
  const double c = MultiplyAdds(static_cast<int>(critic_in), hidden, 1);
  if (algorithm == "ddpg") return batch * (8 * a + 14 * c);
  return batch * (5 * a + 19 * c);  // td3, policy_delay 2
}

// One core's f32 peak in GFLOP/s: the vector width this binary was compiled for (RLNAV_ARCH;
// x86-64-v3 is AVX2, 8 floats), two FMA pipes of two FLOP per lane (AMD Zen, Intel since
// Haswell), at the highest clock the kernel reports (cpuinfo_max_freq, else /proc/cpuinfo's
// "cpu MHz", else 0: unknown).
double PeakGflopsPerCore() {
#if defined(__AVX512F__)
  const double lanes = 16.0;
#elif defined(__AVX2__)
  const double lanes = 8.0;
#else
  const double lanes = 4.0;
#endif
  double mhz = 0.0;
  if (std::ifstream max("/sys/devices/system/cpu/cpu0/cpufreq/cpuinfo_max_freq"); max) {
    double khz = 0.0;
    if (max >> khz) mhz = khz / 1000.0;
  }
  if (mhz <= 0.0) {
    std::ifstream cpuinfo("/proc/cpuinfo");
    for (std::string line; std::getline(cpuinfo, line);) {
      if (line.rfind("cpu MHz", 0) != 0) continue;
      mhz = std::stod(line.substr(line.find(':') + 1));
      break;
    }
  }
  return mhz / 1000.0 * lanes * 2.0 /*FMA*/ * 2.0 /*pipes*/;
}

// Adds the FLOP counters of an update benchmark: MFLOP per update, the achieved GFLOP/s and the
// one-core peak (the ratio of the last two is how far the kernel is from the limit).
void CountFlops(benchmark::State& state, double flops) {
  state.counters["MFLOP_per_update"] = flops / 1e6;
  state.counters["GFLOP_per_s"] =
      benchmark::Counter(flops / 1e9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["peak_GFLOP_per_s_per_core"] = PeakGflopsPerCore();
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
  CountFlops(state, UpdateFlops(algorithm, 6, 2, 512));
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

// --- one leader training step, phase by phase (obs 22 = 6 + z16) ---

constexpr int kLeaderObs = 22;

std::shared_ptr<const rlnav::ObservationEncoder> ShippedEncoder() {
  return rlnav::LoadEncoder(RLNAV_MODELS_DIR "/encoder.rlnn");
}

// The leader env step (10 Bullet substeps, FCL sensor, LSTM encoder, reward) with random actions.
void LeaderEnvStep(benchmark::State& state) {
  rlnav::LeaderEnv env(rlnav::LeaderConfig{}, ShippedEncoder());
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  rlnav::StepResult step;
  rlnav::ResetResult reset;
  env.ResetInto(1, &reset);
  Eigen::VectorXd action(2);
  for (auto _ : state) {
    action << u(rng), u(rng);
    env.StepInto(action, &step);
    if (step.terminated || step.truncated) env.ResetInto(std::nullopt, &reset);
  }
}

// The encoder alone on the leader's edge matrix (part of LeaderEnvStep).
void LeaderEncoder(benchmark::State& state) {
  rlnav::LeaderEnv env(rlnav::LeaderConfig{}, ShippedEncoder());
  env.Reset(1);
  const auto encoder = ShippedEncoder();
  Eigen::VectorXd z(encoder->latent_dim());
  for (auto _ : state) {
    encoder->Encode(env.edges(0)->rows, z);
    benchmark::DoNotOptimize(z.data());
  }
}

void LeaderExplore(benchmark::State& state) {
  std::mt19937_64 rng(1);
  auto agent = MakeAgent("sac", kLeaderObs, 2, AgentConfigs{}, rng);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(kLeaderObs, 0.3), action(2);
  for (auto _ : state) {
    agent->Explore(obs, rng, action);
    benchmark::DoNotOptimize(action.data());
  }
}

// A minibatch drawn from a replay buffer holding 200k leader transitions; arg: batch size.
void LeaderReplaySample(benchmark::State& state) {
  const int b = static_cast<int>(state.range(0));
  rlnav::agents::ReplayBuffer replay(kLeaderObs, 2, 1'000'000);
  std::mt19937_64 rng(1);
  Eigen::VectorXd o = Eigen::VectorXd::Constant(kLeaderObs, 0.1), a = Eigen::VectorXd::Zero(2);
  for (int i = 0; i < 200'000; ++i)
    replay.Add(o, a, 0.5, o, false);
  Batch batch;
  for (auto _ : state) {
    replay.Sample(b, rng, &batch);
    benchmark::DoNotOptimize(batch.observations.data());
  }
}

// The SAC update with the leader's observation; args: batch size, update threads.
void LeaderSacUpdate(benchmark::State& state) {
  const int b = static_cast<int>(state.range(0));
  std::mt19937_64 rng(1);
  auto agent = MakeAgent("sac", kLeaderObs, 2, AgentConfigs{}, rng);
  agent->SetUpdateThreads(static_cast<int>(state.range(1)));
  const Batch batch = RandomBatch(kLeaderObs, 2, b, rng);
  agent->Update(batch, rng);
  for (auto _ : state) {
    auto stats = agent->Update(batch, rng);
    benchmark::DoNotOptimize(stats);
  }
  CountFlops(state, UpdateFlops("sac", kLeaderObs, 2, b));
}

// The follower shield around a constant policy (its own cost only), on a follower observation
// (26 values) with five obstacles in its edge reading and the leader 0.6 m ahead: `clear` keeps the
// policy's action after checking it (at rest, a_F = 0), `replaced` searches the candidates (at
// 0.5 m/s, a_F = 1: heading for the leader). Compare with FollowerPolicyAct, the SAC follower's
// batch-1 action.
void FollowerShield(benchmark::State& state, double a_force, double v) {
  class Constant final : public rlnav::Policy {
   public:
    explicit Constant(double f) : f_(f) {}
    void Act(const rlnav::PolicyInput&, Eigen::Ref<Eigen::VectorXd> a) override { a << f_, 0.0; }

   private:
    double f_;
  };
  rlnav::agents::ContactShield shield(std::make_unique<Constant>(a_force), {}, {});
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(26), action(2);
  // Slot error (-0.4, 0): the leader 0.6 m ahead, at rest; the follower at v.
  obs.head<10>() << -0.4, 0.0, v, 0.0, 0.0, 1.0, 3.0, 1.0, 0.0, 0.0;
  rlnav::EdgeReading edges;
  edges.rows.setZero(10, 3);
  edges.rows.col(2).setConstant(10.0);
  for (int r = 5; r < 10; ++r) {
    const double angle = 0.7 * r, d = 0.4 + 0.3 * (9 - r);
    edges.rows.row(r) << d * std::cos(angle), d * std::sin(angle), d;
  }
  edges.num_present = 5;
  edges.d_min = 0.4;
  for (auto _ : state) {
    shield.Act(rlnav::PolicyInput{obs, &edges}, action);
    benchmark::DoNotOptimize(action.data());
  }
  state.counters["replaced"] = benchmark::Counter(
      static_cast<double>(shield.interventions()) /
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations())));
}

void FollowerPolicyAct(benchmark::State& state) {
  std::mt19937_64 rng(1);
  auto agent = MakeAgent("sac", 26, 2, AgentConfigs{}, rng);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(26, 0.3), action(2);
  for (auto _ : state) {
    agent->Act(rlnav::PolicyInput{obs, nullptr}, action);
    benchmark::DoNotOptimize(action.data());
  }
}

BENCHMARK(LeaderEnvStep)->Unit(benchmark::kMicrosecond);
BENCHMARK(LeaderEncoder)->Unit(benchmark::kMicrosecond);
BENCHMARK(LeaderExplore)->Unit(benchmark::kMicrosecond);
BENCHMARK(LeaderReplaySample)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMicrosecond);
BENCHMARK(LeaderSacUpdate)
    ->ArgsProduct({{128, 256, 512}, {1, 2}})
    ->ArgNames({"batch", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(Update, sac_batch512, "sac")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Update, td3_batch512, "td3")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Update, ddpg_batch512, "ddpg")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Act, sac, "sac")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Act, td3, "td3")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(Explore, sac, "sac")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(FollowerShield, clear, 0.0, 0.0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(FollowerShield, replaced, 1.0, 0.5)->Unit(benchmark::kMicrosecond);
BENCHMARK(FollowerPolicyAct)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
