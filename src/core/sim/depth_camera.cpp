#include "polyhedral_exploration/core/sim/depth_camera.h"

#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {

void DepthCameraConfig::validate() const {
  requireInRange("width", width, closedRange(2, kMaxDepthImageSide), "px");
  requireInRange("height", height, closedRange(2, kMaxDepthImageSide), "px");
  intrinsics.validate(width, height);
  requireInRange("min_range", min_range, closedRange(0.0, 100.0), "m");
  requireInRange("max_range", max_range, Range{min_range, 100.0, true, false}, "m");
  requireInRange("max_incidence_angle", max_incidence_angle, aboveRange(0.0, 90.0), "deg");
  requireInRange("baseline", baseline, aboveRange(0.0, 1.0), "m");
  requireInRange("disparity_step", disparity_step, closedRange(0.0, 10.0), "px");
}

DepthCamera::DepthCamera(const DepthCameraConfig& config) : config_(config), rng_(config.seed) {
  config_.validate();
}

double DepthCamera::quantised(double z_m) const {
  if (!(config_.disparity_step > 0.0) || !(z_m > 0.0)) return z_m;
  const double focal_baseline = config_.intrinsics.fx * config_.baseline;  // px m
  const double steps = std::round(focal_baseline / z_m / config_.disparity_step);
  return steps > 0.0 ? focal_baseline / (steps * config_.disparity_step)
                     : std::numeric_limits<double>::infinity();
}

DepthImage DepthCamera::render(const RayCaster& scene, const Eigen::Isometry3d& T_world_optical,
                               int threads) {
  const int W = config_.width, H = config_.height;
  const PinholeIntrinsics& k = config_.intrinsics;
  DepthImage image;
  image.width = W;
  image.height = H;
  image.depth_m.assign(static_cast<size_t>(W) * H, std::numeric_limits<float>::quiet_NaN());
  const Eigen::Matrix3f R = T_world_optical.linear().cast<float>();
  const Eigen::Vector3f origin = T_world_optical.translation().cast<float>();
  const float cos_grazing = static_cast<float>(std::cos(config_.max_incidence_angle * M_PI / 180));
  // Along a ray of unit direction d = R (x, y, 1) / |(x, y, 1)|, depth z is t / |(x, y, 1)|: rays
  // reach max_range of depth at t = max_range * |(x, y, 1)|.
  auto castRows = [&](int first_row, int end_row) {
    for (int v = first_row; v < end_row; ++v) {
      for (int u = 0; u < W; ++u) {
        const Eigen::Vector3f ray_camera(static_cast<float>((u - k.cx) / k.fx),
                                         static_cast<float>((v - k.cy) / k.fy), 1.0f);
        const float length = ray_camera.norm();
        const Eigen::Vector3f direction = R * (ray_camera / length);
        const RayHit hit = scene.cast(origin, direction, 0.0f,
                                      static_cast<float>(config_.max_range * 1.05) * length);
        if (!hit.hit) continue;
        if (std::abs(hit.normal.dot(direction)) < cos_grazing) continue;  // grazing: no return
        image.depth_m[static_cast<size_t>(v) * W + u] = hit.distance_m / length;
      }
    }
  };
  const int workers = std::max(1, std::min(threads, H));
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) {
    pool.emplace_back(castRows, H * t / workers, H * (t + 1) / workers);
  }
  castRows(0, H / workers);
  for (std::thread& worker : pool) worker.join();
  // Noise and range in pixel order: the frame does not depend on the threads.
  std::normal_distribution<double> unit(0.0, 1.0);
  for (float& z : image.depth_m) {
    if (std::isnan(z)) continue;
    double depth = z;
    if (config_.noise) depth = quantised(depth + axialSigma(depth) * unit(rng_));
    z = depth >= config_.min_range && depth <= config_.max_range
            ? static_cast<float>(depth)
            : std::numeric_limits<float>::quiet_NaN();
  }
  return image;
}

}  // namespace polyhedral_exploration
