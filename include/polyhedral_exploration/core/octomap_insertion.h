// The voxel baseline: a depth frame inserted into an OctoMap OcTree with the same missing-data rule
// as the scans (the ScanGrid of prepareScanGrid), so that a polyhedral map and an OcTree built from
// the same frames and poses differ only in the representation.
#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/scan_grid.h"

namespace polyhedral_exploration {

struct OctomapConfig {
  double resolution = 0.05;  // metres, edge of the finest voxels
  // Sensor model (octomap_server's defaults): probability of a hit and of a miss, and the clamping
  // bounds of the log-odds.
  double prob_hit = 0.7;
  double prob_miss = 0.4;
  double clamping_min = 0.12;
  double clamping_max = 0.97;
  // Throws std::invalid_argument naming the parameter unless the values make sense.
  void validate() const;
};

// An empty OcTree of the config's resolution and sensor model.
octomap::OcTree makeOcTree(const OctomapConfig& config);

struct OctomapInsertion {
  int rays = 0;                // pixels inserted
  int measured_rays = 0;       // of them ending in an occupied voxel (measured or filled depth)
  size_t free_voxels = 0;      // distinct voxels the frame's rays crossed, marked free
  size_t occupied_voxels = 0;  // distinct voxels the frame's measured points fell in
};

// Inserts one prepared frame: every measured (or filled) pixel is a ray from the camera to its
// point, free on the way, ending in an occupied voxel; every missing pixel is a ray to its
// re-projected point (bounded or at the frontier distance), free all the way and with no occupied
// end, as the scan's frontier faces claim free space but no surface. Like insertPointCloud, a
// voxel is updated once per frame, occupied winning over free. `stride` takes every stride-th
// pixel in rows and columns (1: all).
OctomapInsertion insertScanGrid(octomap::OcTree* tree, const ScanGrid& grid,
                                const Eigen::Isometry3d& T_world_camera, int stride = 1);

}  // namespace polyhedral_exploration
