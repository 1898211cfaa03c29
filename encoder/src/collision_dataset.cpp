#include "rlnav/encoder/collision_dataset.h"

#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "rlnav/env/schema.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/text.h"
#include "rlnav/nn/init.h"

namespace rlnav {
namespace {

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * nn::UniformUnit(rng);
}

// Number of rollout steps: horizon / dt, which Validate requires to be (close to) an integer.
long RolloutSteps(const CollisionDatasetConfig& c) {
  return std::lround(c.horizon / c.rollout_dt);
}

}  // namespace

void Validate(const CollisionDatasetConfig& c) {
  ValidateConfig(c, "CollisionDatasetConfig.");
}

int CollisionDataset::num_positive() const {
  int n = 0;
  for (std::uint8_t y : labels)
    n += y;
  return n;
}

double CollisionDataset::positive_fraction() const {
  return labels.empty() ? 0.0 : static_cast<double>(num_positive()) / size();
}

EdgeMatrix CollisionDataset::Sample(int i) const {
  EdgeMatrix m(rows, 3);
  for (int r = 0; r < rows; ++r) {
    for (int k = 0; k < 3; ++k)
      m(r, k) = inputs(i, 3 * r + k);
  }
  return m;
}

CollisionDataset CollisionDataset::Subset(std::span<const int> indices) const {
  CollisionDataset out;
  out.rows = rows;
  out.inputs.resize(static_cast<Eigen::Index>(indices.size()), inputs.cols());
  out.labels.resize(indices.size());
  for (std::size_t j = 0; j < indices.size(); ++j) {
    out.inputs.row(static_cast<Eigen::Index>(j)) = inputs.row(indices[j]);
    out.labels[j] = labels[static_cast<std::size_t>(indices[j])];
  }
  return out;
}

bool RolloutCollides(const CollisionDatasetConfig& config, const Pose2& pose,
                     std::span<const ObstacleGeometry> obstacles) {
  const long steps = RolloutSteps(config);
  const Eigen::Vector2d start(pose.x, pose.y);
  const Eigen::Vector2d heading(std::cos(pose.theta), std::sin(pose.theta));
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * config.rollout_dt;
    const Eigen::Vector2d p = start + (config.v_sim * t) * heading;
    for (const ObstacleGeometry& o : obstacles) {
      const double reach = config.d_safe + o.radius;  // Eq. 3.12
      if ((p - o.center).squaredNorm() <= reach * reach) return true;
    }
  }
  return false;
}

CollisionDataset GenerateCollisionDataset(const CollisionDatasetConfig& config,
                                          std::uint64_t seed) {
  Validate(config);
  std::mt19937_64 rng(seed);
  const int rows = config.sensor.max_rows;
  const double half = 0.5 * config.workspace_size;
  CollisionDataset data;
  data.rows = rows;
  data.inputs.resize(config.num_samples, 3 * rows);
  data.labels.resize(static_cast<std::size_t>(config.num_samples));

  EdgeSensor sensor(config.sensor, config.robot_radius);
  EdgeReading reading;
  std::vector<ObstacleGeometry> obstacles;
  obstacles.reserve(static_cast<std::size_t>(config.max_obstacles));
  const auto count_span = static_cast<std::uint64_t>(config.max_obstacles - config.min_obstacles);
  for (int i = 0; i < config.num_samples; ++i) {
    Pose2 pose;
    pose.x = Uniform(rng, -half, half);
    pose.y = Uniform(rng, -half, half);
    pose.theta = Uniform(rng, -std::numbers::pi, std::numbers::pi);
    const Eigen::Vector2d robot(pose.x, pose.y);
    const int count =
        config.min_obstacles + static_cast<int>(internal::UniformIndex(rng, count_span + 1));
    obstacles.clear();
    for (int j = 0; j < count; ++j) {
      ObstacleGeometry o;
      o.shape = ObstacleShape::kCircle;
      o.radius = Uniform(rng, config.min_radius, config.max_radius);
      do {
        o.center = Eigen::Vector2d(Uniform(rng, -half, half), Uniform(rng, -half, half));
      } while ((o.center - robot).norm() < o.radius + config.robot_radius);
      obstacles.push_back(o);
    }
    sensor.SetObstacles(obstacles);
    sensor.Sense(pose, &reading);
    for (int r = 0; r < rows; ++r) {
      for (int k = 0; k < 3; ++k)
        data.inputs(i, 3 * r + k) = reading.rows(r, k);
    }
    data.labels[static_cast<std::size_t>(i)] = RolloutCollides(config, pose, obstacles) ? 1 : 0;
  }
  return data;
}

std::vector<std::string> CollisionDatasetColumns(int rows) {
  std::vector<std::string> columns;
  columns.reserve(static_cast<std::size_t>(3 * rows + 1));
  for (int r = 0; r < rows; ++r) {
    std::string o = "o";
    o += std::to_string(r);
    for (const char* suffix : {"_dx", "_dy", "_d"}) {
      std::string name = o;
      name += suffix;
      columns.push_back(std::move(name));
    }
  }
  columns.emplace_back("label");
  return columns;
}

void SaveCollisionDatasetCsv(const CollisionDataset& data, const std::filesystem::path& path) {
  CsvWriter csv(CollisionDatasetColumns(data.rows));
  for (int i = 0; i < data.size(); ++i) {
    for (Eigen::Index k = 0; k < data.inputs.cols(); ++k)
      csv.Add(data.inputs(i, k));
    csv.Add(static_cast<long>(data.labels[static_cast<std::size_t>(i)]));
    csv.EndRow();
  }
  csv.Save(path);
}

CollisionDataset LoadCollisionDatasetCsv(const std::filesystem::path& path, int rows) {
  if (rows < 1) throw std::invalid_argument("LoadCollisionDatasetCsv: rows must be >= 1");
  CsvReader csv = CsvReader::Load(path);
  const std::vector<std::string> names = CollisionDatasetColumns(rows);
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  csv.CheckColumns(allowed);
  std::vector<int> column(names.size());
  for (std::size_t k = 0; k < names.size(); ++k)
    column[k] = csv.RequireColumn(names[k]);
  const std::size_t num_inputs = names.size() - 1;
  const int label_column = column.back();

  std::vector<double> values;
  CollisionDataset data;
  data.rows = rows;
  while (csv.Next()) {
    for (std::size_t k = 0; k < num_inputs; ++k)
      values.push_back(csv.FiniteDouble(column[k]));
    const long label = csv.Integer(label_column);
    if (label != 0 && label != 1) {
      csv.Fail(label_column, "expected 0 or 1, got " + std::to_string(label));
    }
    data.labels.push_back(static_cast<std::uint8_t>(label));
  }
  if (data.labels.empty()) csv.FailRow("expected at least one data row, the file has none");
  data.inputs = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<Eigen::Index>(data.labels.size()),
      static_cast<Eigen::Index>(num_inputs));
  return data;
}

DatasetSplit SplitDataset(int size, double train_fraction, std::uint64_t seed) {
  if (size < 0) throw std::invalid_argument("SplitDataset: size must be >= 0");
  if (!(train_fraction >= 0.0 && train_fraction <= 1.0)) {
    throw std::invalid_argument("SplitDataset: train_fraction must be in [0, 1], got " +
                                FormatCsvDouble(train_fraction));
  }
  std::vector<int> order(static_cast<std::size_t>(size));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  for (int i = size - 1; i > 0; --i) {
    const auto j = static_cast<int>(internal::UniformIndex(rng, static_cast<std::uint64_t>(i) + 1));
    std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(j)]);
  }
  const auto num_train = static_cast<std::size_t>(std::llround(train_fraction * size));
  DatasetSplit split;
  split.train.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(num_train));
  split.validation.assign(order.begin() + static_cast<std::ptrdiff_t>(num_train), order.end());
  return split;
}

namespace internal {
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n) {
  // Reject the lowest 2^64 mod n outputs so that r mod n is exactly uniform.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return r % n;
  }
}
}  // namespace internal

}  // namespace rlnav
