#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rlnav::render {

/// One logged training episode (SPEC section 7).
struct TrainingEpisode {
  double episode = 0.0;          ///< Episode number (1-based as logged).
  double reward = 0.0;           ///< Total reward of the episode.
  double running_average = 0.0;  ///< Running average of the reward; NaN if not logged.
  double eval_score = 0.0;       ///< Mean deterministic evaluation score; NaN where none was run.
  double q0 = 0.0;  ///< Critic estimate at the first state and action; NaN if not logged.
};

/// A training curve (Fig. 5.1-5.3, 5.7, 5.11).
struct TrainingLog {
  std::string title;                      ///< Figure title; empty for none.
  std::vector<TrainingEpisode> episodes;  ///< Rows in episode order; at least one.
  double threshold = 0.0;                 ///< Stopping threshold drawn dashed; NaN for none.
  int running_average_window = 100;  ///< Window of the running average, episodes (legend only).
};

/// Reads a training log CSV with a header naming at least the columns
/// `episode,reward,running_average,eval_score,q0` in any order (others, such as `steps`, are
/// ignored). An empty cell is NaN. `threshold` and `title` are copied into the result. Throws
/// std::invalid_argument naming the path, line and column of a missing column or a malformed
/// number.
TrainingLog ReadTrainingLogCsv(const std::filesystem::path& path, double threshold,
                               const std::string& title = {});

}  // namespace rlnav::render
