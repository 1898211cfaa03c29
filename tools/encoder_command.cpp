// `rlnav encoder dataset|train|eval`: the collision dataset, the encoder's supervised training and
// its held-out scores (SPEC §6, docs/encoder.md).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "interrupt.h"
#include "rlnav/encoder/collision_dataset.h"
#include "rlnav/encoder/training.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/nn/serialization.h"
#include "rlnav/scenarios/encoder_dataset.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

std::string Percent(double fraction) {
  std::string s = Fixed(100.0 * fraction, 2);
  s += " %";
  return s;
}

// An output file's directory must exist (the atomic writer creates its temporary there).
void CheckOutputDirectory(const std::string& option, const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir)) {
    std::string message = option;
    message += ": directory '";
    message += dir.string();
    message += "' does not exist";
    throw UsageError(message);
  }
  // A FIFO, a device or /dev/stdout is refused before the work, not after it.
  PrepareOutputFile(path);
}

struct DatasetOptions {
  std::string recipe = "thesis";
  std::string config;  // an encoder dataset file or name (scenarios/encoder_dataset.yaml)
  int samples = 0;     // 0: the recipe's
  std::uint64_t seed = 1;
  bool seed_given = false;
  std::string out;
};

void RunDataset(const DatasetOptions& options) {
  CheckOutputDirectory("--out", options.out);
  CollisionDatasetConfig config;
  std::uint64_t seed = options.seed;
  if (!options.config.empty()) {
    // InputErrors (file:line:column: key: ...) exit with 2 as they are.
    const EncoderDatasetSpec spec = LoadEncoderDatasetByName(options.config);
    // The file it was read from (a built-in name's too) may not be the output.
    CheckDistinctFiles({{"--config", spec.file}}, {{"--out", options.out}});
    config = spec.dataset;
    if (!options.seed_given) seed = spec.seed;
  } else {
    try {
      config = EncoderRecipe::Named(options.recipe).dataset;
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--recipe: ") + e.what());
    }
  }
  if (options.samples > 0) config.num_samples = options.samples;
  const Clock::time_point start = Clock::now();
  const CollisionDataset data = GenerateCollisionDataset(config, seed);
  const double generate_seconds = SecondsSince(start);
  const Clock::time_point write_start = Clock::now();
  SaveCollisionDatasetCsv(data, options.out);
  const double write_seconds = SecondsSince(write_start);
  std::cout << "samples " << data.size() << ", seed " << seed << "\n"
            << "positives " << data.num_positive() << " (" << Percent(data.positive_fraction())
            << ")\n"
            << "generated in " << Fixed(generate_seconds, 3) << " s, written in "
            << Fixed(write_seconds, 3) << " s to " << options.out << "\n";
}

struct TrainOptions {
  std::string data;
  std::string out;
  std::string log;
  std::string recipe = "thesis";
  int epochs = 0;  // 0: the recipe's
  int batch_size = 0;
  double learning_rate = 0.0;
  std::string schedule;
  double min_learning_rate = -1.0;
  double clip = -1.0;
  double input_scale = 0.0;
  double positive_weight = 0.0;
  std::uint64_t seed = 1;
};

// A progress bar on a terminal (redrawn at most 10 times a second), plain lines otherwise.
class Progress {
 public:
  Progress() : tty_(isatty(STDERR_FILENO) != 0), start_(Clock::now()), last_(start_) {}

  void Batch(long done, long total) {
    if (!tty_) return;
    const Clock::time_point now = Clock::now();
    if (done != total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total - done) / rate : 0.0;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kWidth - filled), '.');
    std::cerr << "\r[" << bar << "] " << done << "/" << total << " batches  " << Fixed(rate, 0)
              << " batch/s  ETA " << Fixed(eta, 1) << " s   " << std::flush;
    if (done == total) std::cerr << "\n";
  }

  void Epoch(const EpochStats& s, int epochs) {
    const double elapsed = SecondsSince(start_);
    const double eta = elapsed / s.epoch * (epochs - s.epoch);
    std::string line = "epoch ";
    line += std::to_string(s.epoch);
    line += "/";
    line += std::to_string(epochs);
    line += "  loss ";
    line += Fixed(s.train_loss, 4);
    line += "  acc ";
    line += Fixed(s.train_accuracy, 4);
    line += "  val_loss ";
    line += Fixed(s.validation_loss, 4);
    line += "  val_acc ";
    line += Fixed(s.validation_accuracy, 4);
    line += "  lr ";
    char lr[32];
    std::snprintf(lr, sizeof lr, "%.3g", s.learning_rate);
    line += lr;
    line += "  ";
    line += Fixed(s.seconds, 2);
    line += " s";
    std::cout << line << "\n" << std::flush;
    if (!tty_) {
      std::cerr << "progress: epoch " << s.epoch << "/" << epochs << ", "
                << Fixed(s.epoch / elapsed, 2) << " epoch/s, ETA " << Fixed(eta, 1) << " s\n";
    }
  }

 private:
  bool tty_;
  Clock::time_point start_;
  Clock::time_point last_;
};

void WriteLog(const std::string& path, const std::vector<EpochStats>& history) {
  CsvWriter csv({"epoch", "learning_rate", "train_loss", "train_accuracy", "validation_loss",
                 "validation_accuracy", "seconds"});
  for (const EpochStats& s : history) {
    csv.Add(s.epoch).Add(s.learning_rate).Add(s.train_loss).Add(s.train_accuracy);
    csv.Add(s.validation_loss).Add(s.validation_accuracy).Add(s.seconds);
    csv.EndRow();
  }
  csv.Save(path);
}

void PrintMetrics(const BinaryMetrics& m) {
  std::cout << "samples " << m.total() << " (positives " << m.true_positive + m.false_negative
            << ")\n"
            << "confusion matrix (rows actual, columns predicted; 1 = collision)\n"
            << "            pred_0    pred_1\n";
  char row[96];
  std::snprintf(row, sizeof row, "  actual_0 %8ld  %8ld\n  actual_1 %8ld  %8ld\n", m.true_negative,
                m.false_positive, m.false_negative, m.true_positive);
  std::cout << row << "mean_loss " << Fixed(m.mean_loss, 5) << "\n"
            << "precision " << Fixed(m.precision(), 5) << "\n"
            << "recall " << Fixed(m.recall(), 5) << "\n"
            << "specificity " << Fixed(m.specificity(), 5) << "\n"
            << "balanced_accuracy " << Fixed(m.balanced_accuracy(), 5) << "\n"
            << "accuracy " << Fixed(m.accuracy(), 5) << "\n";
}

void RunTrain(const TrainOptions& options) {
  CheckOutputDirectory("--out", options.out);
  if (!options.log.empty()) CheckOutputDirectory("--log", options.log);
  CheckDistinctFiles({{"--data", options.data}}, {{"--out", options.out}, {"--log", options.log}});
  EncoderTrainConfig config;
  try {
    config = EncoderRecipe::Named(options.recipe).training;
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--recipe: ") + e.what());
  }
  // Overrides of the recipe's fields; the defaults mean "the recipe's value".
  if (options.epochs > 0) config.epochs = options.epochs;
  if (options.batch_size > 0) config.batch_size = options.batch_size;
  if (options.learning_rate > 0.0) config.learning_rate = options.learning_rate;
  if (options.schedule == "constant") config.schedule = LearningRateSchedule::kConstant;
  if (options.schedule == "cosine") config.schedule = LearningRateSchedule::kCosine;
  if (options.min_learning_rate >= 0.0) config.min_learning_rate = options.min_learning_rate;
  if (options.clip >= 0.0) config.max_grad_norm = options.clip;
  if (options.positive_weight > 0.0) config.positive_weight = options.positive_weight;
  if (options.input_scale > 0.0) {
    config.normalization.scale.setConstant(static_cast<float>(options.input_scale));
  }
  try {
    Validate(config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  const Clock::time_point load_start = Clock::now();
  const CollisionDataset data = LoadCollisionDatasetCsv(options.data);
  std::cout << "data " << options.data << ": " << data.size() << " samples, "
            << Percent(data.positive_fraction()) << " positive, read in "
            << Fixed(SecondsSince(load_start), 3) << " s\n"
            << "recipe " << options.recipe << ": " << config.epochs << " epochs, batch "
            << config.batch_size << ", lr " << config.learning_rate
            << (config.schedule == LearningRateSchedule::kCosine ? " cosine" : " constant")
            << ", clip " << config.max_grad_norm << ", positive weight " << config.positive_weight
            << ", input scale " << config.normalization.scale(0) << ", seed " << options.seed
            << "\n";
  Progress progress;
  std::vector<EpochStats> history;
  TrainingCallbacks callbacks;
  callbacks.on_batch = [&](long done, long total) { progress.Batch(done, total); };
  callbacks.on_epoch = [&](const EpochStats& s) {
    progress.Epoch(s, config.epochs);
    history.push_back(s);
    if (!options.log.empty()) WriteLog(options.log, history);
  };
  // Ctrl-C ends the training after the epoch in progress (so at least one epoch is trained); the
  // model of the completed epochs is written (the log already holds them), then exit 130.
  const InterruptGuard interrupt;
  callbacks.stop = &InterruptGuard::flag();
  const Clock::time_point train_start = Clock::now();
  const TrainingResult result = TrainEncoder(data, config, options.seed, callbacks);
  const double train_seconds = SecondsSince(train_start);
  const auto epochs_done = static_cast<int>(result.history.size());
  result.classifier.Save(options.out);
  std::cout << "trained in " << Fixed(train_seconds, 2) << " s; model written to " << options.out
            << " (" << std::filesystem::file_size(options.out) << " bytes)\n";
  if (interrupt.requested() && epochs_done < config.epochs) {
    throw Interrupted(interrupt.signal(),
                      "encoder train: " + interrupt.signal_name() + " after " +
                          std::to_string(epochs_done) + " of " + std::to_string(config.epochs) +
                          " epochs; the model of those epochs is written to " + options.out);
  }
  if (!result.split.validation.empty()) {
    std::cout << "validation part (" << result.split.validation.size() << " samples):\n";
    PrintMetrics(EvaluateClassifier(result.classifier, data, result.split.validation));
  }
}

struct EvalOptions {
  std::string model;
  std::string data;
};

void RunEval(const EvalOptions& options) {
  EncoderClassifier classifier = [&] {
    try {
      return EncoderClassifier::Load(options.model);
    } catch (const nn::SerializationError& e) {
      throw UsageError(std::string("--model: ") + e.what());
    }
  }();
  const CollisionDataset data = LoadCollisionDatasetCsv(options.data);
  PrintMetrics(EvaluateClassifier(classifier, data));
}

}  // namespace

void RegisterEncoder(CLI::App& app) {
  auto* encoder = app.add_subcommand(
      "encoder", "The LSTM obstacle encoder (SPEC §6): collision dataset, training, evaluation");
  encoder->require_subcommand(1);

  auto dataset = std::make_shared<DatasetOptions>();
  auto* d = encoder->add_subcommand(
      "dataset",
      "Draw the collision dataset with the env's edge sensor and write it as CSV "
      "(o0_dx,o0_dy,o0_d,...,o9_d,label)");
  CLI::Option* recipe = d->add_option("--recipe", dataset->recipe,
                                      "thesis (20,000 samples, default) or large (200,000)");
  d->add_option("--config", dataset->config,
                "encoder dataset file or built-in name (scenarios/encoder_dataset.yaml; "
                "docs/scenarios.md) instead of --recipe")
      ->excludes(recipe);
  d->add_option("--samples", dataset->samples,
                "Number of samples (default: the recipe's or the file's)")
      ->check(CLI::Range(1, 100000000));
  CLI::Option* seed = d->add_option("--seed", dataset->seed,
                                    "Seed of the std::mt19937_64 (default 1, or the file's)");
  d->add_option("--out", dataset->out, "CSV file to write (atomically)")->required();
  d->callback([dataset, seed] {
    dataset->seed_given = seed->count() > 0;
    RunDataset(*dataset);
  });

  auto train = std::make_shared<TrainOptions>();
  auto* t = encoder->add_subcommand(
      "train", "Train the encoder as a collision classifier on a dataset CSV and save the model");
  t->add_option("--data", train->data, "Dataset CSV (rlnav encoder dataset layout)")->required();
  t->add_option("--out", train->out, "Model file to write (.rlnn, atomically)")->required();
  t->add_option("--recipe", train->recipe,
                "thesis (Table 4.5, default) or large (the same training; docs/encoder.md)");
  t->add_option("--epochs", train->epochs, "Epochs (default: the recipe's)")
      ->check(CLI::Range(1, 100000));
  t->add_option("--batch-size", train->batch_size, "Samples per Adam step (default: the recipe's)")
      ->check(CLI::Range(1, 1000000));
  t->add_option("--learning-rate", train->learning_rate, "Adam step size (default: the recipe's)")
      ->check(CLI::PositiveNumber);
  t->add_option("--schedule", train->schedule, "Learning-rate schedule: constant or cosine")
      ->check(CLI::IsMember({"constant", "cosine"}));
  t->add_option("--min-learning-rate", train->min_learning_rate, "Floor of the cosine schedule")
      ->check(CLI::NonNegativeNumber);
  t->add_option("--clip", train->clip, "Global gradient-norm clip, 0 = off")
      ->check(CLI::NonNegativeNumber);
  t->add_option("--positive-weight", train->positive_weight,
                "Weight of the collision class in the loss (default: the recipe's)")
      ->check(CLI::PositiveNumber);
  t->add_option("--input-scale", train->input_scale,
                "Multiply every input by this before the LSTM (1/m; saved in the model)")
      ->check(CLI::PositiveNumber);
  t->add_option("--seed", train->seed, "Seed of the split, weights and shuffles (default 1)");
  t->add_option("--log", train->log, "Per-epoch CSV log to write");
  t->callback([train] { RunTrain(*train); });

  auto eval = std::make_shared<EvalOptions>();
  auto* e = encoder->add_subcommand(
      "eval", "Score a model on every sample of a dataset CSV; the last line is the accuracy");
  e->add_option("--model", eval->model, "Model file (.rlnn)")->required();
  e->add_option("--data", eval->data, "Dataset CSV")->required();
  e->callback([eval] { RunEval(*eval); });
}

}  // namespace rlnav::tools
