// Depth images and organized point clouds: the two forms a depth frame arrives in.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/pinhole_intrinsics.h"

namespace polyhedral_exploration {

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

// Reads a TUM RGB-D depth PNG (16-bit grey, 0 = missing): depth_m = value / depth_scale, where
// depth_scale is in counts per metre (5000 for TUM). Throws std::runtime_error with the file name
// and the reason (missing, unreadable, not 16-bit grey, ...).
DepthImage readTumDepthPng(const std::string& path, double depth_scale = 5000.0);

// Writes a depth image as a 16-bit grey PNG (value = round(depth_m * depth_scale), 0 where
// missing or out of range). Throws std::runtime_error with the path and reason.
void writeTumDepthPng(const std::string& path, const DepthImage& depth,
                      double depth_scale = 5000.0);

// Reads an organized PCD file (ascii, binary or binary_compressed) with float fields x, y, z and
// height > 1. Throws std::runtime_error with the file name and the reason.
OrganizedCloud readOrganizedPcd(const std::string& path);

// Writes an organized cloud as a binary PCD file (fields x y z, float32).
void writeOrganizedPcd(const std::string& path, const OrganizedCloud& cloud);

// Turns an organized cloud into a depth image: keeps each valid point's z; the points are later
// re-projected onto their pixel rays, which makes every scan polyhedron star-shaped from the
// camera. Throws std::invalid_argument when the cloud is empty, its points lie off the rays of the
// given intrinsics, or too many of them are duplicates (thesis 5.4.1).
DepthImage depthImageFromCloud(const OrganizedCloud& cloud, const PinholeIntrinsics& intrinsics,
                               const CloudCheckConfig& config = CloudCheckConfig());

}  // namespace polyhedral_exploration
