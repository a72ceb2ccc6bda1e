// Synthetic depth frames with exact ground truth, rendered by ray casting: an axis-aligned box
// room with axis-aligned boxes inside, seen by a pinhole camera. Header-only test helper.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"

namespace polyhedral_exploration {
namespace testing {

struct Box {
  Eigen::Vector3d min, max;  // world frame, metres
};

struct BoxScene {
  Box room{{-2.0, -1.5, -2.0}, {2.0, 1.5, 2.0}};  // seen from inside
  std::vector<Box> obstacles;                     // seen from outside
  double max_range = 0.0;                         // metres; beyond: missing (0 = unlimited)
};

// Distance along unit ray (origin o, direction d) to the first surface of `scene`, or infinity.
inline double castRay(const BoxScene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  // Room: exit distance of the slab intersection.
  double t_exit = best;
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] > 1e-12) t_exit = std::min(t_exit, (scene.room.max[axis] - o[axis]) / d[axis]);
    if (d[axis] < -1e-12) t_exit = std::min(t_exit, (scene.room.min[axis] - o[axis]) / d[axis]);
  }
  best = t_exit;
  for (const Box& box : scene.obstacles) {
    double t_near = -std::numeric_limits<double>::infinity(), t_far = best;
    bool hit = true;
    for (int axis = 0; axis < 3 && hit; ++axis) {
      if (std::abs(d[axis]) < 1e-12) {
        hit = o[axis] >= box.min[axis] && o[axis] <= box.max[axis];
        continue;
      }
      double t0 = (box.min[axis] - o[axis]) / d[axis], t1 = (box.max[axis] - o[axis]) / d[axis];
      if (t0 > t1) std::swap(t0, t1);
      t_near = std::max(t_near, t0);
      t_far = std::min(t_far, t1);
      hit = t_near <= t_far;
    }
    if (hit && t_near > 1e-9 && t_near < best) best = t_near;
  }
  return best;
}

// Renders the optical-axis depth of every pixel (NaN where nothing is hit within range).
// T_world_camera maps camera optical-frame points (x right, y down, z forward) to the world.
inline DepthImage renderDepth(const BoxScene& scene, const Eigen::Isometry3d& T_world_camera,
                              const PinholeIntrinsics& k, int width, int height,
                              double noise_sigma_m = 0.0, unsigned seed = 1) {
  DepthImage image;
  image.width = width;
  image.height = height;
  image.depth_m.resize(static_cast<size_t>(width) * height);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma_m > 0 ? noise_sigma_m : 1.0);
  const Eigen::Vector3d origin = T_world_camera.translation();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray_camera((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d direction = (T_world_camera.linear() * ray_camera).normalized();
      const double t = castRay(scene, origin, direction);
      double z = t * direction.dot(T_world_camera.linear().col(2));  // optical-axis depth
      if (!std::isfinite(t) || (scene.max_range > 0 && t > scene.max_range)) {
        z = std::numeric_limits<double>::quiet_NaN();
      } else if (noise_sigma_m > 0) {
        z += noise(rng);
      }
      image.depth_m[static_cast<size_t>(v) * width + u] = static_cast<float>(z);
    }
  }
  return image;
}

// The organized cloud a driver would publish for `depth` (missing pixels as `missing_point`).
inline OrganizedCloud cloudFromDepth(
    const DepthImage& depth, const PinholeIntrinsics& k,
    const Eigen::Vector3f& missing_point = Eigen::Vector3f::Constant(NAN)) {
  OrganizedCloud cloud;
  cloud.width = depth.width;
  cloud.height = depth.height;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      cloud.points_camera.push_back(std::isfinite(z) ? k.pointAtDepth(u, v, z) : missing_point);
    }
  }
  return cloud;
}

// A fronto-parallel plane at depth z, every pixel valid.
inline DepthImage planeDepth(int width, int height, float z) {
  DepthImage image;
  image.width = width;
  image.height = height;
  image.depth_m.assign(static_cast<size_t>(width) * height, z);
  return image;
}

// Camera at `position` looking along world +x with world +z up (optical z forward = world x,
// optical x right = world -y, optical y down = world -z), then yawed by `yaw` about world z.
inline Eigen::Isometry3d lookAlongX(const Eigen::Vector3d& position, double yaw = 0.0) {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
  T.translation() = position;
  return T;
}

}  // namespace testing
}  // namespace polyhedral_exploration
