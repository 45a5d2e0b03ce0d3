#include "test/support/no_alloc_guard.h"

#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define WBCD_ALLOC_COUNTING 0
#else
#define WBCD_ALLOC_COUNTING 1
#endif

namespace {
// Initial-exec TLS: reading it never allocates, so it is safe inside malloc itself.
thread_local std::int64_t t_allocations __attribute__((tls_model("initial-exec"))) = 0;
}  // namespace

#if WBCD_ALLOC_COUNTING
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

// glibc lets an executable interpose these; every other allocator of libc++/Eigen ends here.
void* malloc(std::size_t size) {
  ++t_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  ++t_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* ptr, std::size_t size) {
  ++t_allocations;
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ++t_allocations;
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  ++t_allocations;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}  // extern "C"
#endif

namespace wbcd::test {

NoAllocGuard::NoAllocGuard() : start_(t_allocations) {}
NoAllocGuard::~NoAllocGuard() = default;
std::int64_t NoAllocGuard::count() const { return t_allocations - start_; }
bool NoAllocGuard::Available() { return WBCD_ALLOC_COUNTING != 0; }

}  // namespace wbcd::test
