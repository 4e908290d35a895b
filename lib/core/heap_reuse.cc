#include "core/heap_reuse.h"

#include <cstdlib>  // defines __GLIBC__ under glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace deepcap {

void KeepFreedHeapForReuse() {
#if defined(__GLIBC__)
  // glibc's largest mmap threshold (4 * 1024 * 1024 * sizeof(long)): blocks up to 32 MB come from
  // the heap. A freed heap top is kept, and the heap grows in 256 MB steps.
  mallopt(M_MMAP_THRESHOLD, 4 * 1024 * 1024 * static_cast<int>(sizeof(long)));
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 256 << 20);
#endif
}

}  // namespace deepcap
