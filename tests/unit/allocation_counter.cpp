#include "allocation_counter.h"

#include <cerrno>
#include <cstdlib>

namespace {
thread_local bool g_counting = false;  // initial-exec TLS of the executable: reading it never allocates
thread_local long g_allocations = 0;
inline void CountAllocation() {
  if (g_counting) ++g_allocations;
}
}  // namespace

#if ROAM_TEST_COUNT_MALLOC
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);

void* malloc(size_t size) noexcept {
  CountAllocation();
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) noexcept {
  CountAllocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) noexcept {
  CountAllocation();
  return __libc_realloc(pointer, size);
}
void* memalign(size_t alignment, size_t size) noexcept {
  CountAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  CountAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  CountAllocation();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}
}  // extern "C"
#endif

namespace roam::test {
void StartCountingAllocations() {
  g_allocations = 0;
  g_counting = true;
}
long StopCountingAllocations() {
  g_counting = false;
  return g_allocations;
}
}  // namespace roam::test
