// Distance from points to a triangle mesh (CGAL AABB tree): the error measure of a reduction.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace polyhedral_exploration {

struct SurfaceDistance {
  double rms_m = 0.0;
  double mean_m = 0.0;
  double max_m = 0.0;
  size_t points = 0;
};

// Euclidean distance from every point to the closest point of the mesh.
SurfaceDistance pointToMeshDistance(const std::vector<Eigen::Vector3f>& points,
                                    const std::vector<Eigen::Vector3d>& vertices,
                                    const std::vector<std::array<int, 3>>& faces);

}  // namespace polyhedral_exploration
