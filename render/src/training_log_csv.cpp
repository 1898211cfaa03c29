#include "rlnav/render/training_log.h"

namespace rlnav::render {

TrainingLog ReadTrainingLogCsv(const std::filesystem::path& path, double threshold,
                               const std::string& title) {
  TrainingLog log;
  log.title = title;
  log.threshold = threshold;
  log.episodes = LoadTrainingLogCsv(path);
  return log;
}

}  // namespace rlnav::render
