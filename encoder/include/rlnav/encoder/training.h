// Supervised training of the encoder as a collision classifier (SPEC §6, Table 4.5) and the
// binary-classification figures used to judge it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "rlnav/encoder/collision_dataset.h"
#include "rlnav/encoder/encoder_model.h"

namespace rlnav {

/// Learning-rate schedule over the epochs.
enum class LearningRateSchedule {
  kConstant,  ///< learning_rate throughout
  kCosine,    ///< epoch e (0-based) of E uses min + (lr - min) (1 + cos(pi e / E)) / 2
};

/// Training hyper-parameters. The defaults are the thesis recipe (Table 4.5): Adam lr 1e-3,
/// batch 128, 20 epochs, raw inputs in metres.
struct EncoderTrainConfig {
  int epochs = 20;              ///< passes over the training part (>= 1)
  int batch_size = 128;         ///< samples per Adam step (>= 1); the last batch may be short
  double learning_rate = 1e-3;  ///< Adam step size at the first epoch
  LearningRateSchedule schedule = LearningRateSchedule::kConstant;
  double min_learning_rate = 0.0;  ///< cosine schedule floor
  double max_grad_norm = 0.0;      ///< global gradient-norm clip; 0 disables
  double train_fraction = 0.8;     ///< share of the samples trained on, the rest validates
  /// Weight of the collision class in the loss gradient (1: plain binary cross-entropy; > 1
  /// trades precision for recall). Reported losses are always unweighted.
  double positive_weight = 1.0;
  InputNormalization normalization;  ///< saved with the model (identity: inputs in metres)

  /// The thesis recipe (the defaults).
  static EncoderTrainConfig Thesis() { return {}; }
};

/// A named way to build the encoder: the dataset it is trained on and the training run
/// (docs/encoder.md compares them).
struct EncoderRecipe {
  CollisionDatasetConfig dataset;
  EncoderTrainConfig training;

  /// Table 4.5: 20,000 samples, 20 epochs, Adam 1e-3, batch 128. Misses the recall target.
  static EncoderRecipe Thesis();
  /// The same training on 200,000 samples (ten times the data) with the collision class weighted
  /// 2 in the loss, which reaches the targets; raw inputs did better than inputs divided by the
  /// pad distance, and longer or cosine-decayed runs did not lift recall (docs/encoder.md).
  static EncoderRecipe Large();
  /// Thesis() or Large() by name ("thesis", "large"); throws std::invalid_argument otherwise.
  static EncoderRecipe Named(std::string_view name);
};

/// Throws std::invalid_argument naming the first field out of range.
void Validate(const EncoderTrainConfig& config);

/// Figures of one epoch. Training loss and accuracy are averaged over the epoch's mini-batches
/// (weights change during it); validation figures are computed after the epoch.
struct EpochStats {
  int epoch = 0;                 ///< 1-based
  double learning_rate = 0.0;    ///< used during the epoch
  double train_loss = 0.0;       ///< mean binary cross-entropy (nats)
  double train_accuracy = 0.0;   ///< fraction, threshold 0.5
  double validation_loss = 0.0;  ///< NaN if there is no validation part
  double validation_accuracy = 0.0;
  double seconds = 0.0;  ///< wall time of the epoch, s
};

/// Called after every mini-batch with (batches done, total batches of the run), and after every
/// epoch. Either may be empty.
struct TrainingCallbacks {
  std::function<void(long done, long total)> on_batch;
  std::function<void(const EpochStats&)> on_epoch;
  /// Polled after every epoch: once it is true, training ends there (Ctrl-C in `rlnav encoder
  /// train`), and the result holds the epochs completed; null: never.
  const std::atomic<bool>* stop = nullptr;
};

/// A trained classifier, its history and the split it used.
struct TrainingResult {
  EncoderClassifier classifier;
  std::vector<EpochStats> history;
  DatasetSplit split;
};

/// Trains from weights drawn with std::mt19937_64(seed), on the SplitDataset(seed) training part,
/// reshuffled every epoch from the same generator; BceWithLogitsLoss, Adam. Single-threaded and
/// deterministic: the same data, config and seed give the same weights bit for bit.
/// Throws std::invalid_argument on a bad config, a dataset whose rows != 10 or an empty training
/// part.
TrainingResult TrainEncoder(const CollisionDataset& data, const EncoderTrainConfig& config,
                            std::uint64_t seed, const TrainingCallbacks& callbacks = {});

/// Confusion matrix of a binary classifier (positive = collision) and the figures from it.
struct BinaryMetrics {
  long true_positive = 0;
  long false_positive = 0;
  long true_negative = 0;
  long false_negative = 0;
  double mean_loss = 0.0;  ///< mean binary cross-entropy (nats)

  long total() const { return true_positive + false_positive + true_negative + false_negative; }
  /// (TP + TN) / total; 0 when empty, as are the others when their denominator is 0.
  double accuracy() const;
  /// TP / (TP + FN), the collision class's recall (sensitivity).
  double recall() const;
  /// TN / (TN + FP).
  double specificity() const;
  /// TP / (TP + FP).
  double precision() const;
  /// (recall + specificity) / 2: 0.5 for a constant classifier whatever the class balance.
  double balanced_accuracy() const;
};

/// Scores `classifier` (threshold P = 0.5, i.e. logit > 0) on the samples `indices` of `data`, or
/// on all samples if `indices` is empty; batches of 1024.
BinaryMetrics EvaluateClassifier(const EncoderClassifier& classifier, const CollisionDataset& data,
                                 std::span<const int> indices = {});

}  // namespace rlnav
