// Timings of the rlnav::nn workloads the agents and the encoder run (docs/nn.md, "Performance").
// Single thread. Targets: critic MLP forward+backward at batch 512 <= 2.5 ms, its batch-1
// forward <= 3 us, encoder batch-1 encode <= 5 us.

#include <array>
#include <random>

#include <benchmark/benchmark.h>

#include "rlnav/nn/dense.h"
#include "rlnav/nn/loss.h"
#include "rlnav/nn/lstm.h"
#include "rlnav/nn/optimizer.h"
#include "rlnav/nn/parameters.h"
#include "rlnav/nn/sequential.h"

namespace {

using rlnav::nn::Index;
using rlnav::nn::Matrix;
using rlnav::nn::Sequential;

Sequential<float> MakeCritic(std::mt19937_64& rng) {
  const std::array<Index, 5> sizes = {24, 128, 128, 128, 1};
  return rlnav::nn::MakeMlp<float>(sizes, rlnav::nn::Activation::kRelu,
                                   rlnav::nn::Activation::kNone, rng);
}

// LSTM(3 -> 32) over 10 steps, z = tanh(Dense(32 -> 16)(h_10)); optionally the Dense(16 -> 1) head.
Sequential<float> MakeEncoder(std::mt19937_64& rng, bool with_head) {
  Sequential<float> net;
  net.Emplace<rlnav::nn::Lstm<float>>(3, 32, 10, rng);
  net.Emplace<rlnav::nn::Dense<float>>(32, 16, rng);
  net.Emplace<rlnav::nn::ActivationLayer<float>>(rlnav::nn::Activation::kTanh, 16);
  if (with_head) net.Emplace<rlnav::nn::Dense<float>>(16, 1, rng);
  return net;
}

Matrix<float> RandomInput(Index rows, Index cols, std::mt19937_64& rng) {
  Matrix<float> x(rows, cols);
  rlnav::nn::FillUniform(x, 1.0, rng);
  return x;
}

void BM_CriticForward(benchmark::State& state) {
  std::mt19937_64 rng(1);
  const Sequential<float> net = MakeCritic(rng);
  const Matrix<float> x = RandomInput(24, state.range(0), rng);
  Sequential<float>::Workspace ws;
  for (auto _ : state)
    benchmark::DoNotOptimize(net.Forward(x, ws).data());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CriticForward)->Arg(1)->Arg(512)->Unit(benchmark::kMicrosecond);

void BM_CriticForwardBackward(benchmark::State& state) {
  std::mt19937_64 rng(2);
  Sequential<float> net = MakeCritic(rng);
  const Index batch = state.range(0);
  const Matrix<float> x = RandomInput(24, batch, rng);
  const Matrix<float> dy = Matrix<float>::Constant(1, batch, 1.0f / static_cast<float>(batch));
  Sequential<float>::Workspace ws;
  for (auto _ : state) {
    net.ZeroGrad();
    net.Forward(x, ws);
    benchmark::DoNotOptimize(net.Backward(dy, ws).data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_CriticForwardBackward)->Arg(512)->Unit(benchmark::kMicrosecond);

// One critic update as the agents do it: forward, MSE, backward, clip at 5, Adam.
void BM_CriticTrainStep(benchmark::State& state) {
  std::mt19937_64 rng(3);
  Sequential<float> net = MakeCritic(rng);
  const Index batch = state.range(0);
  const Matrix<float> x = RandomInput(24, batch, rng);
  const Matrix<float> target = RandomInput(1, batch, rng);
  Matrix<float> dy;
  rlnav::nn::Adam<float> adam(net.parameters());
  Sequential<float>::Workspace ws;
  for (auto _ : state) {
    net.ZeroGrad();
    rlnav::nn::MseLoss<float>(net.Forward(x, ws), target, &dy);
    net.Backward(dy, ws);
    rlnav::nn::ClipGradNorm<float>(net.parameters(), 5.0);
    adam.Step();
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_CriticTrainStep)->Arg(512)->Unit(benchmark::kMicrosecond);

void BM_EncoderForward(benchmark::State& state) {
  std::mt19937_64 rng(4);
  const Sequential<float> net = MakeEncoder(rng, false);
  const Matrix<float> x = RandomInput(30, state.range(0), rng);
  Sequential<float>::Workspace ws;
  for (auto _ : state)
    benchmark::DoNotOptimize(net.Forward(x, ws).data());
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EncoderForward)->Arg(1)->Arg(128)->Unit(benchmark::kMicrosecond);

// Encoder training step without the optimiser: forward with head, BCE-with-logits, backward.
void BM_EncoderForwardBackward(benchmark::State& state) {
  std::mt19937_64 rng(5);
  Sequential<float> net = MakeEncoder(rng, true);
  const Index batch = state.range(0);
  const Matrix<float> x = RandomInput(30, batch, rng);
  const Matrix<float> labels = (RandomInput(1, batch, rng).array() > 0.0f).cast<float>();
  Matrix<float> dy;
  Sequential<float>::Workspace ws;
  for (auto _ : state) {
    net.ZeroGrad();
    rlnav::nn::BceWithLogitsLoss<float>(net.Forward(x, ws), labels, &dy);
    benchmark::DoNotOptimize(net.Backward(dy, ws).data());
  }
  state.SetItemsProcessed(state.iterations() * batch);
}
BENCHMARK(BM_EncoderForwardBackward)->Arg(128)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
