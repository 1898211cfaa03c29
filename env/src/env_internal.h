// Pieces shared by the gym environments (not installed).
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/edge_sensor.h"
#include "rlnav/env/gym.h"

namespace rlnav::internal {

/// Seed of an env's RNG before its first seeded reset.
constexpr std::uint64_t kDefaultSeed = 0x5eed5eedULL;
/// Attempts to draw a valid start before giving up with std::runtime_error.
constexpr int kMaxStartAttempts = 10000;

/// Throws std::invalid_argument unless `action` has `dim` finite values; returns it clipped to
/// [-1, 1].
Eigen::Vector2d CheckedAction(const Eigen::Ref<const Eigen::VectorXd>& action, const char* env);

/// Uniform point in the disc of `radius` around the origin.
Eigen::Vector2d SampleDisc(std::mt19937_64& rng, double radius);
/// Uniform angle in [-pi, pi).
double SampleAngle(std::mt19937_64& rng);
double SampleUniform(std::mt19937_64& rng, double lo, double hi);

/// Eq. 4.16: gain exp(-d^2 / 2 sigma^2) within `range`, else 0.
inline double Proximity(double d_min, double gain, double sigma, double range) {
  return d_min <= range ? gain * std::exp(-d_min * d_min / (2.0 * sigma * sigma)) : 0.0;
}

/// Copies `base` with every obstacle's start centre shifted by U(-jitter, jitter) per axis
/// (bouncing obstacles are kept inside their bounds).
void JitterObstacles(const std::vector<ObstacleConfig>& base, double jitter,
                     const WorkspaceConfig& workspace, std::mt19937_64& rng,
                     std::vector<ObstacleConfig>* out);

/// Sets `sensor`'s obstacles to `obstacles` at t = 0.
void PlaceObstacles(const std::vector<ObstacleConfig>& obstacles, EdgeSensor* sensor);

/// Smallest edge distance from `p` to the sensor's obstacles (+inf if none).
double Clearance(const EdgeSensor& sensor, const Eigen::Vector2d& p);

/// Fills `info` with the term names and a zeroed term vector.
void InitInfo(std::span<const std::string> names, Info* info);

/// A box of size n with every bound infinite, except the ranges listed (index, lo, hi).
Box ObservationBox(int n, std::initializer_list<std::tuple<int, double, double>> bounded);

}  // namespace rlnav::internal
