// The training log (train_log.csv, SPEC section 7): one row per training episode. The row and its
// columns are defined here once, for the trainer that writes the CSV and keeps the rows in its
// checkpoints, and for the plots that read it back (render's training curves).
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rlnav {

/// One row of the training log.
struct TrainingLogRow {
  long episode = 0;              ///< 1-based
  long steps = 0;                ///< control steps of the episode
  double reward = 0.0;           ///< total reward
  double running_average = 0.0;  ///< mean reward of the last average_window episodes
  double eval_score = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no evaluation
  double q0 = 0.0;  ///< Q_1(s_0, a_0) at the episode's first step
  double critic_loss = std::numeric_limits<double>::quiet_NaN();  ///< mean over the updates
  double actor_loss = std::numeric_limits<double>::quiet_NaN();   ///< mean over actor updates
  double alpha = std::numeric_limits<double>::quiet_NaN();        ///< SAC alpha at the end
  double wall_time = 0.0;  ///< s of training so far, including earlier sessions of a resumed run
};

/// One column of the training log.
struct TrainingLogColumn {
  std::string_view name;
  std::variant<long TrainingLogRow::*, double TrainingLogRow::*> member;
  /// A reader needs it (the plots draw it); the others may be absent (NaN, or 0 for steps).
  bool required;
};

/// The columns in file order. The CSV writes them in this order; a checkpoint stores the rows as
/// doubles in this order (FlattenTrainingLog).
inline constexpr std::array<TrainingLogColumn, 10> kTrainingLogColumns{{
    {"episode", &TrainingLogRow::episode, true},
    {"steps", &TrainingLogRow::steps, false},
    {"reward", &TrainingLogRow::reward, true},
    {"running_average", &TrainingLogRow::running_average, true},
    {"eval_score", &TrainingLogRow::eval_score, true},
    {"q0", &TrainingLogRow::q0, true},
    {"critic_loss", &TrainingLogRow::critic_loss, false},
    {"actor_loss", &TrainingLogRow::actor_loss, false},
    {"alpha", &TrainingLogRow::alpha, false},
    {"wall_time", &TrainingLogRow::wall_time, false},
}};

/// The CSV text: a header of every column, one line per row; integers in decimal, doubles as
/// FormatCsvDouble, NaN as an empty cell.
std::string FormatTrainingLogCsv(std::span<const TrainingLogRow> rows);

/// Writes FormatTrainingLogCsv(rows) to `path` atomically.
void SaveTrainingLogCsv(std::span<const TrainingLogRow> rows, const std::filesystem::path& path);

/// Reads a training log: a header naming at least the required columns (episode, reward,
/// running_average, eval_score, q0) in any order; other columns of kTrainingLogColumns are read
/// when present, unknown ones are ignored. An empty cell is NaN; `episode` must be an integer and
/// `reward` finite. Throws InputError naming the file, line and column, also for a log without
/// rows.
std::vector<TrainingLogRow> LoadTrainingLogCsv(const std::filesystem::path& path);

/// The rows as doubles, kTrainingLogColumns.size() per row in column order (integers converted
/// exactly), and back. UnflattenTrainingLog throws std::invalid_argument unless the count is a
/// multiple of the row width.
std::vector<double> FlattenTrainingLog(std::span<const TrainingLogRow> rows);
std::vector<TrainingLogRow> UnflattenTrainingLog(std::span<const double> values);

}  // namespace rlnav
