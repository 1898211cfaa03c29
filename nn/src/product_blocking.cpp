#include "rlnav/nn/product_blocking.h"

#include <Eigen/Core>

namespace rlnav::nn {

void FixProductBlocking() {
  Eigen::setCpuCacheSizes(kProductBlockingL1, kProductBlockingL2, kProductBlockingL3);
}

}  // namespace rlnav::nn

// Before main, so that no product runs with the sizes read from the CPU. nn is a static library:
// the linker keeps this object file because every program linking rlnav::nn is told that this
// symbol is undefined (nn/CMakeLists.txt), as io does for its CPU check.
extern "C" int rlnav_fix_product_blocking() {
  rlnav::nn::FixProductBlocking();
  return 0;
}

namespace {
[[maybe_unused]] const int kFixedAtStart = rlnav_fix_product_blocking();
}  // namespace
