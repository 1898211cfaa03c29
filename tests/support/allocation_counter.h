// Counts the process's heap allocations, for the tests that prove a hot path does not allocate
// (docs: "nothing allocates in step after the first episode"). A test binary gets the counter by
// linking the object library rlnav_test_allocation_counter, which replaces the allocator
// (allocation_counter.cpp); it must be a binary of its own.
#pragma once

namespace rlnav::test {

/// Heap allocations since the program started, on every thread: every operator new and, where
/// CountsMalloc(), every malloc, calloc, realloc and aligned allocation (Eigen allocates with
/// malloc).
long AllocationCount();

/// The operator new calls among them (C++ allocations only; C libraries such as Bullet allocate
/// with malloc).
long OperatorNewCount();

/// True if the C allocation functions are counted too: on glibc (interposed and forwarded to
/// glibc's own implementation) and under AddressSanitizer (its allocation hooks).
bool CountsMalloc();

/// The allocations between its construction and count():
///
///   const AllocationCounter counter;
///   env.Step(action);
///   EXPECT_EQ(counter.count(), 0);
class AllocationCounter {
 public:
  AllocationCounter() : start_(AllocationCount()), start_new_(OperatorNewCount()) {}
  /// Every allocation since construction.
  long count() const { return AllocationCount() - start_; }
  /// The operator new calls since construction.
  long new_count() const { return OperatorNewCount() - start_new_; }

 private:
  long start_;
  long start_new_;
};

}  // namespace rlnav::test
