#include "polyhedral_exploration/core/depth_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace polyhedral_exploration {
namespace {

constexpr float kMissing = std::numeric_limits<float>::quiet_NaN();

}  // namespace

DepthImage depthImageFromCloud(const OrganizedCloud& cloud, const PinholeIntrinsics& intrinsics,
                               const CloudCheckConfig& config) {
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.width <= 1 || cloud.height <= 1 || cloud.width > kMaxDepthImageSide ||
      cloud.height > kMaxDepthImageSide || cloud.points_camera.size() != n) {
    throw std::invalid_argument("the cloud is not organized (width " + std::to_string(cloud.width) +
                                ", height " + std::to_string(cloud.height) + ", " +
                                std::to_string(cloud.points_camera.size()) + " points)");
  }
  intrinsics.validate(cloud.width, cloud.height);
  DepthImage image;
  image.width = cloud.width;
  image.height = cloud.height;
  image.depth_m.assign(n, kMissing);
  size_t valid = 0, off_ray = 0;
  std::vector<std::array<uint32_t, 3>> keys;
  keys.reserve(n);
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const size_t i = static_cast<size_t>(v) * cloud.width + u;
      const Eigen::Vector3f& p = cloud.points_camera[i];
      if (!p.allFinite() || p.z() <= 0.0f) continue;  // NaN, zero or behind the camera: missing
      ++valid;
      const Eigen::Vector2d pixel = intrinsics.project(p);
      if (std::abs(pixel.x() - u) > config.max_reprojection_error_px ||
          std::abs(pixel.y() - v) > config.max_reprojection_error_px) {
        ++off_ray;
      }
      std::array<uint32_t, 3> key;
      std::memcpy(key.data(), p.data(), sizeof(key));
      keys.push_back(key);
      image.depth_m[i] = p.z();
    }
  }
  if (valid == 0) return image;  // an empty frame is reported by the scan preparation
  std::sort(keys.begin(), keys.end());
  size_t duplicates = 0;
  for (size_t i = 0; i < keys.size();) {
    size_t j = i + 1;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i > 1) duplicates += j - i;
    i = j;
  }
  if (duplicates > config.max_duplicate_fraction * valid) {
    std::ostringstream message;
    message << "unusable frame: " << duplicates << " of " << valid
            << " valid points share their coordinates with another point (thesis 5.4.1)";
    throw std::invalid_argument(message.str());
  }
  if (off_ray > config.max_off_ray_fraction * valid) {
    std::ostringstream message;
    message << "the cloud does not match the camera intrinsics: " << off_ray << " of " << valid
            << " valid points project more than " << config.max_reprojection_error_px
            << " px from their pixel (wrong CameraInfo, or an unorganized cloud?)";
    throw std::invalid_argument(message.str());
  }
  return image;
}

}  // namespace polyhedral_exploration
