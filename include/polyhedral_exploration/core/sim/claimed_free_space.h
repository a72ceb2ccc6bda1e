// Free space a map claims through a scene's surfaces: the evaluation's measure of a map that
// "sees through walls". On a grid over the bounds, a voxel the map holds free counts as claimed
// through a surface when its centre lies more than a margin from the scene and cannot be reached
// from the start without passing nearer than that margin to the scene: behind a wall or inside a
// solid, where no sensor in the reachable space could have seen free space.
#pragma once

#include <functional>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/free_space_geometry.h"
#include "polyhedral_exploration/core/sim/scene_mesh.h"

namespace polyhedral_exploration {

struct ClaimedFreeSpace {
  double free_m3 = 0.0;     // the map's free space within the bounds (voxel centres inside it)
  double claimed_m3 = 0.0;  // of it, claimed through the scene's surfaces
  long voxels = 0;          // grid voxels tested
};

// Whether a map holds a point (world frame, metres) as free space.
using FreeSpaceTest = std::function<bool(const Eigen::Vector3d&)>;

// Throws std::invalid_argument when the start lies outside the bounds or within `margin_m` of the
// scene, or the grid would exceed 5e7 voxels.
ClaimedFreeSpace claimedFreeSpace(const FreeSpaceTest& is_free, const SceneMesh& scene,
                                  const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& start,
                                  double voxel_m, double margin_m);

// The same for a polyhedral map: the inside of its blocks is its free space.
ClaimedFreeSpace claimedFreeSpace(const FreeSpaceGeometry& map, const SceneMesh& scene,
                                  const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& start,
                                  double voxel_m, double margin_m);

}  // namespace polyhedral_exploration
