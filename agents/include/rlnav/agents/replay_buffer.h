// Experience replay (Table 4.3: 1e6 transitions), preallocated float storage.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

#include "rlnav/io/archive.h"
#include "rlnav/nn/types.h"

namespace rlnav::agents {

/// A minibatch of transitions, column b is transition b. Buffers keep their size between
/// samples, so sampling the same batch size again does not allocate.
struct Batch {
  nn::Matrix<float> observations;       ///< (obs_dim x B) s
  nn::Matrix<float> actions;            ///< (act_dim x B) a in [-1, 1]
  nn::Matrix<float> rewards;            ///< (1 x B) r
  nn::Matrix<float> next_observations;  ///< (obs_dim x B) s'
  nn::Matrix<float> terminals;          ///< (1 x B) 1 if s' is terminal (no bootstrap), else 0
  /// (1 x B) env steps m from s to s' (n-step returns: r is then the discounted sum of m
  /// rewards and the bootstrap is discounted by gamma^m); empty or all 1 for one-step returns.
  nn::Matrix<float> steps;

  int size() const { return static_cast<int>(rewards.cols()); }
};

/// Ring buffer of (s, a, r, s', terminal) in float, all memory allocated in the constructor.
/// When full, the oldest transition is overwritten.
class ReplayBuffer {
 public:
  /// Throws std::invalid_argument if a dimension or the capacity is < 1.
  ReplayBuffer(int observation_dim, int action_dim, std::int64_t capacity = 1'000'000);

  /// Stores one transition (doubles are rounded to float). `terminal` is the env's
  /// `terminated` (not `truncated`: time limits still bootstrap); `steps` >= 1 is the number of
  /// env steps it spans (n-step returns).
  void Add(const Eigen::Ref<const Eigen::VectorXd>& observation,
           const Eigen::Ref<const Eigen::VectorXd>& action, double reward,
           const Eigen::Ref<const Eigen::VectorXd>& next_observation, bool terminal, int steps = 1);

  /// Fills `out` with `batch_size` transitions drawn uniformly with replacement. Throws
  /// std::logic_error if the buffer is empty.
  void Sample(int batch_size, std::mt19937_64& rng, Batch* out) const;

  std::int64_t size() const { return size_; }
  std::int64_t capacity() const { return capacity_; }
  int observation_dim() const { return observation_dim_; }
  int action_dim() const { return action_dim_; }

  /// Transition i (0 = oldest stored) into `out` as a batch of one (for tests and inspection).
  void Get(std::int64_t i, Batch* out) const;

  /// Stores the filled part under "<prefix>/..." (checkpoints).
  void Save(std::string_view prefix, ArchiveWriter& out) const;
  /// Restores what Save wrote; dimensions must match and size must fit the capacity.
  void Load(std::string_view prefix, const ArchiveReader& in);

 private:
  int observation_dim_;
  int action_dim_;
  std::int64_t capacity_;
  std::int64_t size_ = 0;
  std::int64_t next_ = 0;  // slot the next Add writes
  nn::Matrix<float> observations_;
  nn::Matrix<float> actions_;
  nn::Matrix<float> rewards_;
  nn::Matrix<float> next_observations_;
  nn::Matrix<float> terminals_;
  nn::Matrix<float> steps_;
};

}  // namespace rlnav::agents
