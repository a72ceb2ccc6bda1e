// What of a scene's surface a depth camera on the robot could observe: the ground truth an
// exploration run is measured against. The surface is sampled uniformly; a sample counts as
// observable when the camera could see it from somewhere: from the reachable free space (every
// place the robot's sphere fits, connected to its start, within the bounds), looking level in any
// direction, or from the poses of a trajectory (NICE-SLAM culls its meshes that way). Seen means
// within the camera's range and vertical field of view, at an incidence the camera still returns,
// and with nothing in between.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/sim/ray_caster.h"
#include "polyhedral_exploration/core/sim/scene_mesh.h"

namespace polyhedral_exploration {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // unit, of the triangle each sample lies on
  double area_m2 = 0.0;                  // of the surface sampled
};

// About `per_m2` samples a square metre, uniform over the scene's triangles that lie within
// `bounds` (a triangle's share of the samples in proportion to its area; seeded). Samples outside
// the bounds are dropped.
SurfaceSamples sampleSurface(const SceneMesh& scene, const Eigen::AlignedBox3d& bounds,
                             double per_m2, uint32_t seed);

struct ObservabilityConfig {
  double robot_radius = 0.2;       // metres: the reachable space keeps this clear of the scene
  double voxel = 0.1;              // metres: the grid the reachable space is found on
  double viewpoint_spacing = 0.3;  // metres: the reachable voxels kept as viewpoints
  double min_range = 0.5;          // metres of optical-axis depth
  double max_range = 4.5;
  double half_vertical_fov = 24.6;    // degrees: the camera's (level) vertical half field of view
  double max_incidence_angle = 80.0;  // degrees
  int max_candidates = 64;            // viewpoints tried per sample, nearest first
  int threads = 2;
};

// The reachable viewpoints: centres of the grid's voxels within `bounds` at least robot_radius
// from the scene, connected (6-neighbours) to the voxel of `start`, every viewpoint_spacing.
// Throws std::invalid_argument when the start lies outside the bounds or too near the scene.
std::vector<Eigen::Vector3f> reachableViewpoints(const SceneMesh& scene,
                                                 const Eigen::AlignedBox3d& bounds,
                                                 const Eigen::Vector3d& start,
                                                 const ObservabilityConfig& config);

// Per sample: whether a level camera at one of the viewpoints (turned towards it) sees it.
std::vector<uint8_t> observableFromViewpoints(const RayCaster& scene, const SurfaceSamples& samples,
                                              const std::vector<Eigen::Vector3f>& viewpoints,
                                              const ObservabilityConfig& config);

// A sample no pose (viewpoint) sees.
constexpr uint32_t kNotSeen = std::numeric_limits<uint32_t>::max();

// Per sample: the index of the first of the optical-frame poses (in their order: a trajectory's
// poses in time) from which the camera (intrinsics, width x height) sees it, or kNotSeen.
std::vector<uint32_t> firstSeeingPoses(const RayCaster& scene, const SurfaceSamples& samples,
                                       const std::vector<Eigen::Isometry3d>& T_world_optical,
                                       const PinholeIntrinsics& intrinsics, int width, int height,
                                       const ObservabilityConfig& config);

}  // namespace polyhedral_exploration
