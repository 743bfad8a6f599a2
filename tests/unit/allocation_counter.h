// Counting heap allocations in tests ("0 allocations per call" for the NDF jobs and the
// l-NSM step once their workspaces are prepared and warm).
//
// Eigen's products malloc their packing buffers themselves when those exceed 128 KiB, past
// any operator new, so counting operator new alone would miss exactly the allocation that
// matters. On glibc allocation_counter.cpp therefore interposes malloc and friends for the
// whole test binary: each forwards to glibc's own entry point (__libc_malloc, …) and counts
// only on a thread whose flag is set, so other tests see the normal allocator. operator new
// reaches malloc/aligned_alloc and is counted through them. Sanitizer builds bring their own
// malloc: there kAllocationCounting is false and tests only check that the jobs succeed.
#pragma once

namespace roam::test {

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define ROAM_TEST_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define ROAM_TEST_SANITIZER 1
#endif
#if defined(__GLIBC__) && !defined(ROAM_TEST_SANITIZER)
#define ROAM_TEST_COUNT_MALLOC 1
inline constexpr bool kAllocationCounting = true;
#else
inline constexpr bool kAllocationCounting = false;
#endif

void StartCountingAllocations();
long StopCountingAllocations();  // allocations on this thread since Start

// Allocations made by `body` on this thread.
template <class Body>
long CountAllocations(Body&& body) {
  StartCountingAllocations();
  body();
  return StopCountingAllocations();
}

}  // namespace roam::test
