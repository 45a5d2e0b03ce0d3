#pragma once
// NoAllocGuard: counts heap allocations made by the current thread while it is alive.
// It interposes malloc, calloc, realloc and the aligned allocators of glibc (operator new calls
// malloc in libstdc++, Eigen's aligned allocator calls malloc), so any heap use in a hot path is
// seen, whether from new, Eigen or the C library.
//
//   wbcd::test::NoAllocGuard guard;
//   controller.Update(...);
//   EXPECT_EQ(guard.count(), 0);
//
// Under AddressSanitizer the allocator belongs to the sanitizer and the guard cannot count:
// NoAllocGuard::Available() is false there and tests should GTEST_SKIP.

#include <cstdint>

namespace wbcd::test {

class NoAllocGuard {
 public:
  NoAllocGuard();
  ~NoAllocGuard();
  NoAllocGuard(const NoAllocGuard&) = delete;
  NoAllocGuard& operator=(const NoAllocGuard&) = delete;

  /// Allocations made by this thread since the guard was constructed.
  std::int64_t count() const;

  /// False where allocations cannot be counted (sanitizer builds).
  static bool Available();

 private:
  std::int64_t start_;
};

}  // namespace wbcd::test
