// Keeps freed heap memory in the process for reuse instead of returning it to the system.
// Network training and inference allocate and free the same activation tensors (tens of MB)
// every step; with glibc's defaults each of them is a fresh mmap and its pages fault in again.
// On the 2-core developer machine (ResNet-18, 128 px, batch 32) page faults took ~20% of a
// step and the step ran at 26 images/s; with the heap kept, 70 (see learn_benchmark).
// Call once before heavy tensor work; a no-op outside glibc.
#pragma once

namespace deepcap {

void KeepFreedHeapForReuse();

}  // namespace deepcap
