// Machine-independent matrix products (issue 27, goal 2).
//
// Eigen blocks its matrix-matrix products for the L1, L2 and L3 sizes it reads from CPUID at the
// first product, and the block depth kc is how many terms of each dot product are summed before
// the partial sum is added to the result: another cache size is another summation order and other
// rounding. With Eigen 3.4, float, a product whose inner dimension is the training batch (k = 512,
// the weight gradients) is summed in blocks of 264 and 248 at this machine's 48 KiB L1 and in one
// block at 64 KiB; k = 384 in one at 48 KiB and in blocks of 200 at 32 KiB. So the same binary,
// seed and thread count trained differently on an Intel machine than on an AMD one while
// evaluation (matrix-vector products, which do not block by cache) matched bit for bit.
//
// Every program that links rlnav::nn therefore sets the sizes before main (product_blocking.cpp)
// to fixed values: those Eigen reads on the AMD EPYC machine the project's runs were measured on,
// so that runs made there are unchanged. A product may then be blocked less well for another
// CPU's caches; its result does not depend on them.
#pragma once

#include <cstddef>

namespace rlnav::nn {

inline constexpr std::ptrdiff_t kProductBlockingL1 = 49152;    ///< bytes (48 KiB)
inline constexpr std::ptrdiff_t kProductBlockingL2 = 1048576;  ///< bytes (1 MiB)
inline constexpr std::ptrdiff_t kProductBlockingL3 =
    402653184;  ///< bytes (384 MiB, as Eigen reads it)

/// Sets Eigen's cache sizes to the three above. Done before main in every program that links
/// rlnav::nn; call it again after anything that changed them (Eigen::setCpuCacheSizes).
void FixProductBlocking();

}  // namespace rlnav::nn
