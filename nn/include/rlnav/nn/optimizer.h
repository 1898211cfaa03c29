#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rlnav/nn/types.h"

namespace rlnav::nn {

/// Adam hyper-parameters (Kingma & Ba 2015, Algorithm 1).
struct AdamConfig {
  /// Step size α (dimensionless; spec §6/§7: 1e-3 critic and encoder, 1e-4 actor).
  double learning_rate = 1e-3;
  /// Decay of the first-moment estimate β₁.
  double beta1 = 0.9;
  /// Decay of the second-moment estimate β₂.
  double beta2 = 0.999;
  /// ε added to sqrt(v̂) in the denominator.
  double epsilon = 1e-8;
};

/// Adam over a fixed list of parameters. Step k (1-based) does, element-wise:
///   m ← β₁ m + (1 − β₁) g,  v ← β₂ v + (1 − β₂) g²,
///   θ ← θ − α (m / (1 − β₁ᵏ)) / (sqrt(v / (1 − β₂ᵏ)) + ε).
/// Keeps pointers to the parameters: the network must outlive the optimiser and not be re-built.
template <typename T>
class Adam {
 public:
  /// Moments start at 0. Throws std::invalid_argument on a non-positive learning rate or ε, or a
  /// β outside [0, 1).
  Adam(std::span<Parameter<T>* const> params, AdamConfig config = {});

  /// One update from the current gradients (which it does not clear).
  void Step();

  /// Number of Step calls so far.
  std::int64_t step_count() const { return step_; }
  /// The hyper-parameters.
  const AdamConfig& config() const { return config_; }
  /// Changes α (e.g. for a schedule); the moments are kept.
  void set_learning_rate(double learning_rate);

  /// First-moment estimates m, one per parameter in the constructor's order, same shapes.
  std::span<const Matrix<T>> first_moments() const { return m_; }
  /// Second-moment estimates v, one per parameter in the constructor's order, same shapes.
  std::span<const Matrix<T>> second_moments() const { return v_; }
  /// Restores a saved state (checkpoint resume): the step count k and both moment lists, so the
  /// next Step equals the one the saved optimiser would have taken. Throws std::invalid_argument,
  /// leaving the state unchanged, if `step` is negative or a list's length or a shape differs.
  void RestoreState(std::int64_t step, std::span<const Matrix<T>> first,
                    std::span<const Matrix<T>> second);

 private:
  AdamConfig config_;
  std::vector<Parameter<T>*> params_;
  std::vector<Matrix<T>> m_;
  std::vector<Matrix<T>> v_;
  std::int64_t step_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace rlnav::nn
