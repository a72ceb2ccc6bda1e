// Axis-aligned boxes as closed, outward-oriented typed polyhedra (also with a vertex inserted on an
// edge), and the map config to union them exactly: the synthetic maps of the world-map, welding and
// planner tests and the planner benchmark.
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

// Inserts a vertex on edge (a, b) of `mesh`, `offset_m` from a, splitting both faces on the edge;
// returns it. With a tiny offset: the cluster of vertices an ulp apart that welding removes.
inline int insertVertexOnEdge(int a, int b, double offset_m, Polyhedron* mesh) {
  const int m = mesh->vertexCount();
  const Eigen::Vector3d from = mesh->vertices[a], to = mesh->vertices[b];
  mesh->vertices.push_back(from + (to - from).normalized() * offset_m);
  const int faces = mesh->faceCount();
  for (int f = 0; f < faces; ++f) {
    const std::array<int, 3> face = mesh->faces[f];
    for (int k = 0; k < 3; ++k) {
      const int x = face[k], y = face[(k + 1) % 3], z = face[(k + 2) % 3];
      if (!((x == a && y == b) || (x == b && y == a))) continue;
      mesh->faces[f] = {x, m, z};
      mesh->faces.push_back({m, y, z});
      mesh->face_types.push_back(mesh->face_types[f]);
      break;
    }
  }
  return m;
}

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
