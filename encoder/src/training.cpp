#include "rlnav/encoder/training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "rlnav/io/text.h"
#include "rlnav/nn/loss.h"
#include "rlnav/nn/optimizer.h"
#include "rlnav/nn/parameters.h"

namespace rlnav {
namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& expected, double actual) {
  FailExpected("EncoderTrainConfig", field, expected, actual);
}

double LearningRate(const EncoderTrainConfig& c, int epoch) {
  if (c.schedule == LearningRateSchedule::kConstant) return c.learning_rate;
  const double phase = std::numbers::pi * epoch / c.epochs;
  return c.min_learning_rate +
         (c.learning_rate - c.min_learning_rate) * 0.5 * (1.0 + std::cos(phase));
}

double Ratio(long num, long den) {
  return den == 0 ? 0.0 : static_cast<double>(num) / static_cast<double>(den);
}

// Weights and per-epoch shuffles use their own stream, distinct from SplitDataset's.
constexpr std::uint64_t kTrainingStream = 0x9E3779B97F4A7C15ULL;

}  // namespace

EncoderRecipe EncoderRecipe::Thesis() {
  return {};
}

EncoderRecipe EncoderRecipe::Large() {
  EncoderRecipe r;
  r.dataset.num_samples = 200000;
  r.training.positive_weight = 2.0;
  return r;
}

EncoderRecipe EncoderRecipe::Named(std::string_view name) {
  if (name == "thesis") return Thesis();
  if (name == "large") return Large();
  std::string message = "unknown recipe '";
  message += name;
  message += "' (expected thesis or large)";
  throw std::invalid_argument(message);
}

void Validate(const EncoderTrainConfig& c) {
  if (c.epochs < 1) Fail("epochs", ">= 1", c.epochs);
  if (c.batch_size < 1) Fail("batch_size", ">= 1", c.batch_size);
  if (!(c.learning_rate > 0.0) || !std::isfinite(c.learning_rate)) {
    Fail("learning_rate", "a finite value > 0", c.learning_rate);
  }
  if (c.schedule == LearningRateSchedule::kCosine &&
      !(c.min_learning_rate >= 0.0 && c.min_learning_rate <= c.learning_rate)) {
    Fail("min_learning_rate", "a value in [0, learning_rate]", c.min_learning_rate);
  }
  if (!(c.max_grad_norm >= 0.0) || !std::isfinite(c.max_grad_norm)) {
    Fail("max_grad_norm", "a finite value >= 0", c.max_grad_norm);
  }
  if (!(c.positive_weight > 0.0) || !std::isfinite(c.positive_weight)) {
    Fail("positive_weight", "a finite value > 0", c.positive_weight);
  }
  if (!(c.train_fraction > 0.0 && c.train_fraction <= 1.0)) {
    Fail("train_fraction", "a value in (0, 1]", c.train_fraction);
  }
  if (!c.normalization.offset.allFinite() || !c.normalization.scale.allFinite() ||
      (c.normalization.scale.array() == 0.0f).any()) {
    throw std::invalid_argument(
        "EncoderTrainConfig.normalization: expected finite values and non-zero scales");
  }
}

double BinaryMetrics::accuracy() const {
  return Ratio(true_positive + true_negative, total());
}
double BinaryMetrics::recall() const {
  return Ratio(true_positive, true_positive + false_negative);
}
double BinaryMetrics::specificity() const {
  return Ratio(true_negative, true_negative + false_positive);
}
double BinaryMetrics::precision() const {
  return Ratio(true_positive, true_positive + false_positive);
}
double BinaryMetrics::balanced_accuracy() const {
  return 0.5 * (recall() + specificity());
}

BinaryMetrics EvaluateClassifier(const EncoderClassifier& classifier, const CollisionDataset& data,
                                 std::span<const int> indices) {
  std::vector<int> all;
  if (indices.empty()) {
    all.resize(static_cast<std::size_t>(data.size()));
    for (int i = 0; i < data.size(); ++i)
      all[static_cast<std::size_t>(i)] = i;
    indices = all;
  }
  constexpr std::size_t kBatch = 1024;
  BinaryMetrics m;
  double loss_sum = 0.0;
  nn::Matrix<float> x;
  nn::Matrix<float> labels;
  nn::Sequential<float>::Workspace ws;
  for (std::size_t start = 0; start < indices.size(); start += kBatch) {
    const auto part = indices.subspan(start, std::min(kBatch, indices.size() - start));
    classifier.PackInputs(data, part, &x);
    labels.resize(1, static_cast<Eigen::Index>(part.size()));
    for (std::size_t b = 0; b < part.size(); ++b)
      labels(0, static_cast<Eigen::Index>(b)) = data.labels[static_cast<std::size_t>(part[b])];
    const nn::Matrix<float>& logits = classifier.network().Forward(x, ws);
    loss_sum += static_cast<double>(nn::BceWithLogitsLoss<float>(logits, labels)) *
                static_cast<double>(part.size());
    for (std::size_t b = 0; b < part.size(); ++b) {
      const bool predicted = logits(0, static_cast<Eigen::Index>(b)) > 0.0f;
      const bool actual = labels(0, static_cast<Eigen::Index>(b)) > 0.5f;
      if (predicted && actual) ++m.true_positive;
      if (predicted && !actual) ++m.false_positive;
      if (!predicted && actual) ++m.false_negative;
      if (!predicted && !actual) ++m.true_negative;
    }
  }
  m.mean_loss = indices.empty() ? std::numeric_limits<double>::quiet_NaN()
                                : loss_sum / static_cast<double>(indices.size());
  return m;
}

TrainingResult TrainEncoder(const CollisionDataset& data, const EncoderTrainConfig& config,
                            std::uint64_t seed, const TrainingCallbacks& callbacks) {
  Validate(config);
  if (data.rows != kEncoderRows) {
    throw std::invalid_argument("TrainEncoder: the dataset has " + std::to_string(data.rows) +
                                " edge rows per sample, expected " + std::to_string(kEncoderRows));
  }
  DatasetSplit split = SplitDataset(data.size(), config.train_fraction, seed);
  if (split.train.empty()) {
    throw std::invalid_argument("TrainEncoder: the training part is empty (dataset of " +
                                std::to_string(data.size()) + " samples)");
  }
  std::mt19937_64 rng(seed ^ kTrainingStream);
  EncoderClassifier classifier(rng, config.normalization);
  nn::Sequential<float>& net = classifier.network();
  nn::AdamConfig adam_config;
  adam_config.learning_rate = config.learning_rate;
  nn::Adam<float> adam(net.parameters(), adam_config);

  const std::size_t n = split.train.size();
  const auto batch = static_cast<std::size_t>(config.batch_size);
  const long batches_per_epoch = static_cast<long>((n + batch - 1) / batch);
  const long total_batches = batches_per_epoch * config.epochs;
  long done = 0;

  std::vector<int> order = split.train;
  nn::Matrix<float> x;
  nn::Matrix<float> labels;
  nn::Matrix<float> grad;
  nn::Sequential<float>::Workspace ws;
  std::vector<EpochStats> history;
  for (int epoch = 0; epoch < config.epochs; ++epoch) {
    const auto start_time = std::chrono::steady_clock::now();
    EpochStats stats;
    stats.epoch = epoch + 1;
    stats.learning_rate = LearningRate(config, epoch);
    adam.set_learning_rate(stats.learning_rate);
    for (std::size_t i = n - 1; i > 0; --i) {
      std::swap(order[i], order[internal::UniformIndex(rng, i + 1)]);
    }
    double loss_sum = 0.0;
    long correct = 0;
    for (std::size_t start = 0; start < n; start += batch) {
      const std::span<const int> part(order.data() + start, std::min(batch, n - start));
      const auto cols = static_cast<Eigen::Index>(part.size());
      classifier.PackInputs(data, part, &x);
      if (labels.cols() != cols) labels.resize(1, cols);
      for (Eigen::Index b = 0; b < cols; ++b)
        labels(0, b) = data.labels[static_cast<std::size_t>(part[static_cast<std::size_t>(b)])];
      net.ZeroGrad();
      const nn::Matrix<float>& logits = net.Forward(x, ws);
      const float loss = nn::BceWithLogitsLoss<float>(logits, labels, &grad);
      for (Eigen::Index b = 0; b < cols; ++b)
        correct += (logits(0, b) > 0.0f) == (labels(0, b) > 0.5f) ? 1 : 0;
      if (config.positive_weight != 1.0) {
        const auto w = static_cast<float>(config.positive_weight);
        for (Eigen::Index b = 0; b < cols; ++b) {
          if (labels(0, b) > 0.5f) grad(0, b) *= w;
        }
      }
      net.Backward(grad, ws);
      if (config.max_grad_norm > 0.0)
        nn::ClipGradNorm<float>(net.parameters(), config.max_grad_norm);
      adam.Step();
      loss_sum += static_cast<double>(loss) * static_cast<double>(cols);
      ++done;
      if (callbacks.on_batch) callbacks.on_batch(done, total_batches);
    }
    stats.train_loss = loss_sum / static_cast<double>(n);
    stats.train_accuracy = static_cast<double>(correct) / static_cast<double>(n);
    if (split.validation.empty()) {
      stats.validation_loss = std::numeric_limits<double>::quiet_NaN();
      stats.validation_accuracy = std::numeric_limits<double>::quiet_NaN();
    } else {
      const BinaryMetrics v = EvaluateClassifier(classifier, data, split.validation);
      stats.validation_loss = v.mean_loss;
      stats.validation_accuracy = v.accuracy();
    }
    stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    history.push_back(stats);
    if (callbacks.on_epoch) callbacks.on_epoch(stats);
    if (callbacks.stop != nullptr && callbacks.stop->load()) break;
  }
  return TrainingResult{std::move(classifier), std::move(history), std::move(split)};
}

}  // namespace rlnav
