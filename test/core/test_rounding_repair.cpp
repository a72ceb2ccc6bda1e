// pushApartRoundedCrossings: a vertex that rounding puts on the wrong side of a face it nearly
// touches is pushed back to its exact side, and the mesh stops crossing itself.
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "polyhedral_exploration/core/rounding_repair.h"

namespace polyhedral_exploration {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using EPoint = ExactKernel::Point_3;

// Two tetrahedra: A with its top face F = (p0, p1, p2) on a tilted plane, and C hanging above F
// with its lowest vertex `apex` (index 4) a hair above F's interior.
std::vector<EPoint> twoTetrahedra(const EPoint& apex) {
  return {EPoint(0.1, 0.2, 0.3),
          EPoint(1.3, 0.1, 0.7),
          EPoint(0.4, 1.1, 0.9),
          EPoint(0.5, 0.4, -0.8),
          apex,
          EPoint(0.5, 0.4, 1.6),
          EPoint(0.8, 0.5, 1.7),
          EPoint(0.6, 0.7, 1.8)};
}
const std::array<std::array<int, 3>, 8> kFaces = {{
    {0, 1, 2},
    {0, 3, 1},
    {1, 3, 2},
    {2, 3, 0},  // A, outward (F = 0 1 2 faces up)
    {4, 6, 5},
    {4, 7, 6},
    {4, 5, 7},
    {5, 6, 7},  // C
}};

SurfaceMesh rounded(const std::vector<EPoint>& points) {
  SurfaceMesh mesh;
  for (const EPoint& p : points)
    mesh.add_vertex(
        Kernel::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
  for (const auto& f : kFaces) {
    mesh.add_face(SurfaceMesh::Vertex_index(f[0]), SurfaceMesh::Vertex_index(f[1]),
                  SurfaceMesh::Vertex_index(f[2]));
  }
  return mesh;
}

TEST(RoundingRepair, VertexRoundedThroughANearlyTouchingFaceIsPushedBack) {
  const std::vector<EPoint> base = twoTetrahedra(EPoint(0, 0, 0));
  const auto normal = CGAL::cross_product(base[1] - base[0], base[2] - base[0]);
  // Search candidate apexes (points of F's interior lifted by 1e-20 of the normal) for one that
  // rounding puts below F; about half of them are.
  bool found = false;
  for (int i = 1; i <= 40 && !found; ++i) {
    const double w = 0.2 + 0.01 * i;
    const EPoint inside = CGAL::barycenter(base[0], w, base[1], 0.3, base[2], 0.7 - w + 0.3);
    const EPoint apex = inside + normal * ExactKernel::FT(1e-20);
    const std::vector<EPoint> exact = twoTetrahedra(apex);
    ASSERT_EQ(CGAL::orientation(exact[0], exact[1], exact[2], exact[4]), CGAL::POSITIVE);
    SurfaceMesh mesh = rounded(exact);
    const auto& p = mesh.points();
    const auto v = SurfaceMesh::Vertex_index(4);
    if (CGAL::orientation(p[SurfaceMesh::Vertex_index(0)], p[SurfaceMesh::Vertex_index(1)],
                          p[SurfaceMesh::Vertex_index(2)], p[v]) != CGAL::NEGATIVE) {
      continue;
    }
    found = true;
    ASSERT_TRUE(PMP::does_self_intersect(mesh)) << "rounded through F, C must cross it";
    const Kernel::Point_3 before = mesh.point(v);
    EXPECT_TRUE(pushApartRoundedCrossings(exact, &mesh));
    EXPECT_FALSE(PMP::does_self_intersect(mesh));
    EXPECT_EQ(CGAL::orientation(mesh.point(SurfaceMesh::Vertex_index(0)),
                                mesh.point(SurfaceMesh::Vertex_index(1)),
                                mesh.point(SurfaceMesh::Vertex_index(2)), mesh.point(v)),
              CGAL::POSITIVE);
    EXPECT_LT(std::sqrt(CGAL::squared_distance(before, mesh.point(v))), 1e-7);
    for (int other : {0, 1, 2, 3, 5, 6, 7}) {  // nothing else moved
      const auto w_index = SurfaceMesh::Vertex_index(other);
      EXPECT_EQ(mesh.point(w_index), rounded(exact).point(w_index));
    }
  }
  ASSERT_TRUE(found) << "no candidate apex was rounded through F";
}

TEST(RoundingRepair, ValidMeshIsLeftAlone) {
  const std::vector<EPoint> base = twoTetrahedra(EPoint(0.6, 0.5, 1.2));
  SurfaceMesh mesh = rounded(base);
  const SurfaceMesh copy = mesh;
  EXPECT_TRUE(pushApartRoundedCrossings(base, &mesh));
  for (auto v : mesh.vertices()) EXPECT_EQ(mesh.point(v), copy.point(v));
}

}  // namespace
}  // namespace polyhedral_exploration
