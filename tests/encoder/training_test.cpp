// Training: a short run must learn the collision rule well beyond the always-safe baseline,
// training is bit-reproducible, and the metrics follow their definitions.
#include "rlnav/encoder/training.h"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/encoder/frozen_encoder.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

CollisionDataset Dataset(int samples, std::uint64_t seed) {
  CollisionDatasetConfig config;
  config.num_samples = samples;
  return GenerateCollisionDataset(config, seed);
}

// Small enough for sanitizer builds: 3,000 samples, 8 epochs (about 0.2 s in Release).
EncoderTrainConfig ShortRun() {
  EncoderTrainConfig c = EncoderTrainConfig::Thesis();
  c.epochs = 8;
  c.batch_size = 64;
  c.learning_rate = 3e-3;
  return c;
}

TEST(TrainEncoderTest, ShortRunLearnsTheRuleOnHeldOutData) {
  const CollisionDataset data = Dataset(3000, 31);
  const TrainingResult r = TrainEncoder(data, ShortRun(), 7);
  ASSERT_EQ(r.history.size(), 8u);
  EXPECT_EQ(r.split.train.size(), 2400u);
  EXPECT_EQ(r.split.validation.size(), 600u);
  // Loss falls: the last epoch's training loss is well below the first's.
  EXPECT_LT(r.history.back().train_loss, 0.6 * r.history.front().train_loss);
  // A dataset from another seed: the always-safe classifier would score about 0.90 accuracy and
  // 0.5 balanced accuracy.
  const CollisionDataset other = Dataset(4000, 32);
  const BinaryMetrics m = EvaluateClassifier(r.classifier, other);
  EXPECT_EQ(m.total(), 4000);
  EXPECT_GT(m.accuracy(), 0.95);
  EXPECT_GT(m.balanced_accuracy(), 0.80);
  EXPECT_GT(m.recall(), 0.6);
  // The validation figures in the history are those of EvaluateClassifier on the split.
  const BinaryMetrics v = EvaluateClassifier(r.classifier, data, r.split.validation);
  EXPECT_DOUBLE_EQ(r.history.back().validation_accuracy, v.accuracy());
  EXPECT_NEAR(r.history.back().validation_loss, v.mean_loss, 1e-12);
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(TrainEncoderTest, SameDataAndSeedGiveTheSameModelFileBytes) {
  const CollisionDataset data = Dataset(600, 33);
  EncoderTrainConfig c = ShortRun();
  c.epochs = 2;
  c.normalization.scale.setConstant(0.1f);
  const fs::path dir = fs::path(::testing::TempDir());
  const fs::path a = dir / "rlnav_training_a.rlnn";
  const fs::path b = dir / "rlnav_training_b.rlnn";
  const fs::path other = dir / "rlnav_training_c.rlnn";
  TrainEncoder(data, c, 5).classifier.Save(a);
  TrainEncoder(data, c, 5).classifier.Save(b);
  TrainEncoder(data, c, 6).classifier.Save(other);
  EXPECT_EQ(Bytes(a), Bytes(b));
  EXPECT_NE(Bytes(a), Bytes(other));
  // The normalisation travels with the model.
  EXPECT_EQ(EncoderClassifier::Load(a).normalization().scale, Eigen::Vector3f::Constant(0.1f));
  fs::remove(a);
  fs::remove(b);
  fs::remove(other);
}

TEST(TrainEncoderTest, PositiveWeightTradesPrecisionForRecall) {
  const CollisionDataset data = Dataset(1500, 38);
  EncoderTrainConfig c = ShortRun();
  c.epochs = 4;
  const CollisionDataset other = Dataset(3000, 39);
  const BinaryMetrics plain = EvaluateClassifier(TrainEncoder(data, c, 3).classifier, other);
  c.positive_weight = 4.0;
  const BinaryMetrics weighted = EvaluateClassifier(TrainEncoder(data, c, 3).classifier, other);
  EXPECT_GT(weighted.true_positive + weighted.false_positive,
            plain.true_positive + plain.false_positive);
  EXPECT_GT(weighted.recall(), plain.recall());
}

TEST(TrainEncoderTest, CallbacksSeeEveryBatchAndEpoch) {
  const CollisionDataset data = Dataset(500, 34);
  EncoderTrainConfig c = ShortRun();
  c.epochs = 3;
  c.batch_size = 128;  // 400 training samples: 4 batches per epoch, the last of 16
  long last_done = 0;
  long total = 0;
  int epochs_seen = 0;
  TrainingCallbacks cb;
  cb.on_batch = [&](long done, long all) {
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
    total = all;
  };
  cb.on_epoch = [&](const EpochStats& s) { EXPECT_EQ(s.epoch, ++epochs_seen); };
  TrainEncoder(data, c, 1, cb);
  EXPECT_EQ(total, 12);
  EXPECT_EQ(last_done, 12);
  EXPECT_EQ(epochs_seen, 3);
}

TEST(TrainEncoderTest, StopEndsTrainingAfterTheEpochInProgress) {
  const CollisionDataset data = Dataset(500, 36);
  EncoderTrainConfig c = ShortRun();
  c.schedule = LearningRateSchedule::kConstant;
  c.epochs = 5;
  std::atomic<bool> stop{false};
  TrainingCallbacks cb;
  cb.on_epoch = [&](const EpochStats& s) {
    if (s.epoch == 2) stop = true;  // Ctrl-C during epoch 2
  };
  cb.stop = &stop;
  const TrainingResult stopped = TrainEncoder(data, c, 4, cb);
  ASSERT_EQ(stopped.history.size(), 2u);
  EXPECT_EQ(stopped.history.back().epoch, 2);
  // The model is that of two whole epochs: what a 2-epoch run of the same seed gives.
  c.epochs = 2;
  const TrainingResult two = TrainEncoder(data, c, 4);
  const fs::path dir = fs::path(::testing::TempDir());
  stopped.classifier.Save(dir / "rlnav_training_stopped.rlnn");
  two.classifier.Save(dir / "rlnav_training_two.rlnn");
  EXPECT_EQ(Bytes(dir / "rlnav_training_stopped.rlnn"), Bytes(dir / "rlnav_training_two.rlnn"));
  EXPECT_EQ(stopped.history.back().train_loss, two.history.back().train_loss);
  fs::remove(dir / "rlnav_training_stopped.rlnn");
  fs::remove(dir / "rlnav_training_two.rlnn");
}

TEST(TrainEncoderTest, CosineScheduleDecaysToTheFloor) {
  const CollisionDataset data = Dataset(300, 35);
  EncoderTrainConfig c = ShortRun();
  c.epochs = 4;
  c.schedule = LearningRateSchedule::kCosine;
  c.learning_rate = 1e-3;
  c.min_learning_rate = 1e-4;
  const TrainingResult r = TrainEncoder(data, c, 2);
  // lr_e = min + (max - min) (1 + cos(pi e / 4)) / 2.
  EXPECT_DOUBLE_EQ(r.history[0].learning_rate, 1e-3);
  EXPECT_NEAR(r.history[2].learning_rate, 5.5e-4, 1e-15);
  EXPECT_NEAR(r.history[3].learning_rate, 1e-4 + 9e-4 * (1 - std::sqrt(0.5)) / 2, 1e-15);
}

TEST(TrainEncoderTest, RejectsBadConfigAndData) {
  const CollisionDataset data = Dataset(50, 36);
  EncoderTrainConfig c;
  c.epochs = 0;
  EXPECT_THROW(TrainEncoder(data, c, 1), std::invalid_argument);
  c = {};
  c.learning_rate = -1.0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
  c = {};
  c.train_fraction = 0.0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
  CollisionDataset wrong = data;
  wrong.rows = 5;
  EXPECT_THROW(TrainEncoder(wrong, {}, 1), std::invalid_argument);
  EXPECT_THROW(EncoderRecipe::Named("fast"), std::invalid_argument);
  const EncoderRecipe thesis = EncoderRecipe::Named("thesis");
  EXPECT_EQ(thesis.training.epochs, 20);
  EXPECT_EQ(thesis.training.batch_size, 128);
  EXPECT_EQ(thesis.training.learning_rate, 1e-3);
  EXPECT_EQ(thesis.dataset.num_samples, 20000);
  EXPECT_EQ(EncoderRecipe::Named("large").dataset.num_samples, 200000);
  EXPECT_EQ(EncoderRecipe::Named("large").training.epochs, 20);
  EXPECT_EQ(EncoderRecipe::Named("large").training.positive_weight, 2.0);
  c = {};
  c.positive_weight = 0.0;
  EXPECT_THROW(Validate(c), std::invalid_argument);
}

TEST(BinaryMetricsTest, FiguresFromTheConfusionMatrix) {
  BinaryMetrics m;
  m.true_positive = 45;
  m.false_negative = 5;
  m.true_negative = 940;
  m.false_positive = 10;
  EXPECT_EQ(m.total(), 1000);
  EXPECT_DOUBLE_EQ(m.accuracy(), 0.985);
  EXPECT_DOUBLE_EQ(m.recall(), 0.9);
  EXPECT_DOUBLE_EQ(m.precision(), 45.0 / 55.0);
  EXPECT_DOUBLE_EQ(m.specificity(), 940.0 / 950.0);
  EXPECT_DOUBLE_EQ(m.balanced_accuracy(), 0.5 * (0.9 + 940.0 / 950.0));
  // Always-safe on 10 % positives: 0.9 accuracy, 0.5 balanced accuracy, no precision.
  BinaryMetrics safe;
  safe.true_negative = 900;
  safe.false_negative = 100;
  EXPECT_DOUBLE_EQ(safe.accuracy(), 0.9);
  EXPECT_DOUBLE_EQ(safe.balanced_accuracy(), 0.5);
  EXPECT_DOUBLE_EQ(safe.precision(), 0.0);
  EXPECT_DOUBLE_EQ(BinaryMetrics{}.accuracy(), 0.0);
}

TEST(EvaluateClassifierTest, CountsMatchPredictionsByHand) {
  const CollisionDataset data = Dataset(200, 37);
  std::mt19937_64 rng(3);
  const EncoderClassifier c(rng, {});
  // By hand: logits of every sample from one forward pass.
  nn::Matrix<float> x;
  std::vector<int> all(200);
  for (int i = 0; i < 200; ++i)
    all[static_cast<std::size_t>(i)] = i;
  c.PackInputs(data, all, &x);
  nn::Sequential<float>::Workspace ws;
  const nn::Matrix<float> logits = c.network().Forward(x, ws);
  long tp = 0, fp = 0;
  for (int i = 0; i < 200; ++i) {
    const bool predicted = logits(0, i) > 0.0f;
    const bool actual = data.labels[static_cast<std::size_t>(i)] == 1;
    tp += predicted && actual;
    fp += predicted && !actual;
  }
  const BinaryMetrics m = EvaluateClassifier(c, data);
  EXPECT_EQ(m.true_positive, tp);
  EXPECT_EQ(m.false_positive, fp);
  EXPECT_EQ(m.total(), 200);
  const std::vector<int> some = {3, 5, 7};
  EXPECT_EQ(EvaluateClassifier(c, data, some).total(), 3);
}

}  // namespace
}  // namespace rlnav
