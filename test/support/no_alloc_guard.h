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

#include <Eigen/Core>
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

/// Eigen's own runtime check (EIGEN_RUNTIME_NO_MALLOC, on in builds configured with
/// WBCD_CHECK_RUNTIME_MALLOC=ON: the `ci` and `debug` presets): with `allowed` false, any heap
/// allocation by Eigen asserts. Asserts need a build without NDEBUG: the `ci` preset keeps them
/// at -O2 (WBCD_KEEP_ASSERTS), and scripts/test runs the suite there. Elsewhere this does
/// nothing and NoAllocGuard alone proves the point.
inline void SetEigenMallocAllowed(bool allowed) {
#ifdef EIGEN_RUNTIME_NO_MALLOC
  Eigen::internal::set_is_malloc_allowed(allowed);
#else
  static_cast<void>(allowed);
#endif
}

}  // namespace wbcd::test
