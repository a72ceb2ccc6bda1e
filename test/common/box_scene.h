// Scene meshes of axis-aligned boxes for the simulator's tests. Header-only test helper.
#pragma once

#include <Eigen/Core>

#include "polyhedral_exploration/core/sim/scene_mesh.h"

namespace polyhedral_exploration {
namespace testing {

// Appends the box [lo, hi] as 12 triangles (either side may be seen).
inline void appendBox(SceneMesh* scene, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const uint32_t base = static_cast<uint32_t>(scene->vertices.size());
  for (int i = 0; i < 8; ++i) {
    scene->vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                                 i & 4 ? hi.z() : lo.z());
  }
  const uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    scene->triangles.push_back({base + q[0], base + q[1], base + q[2]});
    scene->triangles.push_back({base + q[0], base + q[2], base + q[3]});
  }
}

}  // namespace testing
}  // namespace polyhedral_exploration
