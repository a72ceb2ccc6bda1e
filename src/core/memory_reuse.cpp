#include "polyhedral_exploration/core/memory_reuse.h"

#include <malloc.h>

namespace polyhedral_exploration {

bool keepFreedMemoryForReuse() {
  constexpr int kMmapThresholdBytes = 32 * 1024 * 1024;  // glibc's maximum on 64-bit hosts
  constexpr int kTrimThresholdBytes = 1024 * 1024 * 1024;
  const bool mmap_set = mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes) == 1;
  const bool trim_set = mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes) == 1;
  return mmap_set && trim_set;
}

}  // namespace polyhedral_exploration
