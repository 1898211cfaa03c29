#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rlnav/render/training_log.h"

namespace rlnav::render {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char ch : line) {
    if (ch == ',') {
      cells.emplace_back();
    } else if (ch != '\r') {
      cells.back().push_back(ch);
    }
  }
  for (auto& c : cells) {
    const auto b = c.find_first_not_of(" \t");
    const auto e = c.find_last_not_of(" \t");
    c = b == std::string::npos ? std::string() : c.substr(b, e - b + 1);
  }
  return cells;
}

}  // namespace

TrainingLog ReadTrainingLogCsv(const std::filesystem::path& path, double threshold,
                               const std::string& title) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open training log '" + path.string() + "'");
  std::string line;
  if (!std::getline(in, line)) {
    throw std::invalid_argument("training log '" + path.string() + "' is empty (no header)");
  }
  const std::vector<std::string> header = SplitCsv(line);
  const char* const names[] = {"episode", "reward", "running_average", "eval_score", "q0"};
  std::size_t col[5];
  for (int k = 0; k < 5; ++k) {
    col[k] = std::numeric_limits<std::size_t>::max();
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == names[k]) col[k] = i;
    }
    if (col[k] == std::numeric_limits<std::size_t>::max()) {
      throw std::invalid_argument(path.string() + ":1: header lacks column '" + names[k] + "'");
    }
  }
  TrainingLog log;
  log.title = title;
  log.threshold = threshold;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    double v[5];
    for (int k = 0; k < 5; ++k) {
      const std::string where =
          path.string() + ":" + std::to_string(line_no) + ": column '" + names[k] + "'";
      if (col[k] >= cells.size()) {
        throw std::invalid_argument(where + " missing (row has " + std::to_string(cells.size()) +
                                    " cells)");
      }
      const std::string& c = cells[col[k]];
      if (c.empty()) {
        v[k] = std::numeric_limits<double>::quiet_NaN();
      } else {
        const auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), v[k]);
        if (ec != std::errc() || ptr != c.data() + c.size()) {
          throw std::invalid_argument(where + ": '" + c + "' is not a number");
        }
      }
      if (k < 2 && !std::isfinite(v[k])) {
        throw std::invalid_argument(where + " must hold a finite number, got '" + c + "'");
      }
    }
    log.episodes.push_back({v[0], v[1], v[2], v[3], v[4]});
  }
  if (log.episodes.empty()) {
    throw std::invalid_argument("training log '" + path.string() + "' has a header but no rows");
  }
  return log;
}

}  // namespace rlnav::render
