#include "polyhedral_exploration/core/frame_memory.h"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdlib>

namespace polyhedral_exploration {

bool keepFreedMemoryForReuse() {
  constexpr int kMmapThresholdBytes = 32 * 1024 * 1024;  // glibc's maximum on 64-bit hosts
  constexpr int kTrimThresholdBytes = 1024 * 1024 * 1024;
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes) == 1;
  return mmap_set && trim_set;
}

void* allocateFrameBuffer(std::size_t bytes) {
  if (bytes < kHugePageBytes) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* block = std::aligned_alloc(kHugePageBytes, rounded);
  if (block == nullptr) throw std::bad_alloc();
  ::madvise(block, rounded, MADV_HUGEPAGE);  // advice only: without THP, ordinary pages
  return block;
}

void freeFrameBuffer(void* block, std::size_t bytes) {
  if (bytes < kHugePageBytes) {
    ::operator delete(block);
  } else {
    std::free(block);
  }
}

}  // namespace polyhedral_exploration
