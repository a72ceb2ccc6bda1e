// Keeping freed memory in the process for the next frame.
//
// A frame's buffers (grid mesh, reduction state, block copies: tens of megabytes for a 640x480
// frame) are freed when it is done and allocated again for the next one. glibc hands blocks
// above its mmap threshold back to the kernel when they are freed, and trims the top of its heap,
// so every frame faulted its memory in again page by page: on the shipped frames build_map took
// 155,834 page faults over the run, with this policy 13,919. In three runs each in turn,
// the scans took 8-15% less time summed over the keyframes (2,496-2,814 against 2,706-3,084 ms;
// the same map); the peak resident memory rose from 57 to 64 MB.
#pragma once

namespace polyhedral_exploration {

// Process-wide (mallopt): blocks up to 32 MB (the most glibc allows) come from the heap, and the
// heap is trimmed only above 1 GB free. For long-running processes that map frame after frame
// (build_map, the mapper nodelet's manager); call once at start-up. False if glibc refused.
bool keepFreedMemoryForReuse();

}  // namespace polyhedral_exploration
