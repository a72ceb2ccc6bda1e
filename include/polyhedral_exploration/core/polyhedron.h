// Stage 4 of scan -> polyhedron: the closed polyhedron of observed free space (thesis 3.8) and its
// move into the world frame (thesis 3.9, Eq. 3.8).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "polyhedral_exploration/core/face_type.h"
#include "polyhedral_exploration/core/grid_mesh.h"

namespace polyhedral_exploration {

// An indexed triangle mesh with a type per face. Faces are counter-clockwise seen from outside
// (normals point out of the free space). Coordinates in metres, in the frame the producer names.
// A key for the directed edge (a, b) between vertices a and b of a polyhedron (for hash sets and
// maps of edges).
inline uint64_t directedEdgeKey(int a, int b) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

struct Polyhedron {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  std::vector<FaceType> face_types;

  int faceCount() const { return static_cast<int>(faces.size()); }
  int vertexCount() const { return static_cast<int>(vertices.size()); }
  // Number of faces of each type, indexed by the type code.
  std::array<int, kFaceTypeCount> faceTypeCounts() const;
};

// Thesis Scenario 7: the grid mesh's faces (camera frame) and, when connect_origin is true, one
// frontier-side face joining every border edge to the camera origin, which closes the polyhedron.
// Without it (thesis -o) the result is the open surface.
Polyhedron buildScanPolyhedron(const GridMesh& mesh, bool connect_origin);

// Thesis Eq. 3.8: P_W = T + R P_C for every vertex.
void transformPolyhedron(const Eigen::Isometry3d& T_world_camera, Polyhedron* polyhedron);

}  // namespace polyhedral_exploration
