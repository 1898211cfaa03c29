#pragma once

// Pixel helpers shared by the render tests.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "rlnav/render/image.h"

namespace rlnav::render::testing {

/// True if every channel of `a` is within `tol` of `b`.
inline bool Near(Color a, Color b, int tol = 12) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

/// Pixels within `tol` of `c` in the rectangle [x0, x1) x [y0, y1) (clamped to the image).
inline int CountNear(const Image& img, Color c, int x0, int y0, int x1, int y1, int tol = 12) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x)
      n += Near(img.At(x, y), c, tol);
  }
  return n;
}

/// Pixels within `tol` of `c` in a (2r+1)^2 square around pixel position `p`.
inline int CountNearAround(const Image& img, Color c, const Eigen::Vector2d& p, int r,
                           int tol = 12) {
  const int x = int(std::lround(p.x())), y = int(std::lround(p.y()));
  return CountNear(img, c, x - r, y - r, x + r + 1, y + r + 1, tol);
}

/// A fresh empty directory under gtest's TempDir() (TEST_TMPDIR in scripts/test.sh) for one test.
inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("rlnav_render_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace rlnav::render::testing
