// Depth images and organized point clouds: the two forms a depth frame arrives in.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {

// Pixels: the largest side of a depth image or organized cloud any reader takes, above depth
// cameras' (512 to 1,944); larger headers are refused before anything is allocated. A scan takes
// about 170 bytes a pixel (a 1920 x 1440 frame: 473 MB, 2.4 s), so at most ~0.7 GB.
constexpr int kMaxDepthImageSide = 2048;
// Counts per metre of 16-bit depth images: 1000 (millimetres, Kinect drivers), 5000 (TUM).
const Range kDepthScaleRange = closedRange(1.0, 1e6);

// A depth image: per pixel the depth along the optical axis (z of the camera optical frame), in
// metres; NaN marks missing data. Row-major, width * height values.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;

  float at(int u, int v) const { return depth_m[static_cast<size_t>(v) * width + u]; }
};

// An organized point cloud in the camera optical frame, row-major (width * height points, as a
// driver or depth_image_proc publishes it); NaN or an all-zero point marks missing data.
struct OrganizedCloud {
  int width = 0;
  int height = 0;
  std::vector<Eigen::Vector3f> points_camera;
};

// Checks applied when an organized cloud becomes a depth image.
struct CloudCheckConfig {
  // Thesis 5.4.1: a frame in which more than this share of the valid points coincide exactly with
  // another valid point is unusable (a broken driver or a frozen frame) and is rejected.
  double max_duplicate_fraction = 0.05;
  // Valid points must lie on the rays of their pixels: a point that projects farther than this
  // many pixels from its pixel counts as off-ray.
  double max_reprojection_error_px = 1.0;
  // More than this share of off-ray points means the cloud and the intrinsics disagree.
  double max_off_ray_fraction = 0.01;
};

// Turns an organized cloud into a depth image: keeps each valid point's z; the points are later
// re-projected onto their pixel rays, which makes every scan polyhedron star-shaped from the
// camera. Throws std::invalid_argument when the cloud is empty, its points lie off the rays of the
// given intrinsics, or too many of them are duplicates (thesis 5.4.1).
DepthImage depthImageFromCloud(const OrganizedCloud& cloud, const PinholeIntrinsics& intrinsics,
                               const CloudCheckConfig& config = CloudCheckConfig());

}  // namespace polyhedral_exploration
