// Pinhole camera intrinsics of a depth camera, in pixels (no distortion).
#pragma once

#include <Eigen/Core>

namespace polyhedral_exploration {

// Focal lengths and principal point in pixels. The defaults are the ROS / TUM RGB-D default set
// recommended for the Kinect depth images of the TUM benchmark.
struct PinholeIntrinsics {
  double fx = 525.0;  // focal length along image columns (u), pixels
  double fy = 525.0;  // focal length along image rows (v), pixels
  double cx = 319.5;  // principal point column, pixels
  double cy = 239.5;  // principal point row, pixels

  // Pixels: the longest focal length taken (a field of view of 0.4 deg across 640 px).
  static constexpr double kMaxFocalLengthPx = 1e5;
  // Degrees: the widest angle from the optical axis to an image edge (160 deg across).
  static constexpr double kMaxHalfFieldOfViewDeg = 80.0;

  // Throws std::invalid_argument with a one-line reason unless the intrinsics are finite, the
  // focal lengths in (0, kMaxFocalLengthPx], the principal point inside (a generous margin
  // around) an image of the given size, and the image within kMaxHalfFieldOfViewDeg of the axis.
  void validate(int image_width, int image_height) const;

  // The point at optical-axis depth depth_m on the ray through pixel (u, v), in the camera optical
  // frame (x right, y down, z forward). Thesis Eq. 5.1.
  Eigen::Vector3f pointAtDepth(double u, double v, double depth_m) const {
    return Eigen::Vector3f(static_cast<float>((u - cx) / fx * depth_m),
                           static_cast<float>((v - cy) / fy * depth_m),
                           static_cast<float>(depth_m));
  }

  // Pixel column and row where a camera-frame point projects (z must be positive).
  Eigen::Vector2d project(const Eigen::Vector3f& point_camera) const {
    return Eigen::Vector2d(fx * point_camera.x() / point_camera.z() + cx,
                           fy * point_camera.y() / point_camera.z() + cy);
  }
};

}  // namespace polyhedral_exploration
