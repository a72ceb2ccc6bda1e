#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <numeric>
#include <string>

#include "polyhedral_exploration/core/frame_memory.h"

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

TEST(FrameMemory, AFreedFrameBufferComesBackWithoutPageFaults) {
  ASSERT_TRUE(keepFreedMemoryForReuse());
  constexpr size_t kBytes = 24u << 20;  // the size of a 640x480 grid mesh's faces, and more
  useBuffer(kBytes);                    // the first frame faults its pages in
  const long before = minorPageFaults();
  useBuffer(kBytes);  // the next frame gets them back from the heap
  const long faults = minorPageFaults() - before;
  // Without the policy glibc maps such a block afresh each time: one fault per 4 KiB page (6,144).
  EXPECT_LT(faults, 100) << "the buffer's " << kBytes / 4096 << " pages were faulted in again";
}

TEST(FrameMemory, FrameBuffersAreVectorsWithLargeBlocksOnHugePageBoundaries) {
  FrameBuffer<int32_t> small(1000);
  std::iota(small.begin(), small.end(), 0);
  FrameBuffer<int32_t> large(3 * kHugePageBytes / sizeof(int32_t) + 7);  // not a multiple of 2 MB
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % kHugePageBytes, 0u);
  std::iota(large.begin(), large.end(), 0);
  large.push_back(-1);  // grows: a new block, the contents moved
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % kHugePageBytes, 0u);
  FrameBuffer<int32_t> copy = large;
  ASSERT_EQ(copy.size(), 3 * kHugePageBytes / sizeof(int32_t) + 8);
  EXPECT_EQ(copy[12345], 12345);
  EXPECT_EQ(copy.back(), -1);
  copy.assign(10, 5);  // down to a small size: the large block stays the vector's
  EXPECT_EQ(copy[9], 5);
  EXPECT_EQ(small[999], 999);
}

// Where the kernel offers transparent huge pages for advised memory, a fresh frame buffer faults in
// far fewer pages than an ordinary vector of the same size. 64 MB: above glibc's largest mmap
// threshold, so both blocks are fresh from the kernel whatever the tests before did to the heap.
TEST(FrameMemory, AFreshFrameBufferFaultsInHugePagesWhereTheKernelOffersThem) {
  std::ifstream mode_file("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(mode_file, mode);
  if (mode.empty() || mode.find("[never]") != std::string::npos) {
    GTEST_SKIP() << "no transparent huge pages here ('" << mode << "')";
  }
  constexpr size_t kBytes = 64u << 20;
  auto faultsToFill = [](auto* buffer) {
    const long before = minorPageFaults();
    buffer->assign(kBytes, 1);
    return minorPageFaults() - before;
  };
  std::vector<char> ordinary;
  const long ordinary_faults = faultsToFill(&ordinary);  // 16,384 pages of 4 KiB
  if (ordinary_faults < 4096) GTEST_SKIP() << "the C library already maps huge pages";
  FrameBuffer<char> huge;
  const long huge_faults = faultsToFill(&huge);
  EXPECT_LT(huge_faults * 8, ordinary_faults) << "transparent huge pages: " << mode;
}

}  // namespace
}  // namespace polyhedral_exploration
