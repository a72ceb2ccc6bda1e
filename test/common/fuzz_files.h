// Files for the fuzz tests: a scratch folder, whole files as bytes, a synthetic depth frame, PNGs
// with their CRCs fixed after a mutation.
#pragma once

#include <stdlib.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"

namespace polyhedral_exploration {
namespace testing {

namespace pe = polyhedral_exploration;

struct TempDir {
  TempDir() {
    char pattern[] = "/tmp/pe_fuzz_XXXXXX";
    path = ::mkdtemp(pattern);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string path;
};

inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// A small synthetic depth frame of a box room with a box in it (width x height pixels).
inline pe::DepthImage roomFrame(int width, int height, pe::PinholeIntrinsics* k) {
  k->fx = k->fy = 0.8 * width;
  k->cx = (width - 1) / 2.0;
  k->cy = (height - 1) / 2.0;
  pe::testing::BoxScene scene;
  scene.obstacles.push_back({{0.8, -0.4, -0.5}, {1.2, 0.3, 0.4}});
  pe::DepthImage depth =
      pe::testing::renderDepth(scene, pe::testing::lookAlongX({-1.0, 0.0, 0.0}), *k, width, height);
  for (size_t i = 0; i < depth.depth_m.size(); i += 7) depth.depth_m[i] = NAN;  // some missing
  return depth;
}

// The PNG with every chunk's CRC recomputed where its length still fits the bytes: mutations then
// reach the decoder instead of stopping at libpng's CRC check.
inline std::string withPngCrcsFixed(std::string png) {
  size_t at = 8;
  while (at + 12 <= png.size()) {
    const uint32_t length = (static_cast<uint32_t>(static_cast<unsigned char>(png[at])) << 24) |
                            (static_cast<uint32_t>(static_cast<unsigned char>(png[at + 1])) << 16) |
                            (static_cast<uint32_t>(static_cast<unsigned char>(png[at + 2])) << 8) |
                            static_cast<unsigned char>(png[at + 3]);
    if (length > png.size() - at - 12) break;
    const uint32_t crc = static_cast<uint32_t>(
        ::crc32(0, reinterpret_cast<const unsigned char*>(png.data()) + at + 4, length + 4));
    for (int i = 0; i < 4; ++i) png[at + 8 + length + i] = static_cast<char>(crc >> (24 - 8 * i));
    at += 12 + length;
  }
  return png;
}

}  // namespace testing
}  // namespace polyhedral_exploration
