// Proves that FrozenEncoder::Encode at batch 1 never touches the heap. This binary replaces the
// process allocator with counting wrappers (Eigen allocates through malloc, the standard library
// through operator new); under AddressSanitizer, which owns malloc, its allocation hooks count.
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/encoder/frozen_encoder.h"

#if defined(__SANITIZE_ADDRESS__)
#define RLNAV_ENCODER_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RLNAV_ENCODER_TEST_ASAN 1
#endif
#endif

namespace {
std::atomic<long> g_allocations{0};
void Count() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifdef RLNAV_ENCODER_TEST_ASAN
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void CountMalloc(const volatile void*, std::size_t) {
  Count();
}
void IgnoreFree(const volatile void*) {}
[[maybe_unused]] const int g_hooks =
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
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  Count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count();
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
  Count();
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

namespace rlnav {
namespace {

TEST(FrozenEncoderAllocTest, CounterSeesEigenAndStandardLibraryAllocations) {
  const long before = g_allocations.load();
  {
    std::vector<float> v(100);
    Eigen::MatrixXf m(64, 64);
    m.setZero();
    ASSERT_EQ(v.size() + static_cast<std::size_t>(m.size()), 4196u);
  }
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(FrozenEncoderAllocTest, EncodeDoesNotAllocate) {
  std::mt19937_64 rng(5);
  InputNormalization n;
  n.scale.setConstant(0.1f);
  const auto encoder = std::make_shared<const FrozenEncoder>(EncoderClassifier(rng, n));
  const ObservationEncoder& interface = *encoder;
  EdgeMatrix edges(10, 3);
  for (int r = 0; r < 10; ++r)
    edges.row(r) << 0.3 * r - 1.0, 0.1 * r, 10.0 - r;
  Eigen::VectorXd z(16);
  Eigen::Matrix<double, 16, 4> columns;  // a Ref into a fixed-size block, as envs may pass
  const long before = g_allocations.load();
  double sum = 0.0;
  for (int i = 0; i < 100; ++i) {
    edges(9, 2) = 0.5 + 0.01 * i;
    interface.Encode(edges, z);
    interface.Encode(edges, columns.col(i % 4));
    sum += z(0);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(z.isApprox(columns.col(3)));
}

}  // namespace
}  // namespace rlnav
