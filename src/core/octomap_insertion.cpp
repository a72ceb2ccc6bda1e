#include "polyhedral_exploration/core/octomap_insertion.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace polyhedral_exploration {

void OctomapConfig::validate() const {
  const auto require = [](const char* name, double value, double low, double high) {
    if (!(std::isfinite(value) && value > low && value < high)) {
      throw std::invalid_argument(std::string(name) + " is " + std::to_string(value) +
                                  "; allowed: (" + std::to_string(low) + ", " +
                                  std::to_string(high) + ")");
    }
  };
  require("resolution", resolution, 0.001, 10.0);
  require("prob_hit", prob_hit, 0.5, 1.0);
  require("prob_miss", prob_miss, 0.0, 0.5);
  require("clamping_min", clamping_min, 0.0, 0.5);
  require("clamping_max", clamping_max, 0.5, 1.0);
}

octomap::OcTree makeOcTree(const OctomapConfig& config) {
  config.validate();
  octomap::OcTree tree(config.resolution);
  tree.setProbHit(config.prob_hit);
  tree.setProbMiss(config.prob_miss);
  tree.setClampingThresMin(config.clamping_min);
  tree.setClampingThresMax(config.clamping_max);
  return tree;
}

OctomapInsertion insertScanGrid(octomap::OcTree* tree, const ScanGrid& grid,
                                const Eigen::Isometry3d& T_world_camera, int stride) {
  if (stride < 1) throw std::invalid_argument("stride must be at least 1");
  const Eigen::Vector3d origin_d = T_world_camera.translation();
  const octomap::point3d origin(origin_d.x(), origin_d.y(), origin_d.z());
  octomap::KeySet free_cells, occupied_cells;
  octomap::KeyRay ray;
  OctomapInsertion report;
  for (int row = 0; row < grid.height; row += stride) {
    for (int col = 0; col < grid.width; col += stride) {
      const int i = grid.index(col, row);
      const Eigen::Vector3d p = T_world_camera * grid.points_camera[i].cast<double>();
      const octomap::point3d end(p.x(), p.y(), p.z());
      ++report.rays;
      if (tree->computeRayKeys(origin, end, ray)) free_cells.insert(ray.begin(), ray.end());
      octomap::OcTreeKey key;
      if (!tree->coordToKeyChecked(end, key)) continue;
      if (grid.missing[i]) {
        free_cells.insert(key);  // the ray's end is seen free too: no surface there
      } else {
        occupied_cells.insert(key);
        ++report.measured_rays;
      }
    }
  }
  for (const octomap::OcTreeKey& key : free_cells) {
    if (occupied_cells.count(key) != 0) continue;
    tree->updateNode(key, false, true);
    ++report.free_voxels;
  }
  for (const octomap::OcTreeKey& key : occupied_cells) tree->updateNode(key, true, true);
  tree->updateInnerOccupancy();
  report.occupied_voxels = occupied_cells.size();
  return report;
}

}  // namespace polyhedral_exploration
