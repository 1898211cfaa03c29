#pragma once

// Finite-difference gradient checks shared by the nn tests. Everything runs in double: central
// differences with step 1e-6 have truncation error O(h²) ≈ 1e-12 and rounding error ≈ 1e-10, so a
// relative tolerance of 1e-6 separates a correct gradient from a wrong one by orders of magnitude.

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "rlnav/nn/init.h"
#include "rlnav/nn/layer.h"
#include "rlnav/nn/sequential.h"

namespace rlnav::nn::testing {

inline constexpr double kStep = 1e-6;
inline constexpr double kTolerance = 1e-6;

/// (rows x cols) with entries U(-1, 1).
inline Matrix<double> RandomMatrix(Index rows, Index cols, std::mt19937_64& rng) {
  Matrix<double> m(rows, cols);
  FillUniform(m, 1.0, rng);
  return m;
}

/// |a - n| <= tol * max(1, |a|, |n|).
inline ::testing::AssertionResult Close(double analytic, double numeric, double tol,
                                        const std::string& what) {
  const double scale = std::max({1.0, std::abs(analytic), std::abs(numeric)});
  if (std::abs(analytic - numeric) <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << what << ": analytic " << analytic << " vs numeric " << numeric;
}

/// Central difference of `loss` w.r.t. *entry.
inline double NumericDerivative(const std::function<double()>& loss, double* entry) {
  const double saved = *entry;
  *entry = saved + kStep;
  const double plus = loss();
  *entry = saved - kStep;
  const double minus = loss();
  *entry = saved;
  return (plus - minus) / (2.0 * kStep);
}

/// Checks dL/dx and dL/dθ of a single layer for L = Σ w ⊙ layer(x), with w fixed random weights
/// (so dL/dy = w). `stride` > 1 checks every stride-th parameter entry only (large layers).
inline void CheckLayerGradients(Layer<double>& layer, Matrix<double> x, std::mt19937_64& rng,
                                Index stride = 1) {
  LayerCache<double> cache;
  Matrix<double> y;
  layer.Forward(x, y, cache);
  const Matrix<double> w = RandomMatrix(y.rows(), y.cols(), rng);
  for (Parameter<double>& p : layer.parameters())
    p.grad.setZero();
  Matrix<double> dx;
  layer.Backward(x, y, w, dx, cache);
  ASSERT_EQ(dx.rows(), x.rows());
  ASSERT_EQ(dx.cols(), x.cols());

  auto loss = [&] {
    LayerCache<double> c;
    Matrix<double> out;
    layer.Forward(x, out, c);
    return (out.array() * w.array()).sum();
  };
  for (Index k = 0; k < x.size(); ++k) {
    EXPECT_TRUE(Close(dx.data()[k], NumericDerivative(loss, x.data() + k), kTolerance,
                      "dx[" + std::to_string(k) + "]"));
  }
  for (Parameter<double>& p : layer.parameters()) {
    for (Index k = 0; k < p.value.size(); k += stride) {
      EXPECT_TRUE(Close(p.grad.data()[k], NumericDerivative(loss, p.value.data() + k), kTolerance,
                        p.name + "[" + std::to_string(k) + "]"));
    }
  }
}

/// Checks dL/dx and dL/dθ of a network for a scalar loss L(net(x)) given as `loss_fn(y, &dy)`,
/// which returns L and writes dL/dy.
inline void CheckNetworkGradients(
    Sequential<double>& net, Matrix<double> x,
    const std::function<double(const Matrix<double>&, Matrix<double>*)>& loss_fn,
    Index stride = 1) {
  typename Sequential<double>::Workspace ws;
  const Matrix<double>& y = net.Forward(x, ws);
  Matrix<double> dy;
  loss_fn(y, &dy);
  net.ZeroGrad();
  const Matrix<double> dx = net.Backward(dy, ws);

  auto loss = [&] {
    typename Sequential<double>::Workspace w;
    return loss_fn(net.Forward(x, w), nullptr);
  };
  for (Index k = 0; k < x.size(); ++k) {
    EXPECT_TRUE(Close(dx.data()[k], NumericDerivative(loss, x.data() + k), kTolerance,
                      "dx[" + std::to_string(k) + "]"));
  }
  for (Parameter<double>* p : net.parameters()) {
    for (Index k = 0; k < p->value.size(); k += stride) {
      EXPECT_TRUE(Close(p->grad.data()[k], NumericDerivative(loss, p->value.data() + k), kTolerance,
                        p->name + "[" + std::to_string(k) + "]"));
    }
  }
}

}  // namespace rlnav::nn::testing
