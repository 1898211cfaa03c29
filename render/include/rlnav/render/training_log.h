#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "rlnav/io/training_log.h"

namespace rlnav::render {

/// A training curve (Fig. 5.1-5.3, 5.7, 5.11).
struct TrainingLog {
  std::string title;                     ///< Figure title; empty for none.
  std::vector<TrainingLogRow> episodes;  ///< Rows in episode order; at least one.
  double threshold = 0.0;                ///< Stopping threshold drawn dashed; NaN for none.
  int running_average_window = 100;      ///< Window of the running average, episodes (legend only).
};

/// Reads a training log CSV (LoadTrainingLogCsv: at least the columns
/// `episode,reward,running_average,eval_score,q0` in any order, an empty cell is NaN).
/// `threshold` and `title` are copied into the result. Throws InputError (a
/// std::invalid_argument) naming the path, line and column of a missing column or a malformed
/// number.
TrainingLog ReadTrainingLogCsv(const std::filesystem::path& path, double threshold,
                               const std::string& title = {});

}  // namespace rlnav::render
