// The replaced allocator behind allocation_counter.h. operator new is replaced everywhere and
// counts itself. Under AddressSanitizer, which owns malloc, the sanitizer's allocation hooks count
// every allocation (operator new's too, as it allocates with malloc); on glibc, malloc & co. are
// interposed and forwarded to glibc's own functions, and operator new goes to glibc directly;
// elsewhere only operator new is counted.
#include "allocation_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define RLNAV_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RLNAV_TEST_ASAN 1
#endif
#endif

namespace {
std::atomic<long> g_allocations{0};  // all, where the C functions are seen
std::atomic<long> g_new{0};          // operator new
void Count() {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
// operator new: counted in both, except under AddressSanitizer, whose hook counts it in the total.
void CountNew() {
  g_new.fetch_add(1, std::memory_order_relaxed);
#ifndef RLNAV_TEST_ASAN
  Count();
#endif
}
}  // namespace

namespace rlnav::test {

long AllocationCount() {
  return g_allocations.load();
}

long OperatorNewCount() {
  return g_new.load();
}

}  // namespace rlnav::test

#ifdef RLNAV_TEST_ASAN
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

bool rlnav::test::CountsMalloc() {
  return true;
}

#elif defined(__GLIBC__) && !defined(__SANITIZE_THREAD__)
#define RLNAV_TEST_GLIBC 1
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

namespace {
void* Allocate(std::size_t size) {
  return __libc_malloc(size == 0 ? 1 : size);
}
void* AllocateAligned(std::size_t size, std::size_t alignment) {
  return __libc_memalign(alignment, size == 0 ? 1 : size);
}
void Release(void* p) {
  __libc_free(p);
}
}  // namespace

bool rlnav::test::CountsMalloc() {
  return true;
}

#else

bool rlnav::test::CountsMalloc() {
  return false;
}

#endif

#ifndef RLNAV_TEST_GLIBC
// operator new on the C allocator (the sanitizer's, or the platform's).
namespace {
void* Allocate(std::size_t size) {
  return std::malloc(size == 0 ? 1 : size);
}
void* AllocateAligned(std::size_t size, std::size_t alignment) {
  return std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment);
}
void Release(void* p) {
  std::free(p);
}
}  // namespace
#endif

// GCC pairs the replaced operator new with its own delete when inlining and warns falsely.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  CountNew();
  if (void* p = Allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  CountNew();
  if (void* p = AllocateAligned(size, static_cast<std::size_t>(alignment))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept {
  Release(p);
}
void operator delete[](void* p) noexcept {
  Release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  Release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  Release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  Release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  Release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  Release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  Release(p);
}
