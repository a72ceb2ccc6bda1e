// Axis-aligned boxes as closed, outward-oriented typed polyhedra, and the map config to union them
// exactly: the synthetic maps of the world-map and planner tests and the planner benchmark.
#pragma once

#include <array>

#include <Eigen/Core>

#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {
namespace testing {

// Face k of the six (-x, +x, -y, +y, -z, +z) gets types[k] (both its triangles).
inline Polyhedron boxPolyhedron(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                const std::array<FaceType, 6>& types) {
  Polyhedron box;
  for (int i = 0; i < 8; ++i) {
    box.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                              i & 4 ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int k = 0; k < 6; ++k) {
    const auto& q = quads[k];
    box.faces.push_back({q[0], q[1], q[2]});
    box.faces.push_back({q[0], q[2], q[3]});
    box.face_types.push_back(types[k]);
    box.face_types.push_back(types[k]);
  }
  return box;
}

inline std::array<FaceType, 6> allOf(FaceType type) { return {type, type, type, type, type, type}; }

// A map config that unions every scan wherever it reaches (no keyframe rule, no change test, no
// far-frontier erosion): exact bookkeeping for synthetic scenes.
inline WorldMapConfig unionEverythingConfig(double block_size) {
  WorldMapConfig config;
  config.block_size = block_size;
  config.change_tolerance = 0.0;
  config.keyframe_distance = 0.0;
  config.keyframe_angle = 0.0;
  config.far_frontier_erosion = 0.0;
  return config;
}

}  // namespace testing
}  // namespace polyhedral_exploration
