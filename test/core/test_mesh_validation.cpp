// The solid checks every polyhedron and map block must pass.
#include <gtest/gtest.h>

#include <algorithm>

#include "../common/box_polyhedron.h"
#include "polyhedral_exploration/core/mesh_validation.h"

namespace pe = polyhedral_exploration;

namespace {

// Box `big` with box `small` appended, the small one oriented inwards (its faces reversed).
pe::Polyhedron boxWithInvertedBox(const Eigen::Vector3d& small_lo,
                                  const Eigen::Vector3d& small_hi) {
  const auto obstacle = pe::testing::allOf(pe::FaceType::kObstacle);
  pe::Polyhedron mesh = pe::testing::boxPolyhedron({0, 0, 0}, {1, 1, 1}, obstacle);
  const pe::Polyhedron small = pe::testing::boxPolyhedron(small_lo, small_hi, obstacle);
  const int offset = mesh.vertexCount();
  mesh.vertices.insert(mesh.vertices.end(), small.vertices.begin(), small.vertices.end());
  for (int f = 0; f < small.faceCount(); ++f) {
    std::array<int, 3> face = small.faces[f];
    std::swap(face[1], face[2]);
    for (int& corner : face) corner += offset;
    mesh.faces.push_back(face);
    mesh.face_types.push_back(small.face_types[f]);
  }
  return mesh;
}

}  // namespace

TEST(MeshValidation, ABoxIsAValidSolid) {
  const pe::MeshValidity validity = pe::validateMesh(pe::testing::boxPolyhedron(
      {0, 0, 0}, {1, 2, 3}, pe::testing::allOf(pe::FaceType::kObstacle)));
  EXPECT_TRUE(validity.isValidSolid()) << validity.describe();
  EXPECT_TRUE(validity.bounds_volume);
  EXPECT_NEAR(validity.volume_m3, 6.0, 1e-12);
}

TEST(MeshValidation, AnInsideOutComponentOutsideTheRestDoesNotBoundAVolume) {
  // Closed, manifold, free of self-intersections and of positive total volume, yet not a solid:
  // the kind of block CGAL's corefinement cannot union (every later union of it failed).
  const pe::MeshValidity outside = pe::validateMesh(boxWithInvertedBox({2, 0, 0}, {2.1, 0.1, 0.1}));
  EXPECT_TRUE(outside.closed() && outside.manifold());
  EXPECT_TRUE(outside.self_intersection_checked && !outside.self_intersecting);
  EXPECT_GT(outside.volume_m3, 0.0);
  EXPECT_FALSE(outside.bounds_volume);
  EXPECT_FALSE(outside.isValidSolid());
  EXPECT_NE(outside.describe().find("does not bound a volume"), std::string::npos)
      << outside.describe();
  // The same box inside the other is a void: a volume with a cavity.
  const pe::MeshValidity inside =
      pe::validateMesh(boxWithInvertedBox({0.4, 0.4, 0.4}, {0.5, 0.5, 0.5}));
  EXPECT_TRUE(inside.bounds_volume) << inside.describe();
  EXPECT_NEAR(inside.volume_m3, 1.0 - 0.001, 1e-12);
}
