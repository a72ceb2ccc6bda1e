// A simulated Kinect: depth images of a scene, rendered by ray casting, with the sensor's range,
// its axial noise, its disparity quantisation and its missing data at grazing angles.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/sim/ray_caster.h"

namespace polyhedral_exploration {

struct DepthCameraConfig {
  int width = 640;               // pixels
  int height = 480;              // pixels
  PinholeIntrinsics intrinsics;  // pixels; the Kinect's ROS defaults
  double min_range = 0.5;        // metres of optical-axis depth; nearer: missing
  double max_range = 4.5;        // metres; farther: missing
  bool noise = true;             // axial noise and disparity quantisation (else exact depth)
  // Degrees between the viewing ray and the surface normal beyond which a pixel is missing (the
  // projected pattern does not come back from a surface seen that obliquely).
  double max_incidence_angle = 80.0;
  // The Kinect's disparity: depth z = baseline * fx / disparity, with the disparity measured in
  // steps of disparity_step pixels (1/8: the Kinect's subpixel resolution).
  double baseline = 0.075;        // metres between projector and camera
  double disparity_step = 0.125;  // pixels; 0: no quantisation
  uint32_t seed = 1;              // of the noise: the same seed, the same frames

  void validate() const;  // throws std::invalid_argument naming the field and the allowed range
};

class DepthCamera {
 public:
  explicit DepthCamera(const DepthCameraConfig& config);

  // The depth image (metres along the optical axis; NaN missing) seen from T_world_optical (the
  // optical frame: z forward, x right, y down). Rows are cast on `threads` threads; the noise is
  // drawn afterwards in pixel order, so a frame depends on the seed and the frames before it
  // only.
  DepthImage render(const RayCaster& scene, const Eigen::Isometry3d& T_world_optical,
                    int threads = 2);

  // Metres: the Kinect's axial noise at depth z (Nguyen, Izadi and Lovell 2012).
  static double axialSigma(double z_m) { return 0.0012 + 0.0019 * (z_m - 0.4) * (z_m - 0.4); }
  // The depth the Kinect reports for depth z: its disparity rounded to disparity_step.
  double quantised(double z_m) const;

  const DepthCameraConfig& config() const { return config_; }

 private:
  DepthCameraConfig config_;
  std::mt19937 rng_;
};

}  // namespace polyhedral_exploration
