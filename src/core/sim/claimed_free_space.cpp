#include "polyhedral_exploration/core/sim/claimed_free_space.h"

#include <cmath>
#include <vector>

#include "polyhedral_exploration/core/sim/holonomic_robot.h"
#include "polyhedral_exploration/core/sim/observability.h"

namespace polyhedral_exploration {

ClaimedFreeSpace claimedFreeSpace(const FreeSpaceTest& is_free, const SceneMesh& scene,
                                  const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& start,
                                  double voxel_m, double margin_m) {
  ObservabilityConfig reach;
  reach.robot_radius = margin_m;  // a point's clearance, not a robot's
  reach.voxel = voxel_m;
  reach.viewpoint_spacing = voxel_m;  // every reached voxel
  const std::vector<Eigen::Vector3f> reached = reachableViewpoints(scene, bounds, start, reach);
  const Eigen::Vector3i n = ((bounds.sizes() / voxel_m).array().floor()).cast<int>().max(1);
  const auto indexOf = [&](const Eigen::Vector3i& v) {
    return (static_cast<size_t>(v.z()) * n.y() + v.y()) * n.x() + v.x();
  };
  std::vector<uint8_t> is_reached(static_cast<size_t>(n.x()) * n.y() * n.z(), 0);
  for (const Eigen::Vector3f& c : reached) {
    const Eigen::Vector3i v =
        ((c.cast<double>() - bounds.min()) / voxel_m).array().floor().cast<int>();
    is_reached[indexOf(v)] = 1;
  }
  const SceneClearance clearance(scene);
  const double volume = voxel_m * voxel_m * voxel_m;
  ClaimedFreeSpace result;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        ++result.voxels;
        const Eigen::Vector3d centre =
            bounds.min() + voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        if (!is_free(centre)) continue;
        result.free_m3 += volume;
        if (!is_reached[indexOf({i, j, k})] && clearance.distance(centre) >= margin_m) {
          result.claimed_m3 += volume;
        }
      }
    }
  }
  return result;
}

ClaimedFreeSpace claimedFreeSpace(const FreeSpaceGeometry& map, const SceneMesh& scene,
                                  const Eigen::AlignedBox3d& bounds, const Eigen::Vector3d& start,
                                  double voxel_m, double margin_m) {
  return claimedFreeSpace([&map](const Eigen::Vector3d& p) { return map.isFree(p); }, scene, bounds,
                          start, voxel_m, margin_m);
}

}  // namespace polyhedral_exploration
