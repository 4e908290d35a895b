// Counts heap allocations (operator new and Eigen both end in malloc, calloc or realloc) while
// enabled, to check that hot paths do not allocate once warm. glibc only
// (DEEPCAP_COUNTS_ALLOCATIONS is 0 elsewhere, and tests that need the counter skip).
#pragma once

#include <atomic>

#ifdef __GLIBC__
#define DEEPCAP_COUNTS_ALLOCATIONS 1
#else
#define DEEPCAP_COUNTS_ALLOCATIONS 0
#endif

namespace deepcap::testing {

extern std::atomic<bool> count_allocations;
extern std::atomic<long> allocations;

}  // namespace deepcap::testing
