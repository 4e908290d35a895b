#include "core/heap_reuse.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace deepcap {
namespace {

#if defined(__GLIBC__)
// A 16 MB block, as a training step's activations are, comes from the heap rather than from its
// own mapping, and freeing it keeps the heap: the next step reuses the pages.
TEST(KeepFreedHeapForReuse, BlocksOfTensorSizeStayInTheHeap) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizer's allocator replaces glibc's heap";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
  GTEST_SKIP() << "the sanitizer's allocator replaces glibc's heap";
#endif
#endif
  KeepFreedHeapForReuse();
  const size_t bytes = 16 << 20;
  const struct mallinfo2 before = mallinfo2();
  char* block = static_cast<char*>(std::malloc(bytes));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, bytes);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_EQ(during.hblkhd, before.hblkhd);  // no new mapping
  EXPECT_GE(during.arena, before.arena + bytes - (1 << 20));
  std::free(block);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_EQ(after.arena, during.arena);  // not trimmed
  EXPECT_GE(after.fordblks, bytes);      // free for reuse
}
#endif

}  // namespace
}  // namespace deepcap
