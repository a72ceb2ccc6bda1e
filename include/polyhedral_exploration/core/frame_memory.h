// Memory for a frame's buffers (grid mesh, reduction state, block copies: tens of megabytes for a
// 640x480 frame), which are freed when the frame is done and allocated again for the next one.
//
// Kept for reuse (keepFreedMemoryForReuse): glibc hands blocks above its mmap threshold back to
// the kernel when they are freed, and trims the top of its heap, so every frame faulted its memory
// in again page by page: on the shipped frames build_map took 155,834 page faults over the run,
// with this policy 13,919. In three runs each in turn, the scans took 8-15% less time summed over
// the keyframes (2,496-2,814 against 2,706-3,084 ms; the same map); the peak resident memory rose
// from 57 to 64 MB.
//
// In huge pages (FrameBuffer): the grid mesh's vertices and faces and the reduction's per-vertex
// state (5 to 17 MB each, walked in data-dependent order) are aligned to 2 MB and advised to the
// kernel as transparent huge pages, so a fresh buffer faults in 2 MB at a time, not 4 KB. One
// frame (`scan_to_polyhedron --target-faces 1294` on 1305031102.160407, eight runs each in turn):
// median 219 against 267 ms end to end, 5,701 against 16,458 page faults, the same polyhedron.
// build_map, whose buffers come back from the heap anyway: 5,658 against 14,098 page faults, the
// same map, scans no faster measurably; peak resident memory 77 against 64 MB.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace polyhedral_exploration {

// Process-wide (mallopt): blocks up to 32 MB (the most glibc allows) come from the heap, and the
// heap is trimmed only above 1 GB free. For long-running processes that map frame after frame
// (build_map, the mapper nodelet's manager); call once at start-up. False if glibc refused.
bool keepFreedMemoryForReuse();

// Memory for a frame's large, randomly accessed arrays: blocks of at least kHugePageBytes are
// aligned to it and advised to the kernel as transparent huge pages (madvise MADV_HUGEPAGE; where
// the kernel offers none, the advice is ignored and they are ordinary memory); smaller ones come
// from operator new. Throws std::bad_alloc.
constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
void* allocateFrameBuffer(std::size_t bytes);
void freeFrameBuffer(void* block, std::size_t bytes);

template <class T>
struct FrameBufferAllocator {
  using value_type = T;
  FrameBufferAllocator() = default;
  template <class U>
  FrameBufferAllocator(const FrameBufferAllocator<U>&) {}  // NOLINT: rebinding is implicit
  T* allocate(std::size_t n) { return static_cast<T*>(allocateFrameBuffer(n * sizeof(T))); }
  void deallocate(T* block, std::size_t n) { freeFrameBuffer(block, n * sizeof(T)); }
};
template <class T, class U>
bool operator==(const FrameBufferAllocator<T>&, const FrameBufferAllocator<U>&) {
  return true;
}
template <class T, class U>
bool operator!=(const FrameBufferAllocator<T>&, const FrameBufferAllocator<U>&) {
  return false;
}

template <class T>
using FrameBuffer = std::vector<T, FrameBufferAllocator<T>>;

}  // namespace polyhedral_exploration
