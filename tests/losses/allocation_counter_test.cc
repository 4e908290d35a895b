#include "losses/allocation_counter.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace deepcap::testing {
std::atomic<bool> count_allocations{false};
std::atomic<long> allocations{0};
}  // namespace deepcap::testing

#if DEEPCAP_COUNTS_ALLOCATIONS
using deepcap::testing::allocations;
using deepcap::testing::count_allocations;
extern "C" void* __libc_malloc(size_t size);
extern "C" void* __libc_calloc(size_t count, size_t size);
extern "C" void* __libc_realloc(void* pointer, size_t size);
extern "C" void* malloc(size_t size) {
  if (count_allocations.load(std::memory_order_relaxed)) ++allocations;
  return __libc_malloc(size);
}
extern "C" void* calloc(size_t count, size_t size) {
  if (count_allocations.load(std::memory_order_relaxed)) ++allocations;
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, size_t size) {
  if (count_allocations.load(std::memory_order_relaxed)) ++allocations;
  return __libc_realloc(pointer, size);
}
#endif

namespace deepcap::testing {
namespace {

TEST(AllocationCounter, CountsVectorsAndNothingWhenOff) {
  if (!DEEPCAP_COUNTS_ALLOCATIONS) GTEST_SKIP() << "needs glibc and no sanitizer";
  allocations = 0;
  count_allocations = true;
  std::vector<double>* v = new std::vector<double>(100);
  count_allocations = false;
  EXPECT_EQ(allocations.load(), 2);  // the vector object and its storage
  delete v;
  allocations = 0;
  std::vector<double> w(100);
  EXPECT_EQ(allocations.load(), 0);
}

}  // namespace
}  // namespace deepcap::testing
