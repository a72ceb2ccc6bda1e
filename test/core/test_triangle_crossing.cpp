// Crossing faces: the same pairs as CGAL's self-intersection test, and pairs of unchanged faces
// left out.
#include <gtest/gtest.h>

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "polyhedral_exploration/core/triangle_crossing.h"

namespace polyhedral_exploration {
namespace {

using Face = SurfaceMesh::Face_index;
using FacePairs = std::vector<std::pair<Face, Face>>;

// Appends the box [lo, lo + 1]^3 (12 outward triangles) to `mesh`.
void addUnitBox(const Kernel::Vector_3& lo, SurfaceMesh* mesh) {
  SurfaceMesh::Vertex_index v[8];
  for (int i = 0; i < 8; ++i)
    v[i] = mesh->add_vertex(Kernel::Point_3(i & 1, (i >> 1) & 1, (i >> 2) & 1) + lo);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh->add_face(v[q[0]], v[q[1]], v[q[2]]);
    mesh->add_face(v[q[0]], v[q[2]], v[q[3]]);
  }
}

FacePairs sorted(FacePairs pairs) {
  for (auto& p : pairs) {
    if (p.second < p.first) std::swap(p.first, p.second);
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

FacePairs cgalCrossings(const SurfaceMesh& mesh) {
  FacePairs pairs;
  CGAL::Polygon_mesh_processing::self_intersections(mesh, std::back_inserter(pairs));
  return sorted(pairs);
}

TEST(CrossingFacesOutside, FindsWhatCgalFindsInInterpenetratingBoxes) {
  SurfaceMesh mesh;
  addUnitBox(Kernel::Vector_3(0, 0, 0), &mesh);
  addUnitBox(Kernel::Vector_3(0.5, 0.25, 0.3), &mesh);
  const FacePairs expected = cgalCrossings(mesh);
  ASSERT_FALSE(expected.empty());
  EXPECT_EQ(sorted(crossingFacesOutside(mesh, SurfaceMesh())), expected);
}

TEST(CrossingFacesOutside, ValidBoxHasNone) {
  // Faces sharing a vertex or an edge do not cross.
  SurfaceMesh mesh;
  addUnitBox(Kernel::Vector_3(0, 0, 0), &mesh);
  EXPECT_TRUE(cgalCrossings(mesh).empty());
  EXPECT_TRUE(crossingFacesOutside(mesh, SurfaceMesh()).empty());
}

TEST(CrossingFacesOutside, FoldedEdgeIsACrossing) {
  // Two triangles on one edge, folded flat onto each other.
  SurfaceMesh mesh;
  const auto p = mesh.add_vertex(Kernel::Point_3(0, 0, 0));
  const auto q = mesh.add_vertex(Kernel::Point_3(1, 0, 0));
  const auto r = mesh.add_vertex(Kernel::Point_3(0.3, 1, 0));
  const auto s = mesh.add_vertex(Kernel::Point_3(0.6, 0.8, 0));
  mesh.add_face(p, q, r);
  mesh.add_face(q, p, s);
  EXPECT_EQ(cgalCrossings(mesh).size(), 1u);
  EXPECT_EQ(crossingFacesOutside(mesh, SurfaceMesh()).size(), 1u);
}

TEST(CrossingFacesOutside, PairsOfUnchangedFacesAreNotTested) {
  SurfaceMesh first, mesh;
  addUnitBox(Kernel::Vector_3(0, 0, 0), &first);
  addUnitBox(Kernel::Vector_3(0, 0, 0), &mesh);
  addUnitBox(Kernel::Vector_3(0.5, 0.25, 0.3), &mesh);
  // Every crossing has a face of the second box, which is new: all are found.
  EXPECT_EQ(sorted(crossingFacesOutside(mesh, first)), cgalCrossings(mesh));
  // Given as unchanged, the whole mesh is not tested (the caller vouches for it).
  EXPECT_TRUE(crossingFacesOutside(mesh, mesh).empty());
}

}  // namespace
}  // namespace polyhedral_exploration
