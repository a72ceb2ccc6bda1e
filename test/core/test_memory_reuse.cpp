#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstring>
#include <memory>

#include "polyhedral_exploration/core/memory_reuse.h"

namespace polyhedral_exploration {
namespace {

long minorPageFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Allocates a frame-sized buffer, writes every page of it, frees it.
void useBuffer(size_t bytes) {
  std::unique_ptr<char[]> buffer(new char[bytes]);
  std::memset(buffer.get(), 1, bytes);
  volatile char sink = buffer[bytes - 1];
  (void)sink;
}

TEST(MemoryReuse, AFreedFrameBufferComesBackWithoutPageFaults) {
  ASSERT_TRUE(keepFreedMemoryForReuse());
  constexpr size_t kBytes = 24u << 20;  // the size of a 640x480 grid mesh's faces, and more
  useBuffer(kBytes);                    // the first frame faults its pages in
  const long before = minorPageFaults();
  useBuffer(kBytes);  // the next frame gets them back from the heap
  const long faults = minorPageFaults() - before;
  // Without the policy glibc maps such a block afresh each time: one fault per 4 KiB page (6,144).
  EXPECT_LT(faults, 100) << "the buffer's " << kBytes / 4096 << " pages were faulted in again";
}

}  // namespace
}  // namespace polyhedral_exploration
