// Proves that batch-1 inference does not touch the heap once a workspace is warm. This binary
// replaces the process allocator with counting wrappers: Eigen allocates through malloc and the
// standard library through operator new, so both are counted. Under AddressSanitizer, which owns
// malloc, the sanitizer's allocation hooks count instead.

#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/nn/dense.h"
#include "rlnav/nn/lstm.h"
#include "rlnav/nn/sequential.h"

#if defined(__SANITIZE_ADDRESS__)
#define RLNAV_NN_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RLNAV_NN_TEST_ASAN 1
#endif
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#ifdef RLNAV_NN_TEST_ASAN
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void CountMalloc(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1);
}
void IgnoreFree(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(CountMalloc, IgnoreFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) {
  __libc_free(p);
}
}  // extern "C"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  __libc_free(p);
}
void operator delete[](void* p) noexcept {
  __libc_free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  __libc_free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  __libc_free(p);
}
#endif

namespace rlnav::nn {
namespace {

long Allocations() {
  return g_allocations.load();
}

TEST(SequentialAllocTest, CounterSeesEigenAndStandardLibraryAllocations) {
  const long before = Allocations();
  {
    std::vector<float> v(100);
    Matrix<float> m(64, 64);
    m.setZero();
    EXPECT_EQ(v.size() + static_cast<std::size_t>(m.size()), 100u + 4096u);
  }
  EXPECT_GE(Allocations() - before, 2);
}

TEST(SequentialAllocTest, CriticMlpBatchOneForwardDoesNotAllocate) {
  std::mt19937_64 rng(51);
  const std::array<Index, 5> sizes = {24, 128, 128, 128, 1};
  const Sequential<float> net = MakeMlp<float>(sizes, Activation::kRelu, Activation::kNone, rng);
  typename Sequential<float>::Workspace ws;
  Matrix<float> x = Matrix<float>::Constant(24, 1, 0.1f);
  const Vector<float> v = Vector<float>::Constant(24, -0.2f);
  const Matrix<float> batch = Matrix<float>::Constant(24, 4, 0.3f);
  net.Forward(x, ws);  // warm-up sizes the workspace

  const long before = Allocations();
  float sum = 0.0f;
  for (int k = 0; k < 100; ++k) {
    x(0, 0) = 0.01f * static_cast<float>(k);
    sum += net.Forward(x, ws)(0, 0);
    sum += net.Forward(v, ws)(0, 0);
    sum += net.Forward(batch.col(k % 4), ws)(0, 0);
  }
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SequentialAllocTest, EncoderBatchOneForwardDoesNotAllocate) {
  std::mt19937_64 rng(52);
  Sequential<float> encoder;
  encoder.Emplace<Lstm<float>>(3, 32, 10, rng);
  encoder.Emplace<Dense<float>>(32, 16, rng);
  encoder.Emplace<ActivationLayer<float>>(Activation::kTanh, 16);
  typename Sequential<float>::Workspace ws;
  Eigen::Matrix<double, 10, 3, Eigen::RowMajor> obstacles;
  for (Index t = 0; t < 10; ++t)
    obstacles.row(t) << 0.1 * t, -0.2 * t, 10.0 - t;
  Matrix<float> x(30, 1);
  PackSequence(obstacles, 0, x);
  encoder.Forward(x, ws);

  const long before = Allocations();
  float sum = 0.0f;
  for (int k = 0; k < 100; ++k) {
    obstacles(9, 2) = 0.5 + 0.01 * k;
    PackSequence(obstacles, 0, x);
    sum += encoder.Forward(x, ws).sum();
  }
  EXPECT_EQ(Allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SequentialAllocTest, ChangingTheBatchSizeDoesAllocate) {
  // The counter is not blind to workspace growth: a larger batch re-sizes the buffers.
  std::mt19937_64 rng(53);
  const std::array<Index, 3> sizes = {4, 16, 1};
  const Sequential<float> net = MakeMlp<float>(sizes, Activation::kRelu, Activation::kNone, rng);
  typename Sequential<float>::Workspace ws;
  net.Forward(Matrix<float>::Zero(4, 1), ws);
  const Matrix<float> big = Matrix<float>::Zero(4, 64);
  const long before = Allocations();
  net.Forward(big, ws);
  EXPECT_GT(Allocations() - before, 0);
}

}  // namespace
}  // namespace rlnav::nn
