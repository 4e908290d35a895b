// Counts heap allocations (operator new and Eigen both end in malloc, calloc or realloc) while
// enabled, to check that hot paths do not allocate once warm. glibc only
// (DEEPCAP_COUNTS_ALLOCATIONS is 0 elsewhere and under sanitizers, and tests that need the
// counter skip).
#pragma once

#include <atomic>

// Not under a sanitizer: its runtime intercepts malloc itself and calls it before it is set up
// (TSan crashed in our malloc while resolving its interceptors).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DEEPCAP_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define DEEPCAP_UNDER_SANITIZER 1
#endif
#endif
#if defined(__GLIBC__) && !defined(DEEPCAP_UNDER_SANITIZER)
#define DEEPCAP_COUNTS_ALLOCATIONS 1
#else
#define DEEPCAP_COUNTS_ALLOCATIONS 0
#endif

namespace deepcap::testing {

extern std::atomic<bool> count_allocations;
extern std::atomic<long> allocations;

}  // namespace deepcap::testing
