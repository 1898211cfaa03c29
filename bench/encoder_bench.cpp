// rlnav::encoder timings against the targets of docs/encoder.md: dataset generation (20,000
// samples) <= 5 s, training the thesis recipe (20 epochs) <= 30 s, frozen batch-1 encode <= 5 us.
// Single-threaded.
#include <random>

#include <benchmark/benchmark.h>

#include "rlnav/encoder/encoder.h"

namespace {

using rlnav::CollisionDataset;
using rlnav::CollisionDatasetConfig;

const CollisionDataset& Dataset() {
  static const CollisionDataset data = rlnav::GenerateCollisionDataset({}, 1);
  return data;
}

// SPEC §6 dataset: 20,000 samples through the env's FCL edge sensor and the rollout label.
void BM_GenerateDataset(benchmark::State& state) {
  CollisionDatasetConfig config;
  config.num_samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    CollisionDataset data = rlnav::GenerateCollisionDataset(config, 7);
    benchmark::DoNotOptimize(data.labels.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_GenerateDataset)->Arg(20000)->Unit(benchmark::kMillisecond)->Iterations(3);

// The thesis recipe end to end: 20 epochs of 125 Adam steps at batch 128 plus validation.
void BM_TrainThesisRecipe(benchmark::State& state) {
  const CollisionDataset& data = Dataset();
  const rlnav::EncoderTrainConfig config = rlnav::EncoderTrainConfig::Thesis();
  for (auto _ : state) {
    rlnav::TrainingResult result = rlnav::TrainEncoder(data, config, 1);
    benchmark::DoNotOptimize(result.history.data());
  }
}
BENCHMARK(BM_TrainThesisRecipe)->Unit(benchmark::kSecond)->Iterations(1);

// Frozen encoder, batch 1, through the ObservationEncoder interface as the envs call it.
void BM_FrozenEncode(benchmark::State& state) {
  std::mt19937_64 rng(3);
  rlnav::InputNormalization normalization;
  normalization.scale.setConstant(0.1f);
  const rlnav::FrozenEncoder encoder(rlnav::EncoderClassifier(rng, normalization));
  const rlnav::ObservationEncoder& interface = encoder;
  const rlnav::EdgeMatrix edges = Dataset().Sample(0);
  Eigen::VectorXd z(16);
  for (auto _ : state) {
    interface.Encode(edges, z);
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FrozenEncode)->Unit(benchmark::kMicrosecond);

// Writing and reading back the 20,000-sample CSV.
void BM_DatasetCsvRoundTrip(benchmark::State& state) {
  const CollisionDataset& data = Dataset();
  for (auto _ : state) {
    rlnav::SaveCollisionDatasetCsv(data, "encoder_bench_dataset.csv");
    CollisionDataset back = rlnav::LoadCollisionDatasetCsv("encoder_bench_dataset.csv");
    benchmark::DoNotOptimize(back.labels.data());
  }
}
BENCHMARK(BM_DatasetCsvRoundTrip)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
