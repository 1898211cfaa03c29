// The collision-risk dataset the obstacle encoder is trained on (SPEC §6, Section 4.4.1,
// Table 4.5): random robot poses among random circles, each sample the §4 edge matrix built by the
// env's own EdgeSensor and a label from a straight-line rollout (Eq. 3.12).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/config.h"
#include "rlnav/env/edge_sensor.h"

namespace rlnav {

/// How the dataset is drawn and labelled. Defaults: SPEC §6 / Table 4.5.
struct CollisionDatasetConfig {
  int num_samples = 20000;       ///< samples to draw (>= 1)
  double workspace_size = 10.0;  ///< m, side of the square workspace centred on the origin
  int min_obstacles = 1;         ///< obstacles per sample, drawn uniformly in [min, max]
  int max_obstacles = 10;        ///< (<= sensor.max_rows, so every obstacle is a row)
  double min_radius = 0.2;       ///< m, obstacle radius drawn uniformly in [min, max]
  double max_radius = 0.8;       ///< m
  double robot_radius = 0.10;    ///< m, centres closer than r + robot_radius are redrawn
  double v_sim = 0.5;            ///< m/s, rollout speed along the heading, omega = 0
  double horizon = 2.0;          ///< s, rollout length
  double rollout_dt = 0.05;      ///< s, rollout step (the horizon is a multiple of it)
  double d_safe = 0.25;          ///< m, safety margin of Eq. 3.12
  SensorConfig sensor;           ///< the §4 sensor (10 rows, pad distance 10 m)

  /// The schema (rlnav/env/schema.h): an encoder dataset file's `dataset:` keys, their ranges and
  /// the rules across them (docs/scenarios.md, "Encoder dataset files").
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("num_samples", &num_samples, IntRange::AtLeast(1));
    a->Visit("workspace_size", &workspace_size, Range::Positive());
    a->Visit("min_obstacles", &min_obstacles, IntRange::AtLeast(0));
    a->Visit("max_obstacles", &max_obstacles, IntRange::AtLeast(0));
    a->Rule("max_obstacles", max_obstacles >= min_obstacles,
            ">= min_obstacles (" + std::to_string(min_obstacles) + ")",
            static_cast<double>(max_obstacles));
    a->Visit("min_radius", &min_radius, Range::Positive());
    a->Visit("max_radius", &max_radius, Range::Positive());
    a->Rule("max_radius", max_radius >= min_radius, ">= min_radius", max_radius);
    a->Visit("robot_radius", &robot_radius, Range::Positive());
    // A circle must fit beside the robot somewhere, or redrawing its centre would never end.
    a->Rule("max_radius", max_radius + robot_radius < 0.5 * workspace_size,
            "< workspace_size / 2 - robot_radius", max_radius);
    a->Visit("v_sim", &v_sim, Range::NonNegative());
    a->Visit("horizon", &horizon, Range::NonNegative());
    a->Visit("rollout_dt", &rollout_dt, Range::Positive());
    const auto is_multiple = [this] {
      const double steps = horizon / rollout_dt;
      return std::abs(steps - std::round(steps)) <= 1e-9 * std::max(1.0, steps);
    };
    a->Rule("horizon", rollout_dt > 0.0 && is_multiple(), "a multiple of rollout_dt", horizon);
    a->Visit("d_safe", &d_safe, Range::NonNegative());
    a->VisitPart("sensor", &sensor);
    // Every obstacle is a row of the reading.
    a->Rule("max_obstacles", max_obstacles <= sensor.max_rows,
            "<= sensor.max_rows (" + std::to_string(sensor.max_rows) + ")",
            static_cast<double>(max_obstacles));
  }
};

/// Throws std::invalid_argument naming the first field out of range.
void Validate(const CollisionDatasetConfig& config);

/// Labelled samples. Sample i is row i of `inputs`: the (rows x 3) edge matrix flattened row-major,
/// [o0_dx, o0_dy, o0_d, o1_dx, ..., o9_d] in metres (nearest obstacle last, padding first), and
/// labels[i] is 1 if the straight-line rollout collides, else 0.
struct CollisionDataset {
  int rows = 10;  ///< edge-matrix rows per sample (N_max)
  /// (size() x 3*rows), row-major so that one sample is contiguous.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> inputs;
  std::vector<std::uint8_t> labels;  ///< size() values in {0, 1}

  int size() const { return static_cast<int>(labels.size()); }
  /// Number of label-1 samples.
  int num_positive() const;
  /// num_positive() / size(), 0 when empty.
  double positive_fraction() const;
  /// Sample i as an edge matrix, (rows x 3).
  EdgeMatrix Sample(int i) const;
  /// The samples at `indices`, in that order.
  CollisionDataset Subset(std::span<const int> indices) const;
};

/// Eq. 3.12 on a straight-line rollout: true if a robot centred at `pose` moving at v_sim along its
/// heading with omega = 0 comes, at any of the times 0, dt, ..., horizon, within d_safe + r of the
/// centre of any circle in `obstacles` (circles only; the other fields are ignored).
bool RolloutCollides(const CollisionDatasetConfig& config, const Pose2& pose,
                     std::span<const ObstacleGeometry> obstacles);

/// Draws config.num_samples samples from a std::mt19937_64 seeded with `seed` (same seed, same
/// dataset, bit for bit, with every standard library). Per sample: pose uniform in the workspace
/// with heading uniform in [-pi, pi); obstacle count uniform; per obstacle the radius, then the
/// centre uniform in the workspace, redrawn while it overlaps the robot disc.
CollisionDataset GenerateCollisionDataset(const CollisionDatasetConfig& config, std::uint64_t seed);

/// The CSV header for `rows` edge rows: o0_dx,o0_dy,o0_d,...,o<rows-1>_d,label.
std::vector<std::string> CollisionDatasetColumns(int rows);

/// Writes `data` as CSV (header CollisionDatasetColumns, values that parse back to the same
/// doubles) atomically through CsvWriter. Throws std::system_error on I/O failure.
void SaveCollisionDatasetCsv(const CollisionDataset& data, const std::filesystem::path& path);

/// Reads a CSV of that layout written by anyone: the columns may come in any order but must be
/// exactly o0_dx..o<rows-1>_d and label; every input must be a finite number, every label 0 or 1,
/// and each row's d values must be non-increasing (nearest last). Throws InputError
/// "<file>:<line>: <column>: <detail>" for the first problem, or for a file without data rows.
CollisionDataset LoadCollisionDatasetCsv(const std::filesystem::path& path, int rows = 10);

/// Splits sample indices 0..size-1 into a training and a validation part: a Fisher-Yates
/// permutation from std::mt19937_64(seed), the first round(train_fraction * size) training.
struct DatasetSplit {
  std::vector<int> train;
  std::vector<int> validation;
};
DatasetSplit SplitDataset(int size, double train_fraction, std::uint64_t seed);

namespace internal {
/// Uniform integer in [0, n) from one or more draws of `rng` (rejection sampling on the top bits),
/// the same on every standard library (std::uniform_int_distribution is not). n >= 1.
std::uint64_t UniformIndex(std::mt19937_64& rng, std::uint64_t n);
}  // namespace internal

}  // namespace rlnav
