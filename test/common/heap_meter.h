// The heap a piece of code takes at its peak, by counting operator new / delete (the test binary
// that includes heap_meter.cpp replaces them). For the fuzz tests' bound on memory: no input may
// make a reader allocate much more than the input's real size.
#pragma once

#include <cstddef>

namespace polyhedral_exploration {
namespace testing {

// Bytes allocated through operator new and not yet freed, on all threads.
size_t heapInUse();
// Restarts the peak at the heap now in use; peakHeapSince() is the largest heapInUse() since.
void resetPeakHeap();
size_t peakHeapSince();

}  // namespace testing
}  // namespace polyhedral_exploration
