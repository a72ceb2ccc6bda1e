// Block re-simplification: small type regions take the type of the region around them; only what
// an operation changed is simplified again.
#include <gtest/gtest.h>

#include <CGAL/Polygon_mesh_processing/measure.h>

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <vector>

#include "polyhedral_exploration/core/block_simplification.h"

namespace polyhedral_exploration {
namespace {

constexpr int kCells = 10;         // a flat sheet of 10 x 10 square cells ...
constexpr double kCellEdge = 0.1;  // ... of 0.1 m: 0.01 m^2 each, two triangles per cell

// The sheet in the z = 0 plane, cell (i, j) typed cell_type(i, j).
SurfaceMesh sheet(const std::function<FaceType(int, int)>& cell_type) {
  SurfaceMesh mesh;
  std::vector<SurfaceMesh::Vertex_index> v;
  for (int j = 0; j <= kCells; ++j) {
    for (int i = 0; i <= kCells; ++i)
      v.push_back(mesh.add_vertex(Kernel::Point_3(i * kCellEdge, j * kCellEdge, 0.0)));
  }
  FaceTypeMap types = faceTypeMap(mesh);
  auto at = [&](int i, int j) { return v[j * (kCells + 1) + i]; };
  for (int j = 0; j < kCells; ++j) {
    for (int i = 0; i < kCells; ++i) {
      const uint8_t type = static_cast<uint8_t>(cell_type(i, j));
      types[mesh.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1))] = type;
      types[mesh.add_face(at(i, j), at(i + 1, j + 1), at(i, j + 1))] = type;
    }
  }
  return mesh;
}

// Type of cell (i, j): that of its first triangle (both triangles must agree).
FaceType cellType(const SurfaceMesh& mesh, int i, int j) {
  const auto first = SurfaceMesh::Face_index(2 * (j * kCells + i));
  const auto second = SurfaceMesh::Face_index(2 * (j * kCells + i) + 1);
  EXPECT_EQ(faceTypeOf(mesh, first), faceTypeOf(mesh, second)) << "cell " << i << ", " << j;
  return faceTypeOf(mesh, first);
}

int cellsOf(const SurfaceMesh& mesh, FaceType type) {
  int count = 0;
  for (int j = 0; j < kCells; ++j) {
    for (int i = 0; i < kCells; ++i) count += cellType(mesh, i, j) == type ? 1 : 0;
  }
  return count;
}

TEST(AbsorbSmallRegions, FrontierSpeckOnSurfaceBecomesSurfaceAndLargeRegionStays) {
  // One frontier cell (0.01 m^2) and a 3 x 3 frontier patch (0.09 m^2) in obstacle.
  SurfaceMesh mesh = sheet([](int i, int j) {
    const bool speck = i == 2 && j == 2;
    const bool patch = i >= 5 && i <= 7 && j >= 5 && j <= 7;
    return speck || patch ? FaceType::kFrontierFar : FaceType::kObstacle;
  });
  const std::vector<Kernel::Point_3> before(mesh.points().begin(), mesh.points().end());
  EXPECT_EQ(absorbSmallRegions(0.02, &mesh), 1);
  EXPECT_EQ(cellType(mesh, 2, 2), FaceType::kObstacle);
  EXPECT_EQ(cellsOf(mesh, FaceType::kFrontierFar), 9);
  // Only types change.
  EXPECT_EQ(std::vector<Kernel::Point_3>(mesh.points().begin(), mesh.points().end()), before);
}

TEST(AbsorbSmallRegions, SurfaceSpeckInFrontierTakesTheKindItBordersMost) {
  // An obstacle cell with far frontier on three sides and occlusion frontier on one.
  SurfaceMesh mesh = sheet([](int i, int j) {
    if (i == 4 && j == 4) return FaceType::kObstacle;
    return j == 5 && i == 4 ? FaceType::kFrontierOcclusion : FaceType::kFrontierFar;
  });
  EXPECT_EQ(absorbSmallRegions(0.02, &mesh), 1);
  EXPECT_EQ(cellType(mesh, 4, 4), FaceType::kFrontierFar);
  EXPECT_EQ(cellType(mesh, 4, 5), FaceType::kFrontierOcclusion);
}

TEST(AbsorbSmallRegions, SpeckBesideABlockWallOrTwoRegionsStays) {
  // Column 0 is a block wall: a frontier cell beside it stays (it borders two other regions, one a
  // wall); a frontier cell away from it goes.
  SurfaceMesh mesh = sheet([](int i, int j) {
    if (i == 0) return FaceType::kBlockBoundary;
    if ((i == 1 && j == 5) || (i == 6 && j == 6)) return FaceType::kFrontierFar;
    return FaceType::kObstacle;
  });
  EXPECT_EQ(absorbSmallRegions(0.02, &mesh), 1);
  EXPECT_EQ(cellType(mesh, 1, 5), FaceType::kFrontierFar);  // touches the wall
  EXPECT_EQ(cellType(mesh, 6, 6), FaceType::kObstacle);
  EXPECT_EQ(cellsOf(mesh, FaceType::kBlockBoundary), kCells);  // walls never change
}

TEST(AbsorbSmallRegions, NestedSpecksResolveFromTheInsideOut) {
  // An obstacle cell inside a ring of frontier (8 cells) inside obstacle: with 0.1 m^2, the inner
  // cell joins the ring first, then the ring (now 0.09 m^2, all frontier) joins the surface.
  SurfaceMesh mesh = sheet([](int i, int j) {
    const bool ring = i >= 3 && i <= 5 && j >= 3 && j <= 5 && !(i == 4 && j == 4);
    return ring ? FaceType::kFrontierSide : FaceType::kObstacle;
  });
  EXPECT_EQ(absorbSmallRegions(0.1, &mesh), 2);
  EXPECT_EQ(cellsOf(mesh, FaceType::kObstacle), kCells * kCells);
}

TEST(AbsorbSmallRegions, OffAtZero) {
  SurfaceMesh mesh = sheet(
      [](int i, int j) { return i == 2 && j == 2 ? FaceType::kFrontierFar : FaceType::kObstacle; });
  EXPECT_EQ(absorbSmallRegions(0.0, &mesh), 0);
  EXPECT_EQ(cellType(mesh, 2, 2), FaceType::kFrontierFar);
}

constexpr int kBoxCells = 6;  // a 1 m box, each side a grid of 6 x 6 cells, inside block [0, 4]^3

// The box [1.5, 2.5]^3, closed and outward-oriented, every face an obstacle.
SurfaceMesh griddedBox() {
  SurfaceMesh mesh;
  std::map<std::array<int, 3>, SurfaceMesh::Vertex_index> lattice;
  auto at = [&](const std::array<int, 3>& c) {
    auto it = lattice.find(c);
    if (it != lattice.end()) return it->second;
    const double step = 1.0 / kBoxCells;
    const auto v =
        mesh.add_vertex(Kernel::Point_3(1.5 + c[0] * step, 1.5 + c[1] * step, 1.5 + c[2] * step));
    lattice.emplace(c, v);
    return v;
  };
  FaceTypeMap types = faceTypeMap(mesh);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    for (int side : {0, kBoxCells}) {
      for (int i = 0; i < kBoxCells; ++i) {
        for (int j = 0; j < kBoxCells; ++j) {
          std::array<SurfaceMesh::Vertex_index, 4> q;
          const int corner[4][2] = {{i, j}, {i + 1, j}, {i + 1, j + 1}, {i, j + 1}};
          for (int k = 0; k < 4; ++k) {
            std::array<int, 3> c{};
            c[axis] = side;
            c[u] = corner[k][0];
            c[w] = corner[k][1];
            q[k] = at(c);
          }
          if (side == 0) std::swap(q[1], q[3]);  // the normal e_u x e_w = e_axis points in
          types[mesh.add_face(q[0], q[1], q[2])] = static_cast<uint8_t>(FaceType::kObstacle);
          types[mesh.add_face(q[0], q[2], q[3])] = static_cast<uint8_t>(FaceType::kObstacle);
        }
      }
    }
  }
  return mesh;
}

std::vector<Kernel::Point_3> sortedPoints(const SurfaceMesh& mesh) {
  std::vector<Kernel::Point_3> points;
  for (auto v : mesh.vertices()) points.push_back(mesh.point(v));
  std::sort(points.begin(), points.end());
  return points;
}

const Kernel::Iso_cuboid_3 kBlock(0.0, 0.0, 0.0, 4.0, 4.0, 4.0);
const SimplifyTolerance kTolerance{0.01, 0.05, 0.02, 0.02};

TEST(SimplifyBlockMesh, GriddedBoxIsAValidStartAndSimplifiesWhenNothingIsSettled) {
  SurfaceMesh mesh = griddedBox();
  ASSERT_TRUE(CGAL::is_closed(mesh));
  ASSERT_NEAR(CGAL::Polygon_mesh_processing::volume(mesh), 1.0, 1e-12);
  EXPECT_GT(simplifyBlockMesh(kBlock, kTolerance, {}, &mesh), 0);
  EXPECT_LT(mesh.number_of_faces(), 50u);  // of 432: flat sides need few triangles
  EXPECT_NEAR(CGAL::Polygon_mesh_processing::volume(mesh), 1.0, 1e-9);
}

TEST(SimplifyBlockMesh, SettledMeshStaysAsItIs) {
  SurfaceMesh mesh = griddedBox();
  const auto settled = sortedPoints(mesh);
  EXPECT_EQ(simplifyBlockMesh(kBlock, kTolerance, {}, &mesh, &settled), 0);
  EXPECT_EQ(mesh.number_of_faces(), 432u);
}

TEST(SimplifyBlockMesh, OnlyTheNeighbourhoodOfANewVertexIsSimplified) {
  SurfaceMesh mesh = griddedBox();
  const auto all = sortedPoints(mesh);
  // The centre of the top side (z = 2.5) is new: it and its neighbours two edges around may go.
  const Kernel::Point_3 centre(2.0, 2.0, 2.5);
  std::vector<Kernel::Point_3> settled;
  for (const auto& p : all) {
    if (p != centre) settled.push_back(p);
  }
  ASSERT_EQ(settled.size() + 1, all.size());
  EXPECT_GT(simplifyBlockMesh(kBlock, kTolerance, {}, &mesh, &settled), 0);
  const auto after = sortedPoints(mesh);
  EXPECT_LT(after.size(), all.size());
  for (const auto& p : all) {
    // Farther than two cells from the centre, or on another side: untouched.
    const double step = 1.0 / kBoxCells;
    const bool near =
        p.z() == 2.5 && std::abs(p.x() - 2.0) < 2.5 * step && std::abs(p.y() - 2.0) < 2.5 * step;
    if (!near) {
      EXPECT_TRUE(std::binary_search(after.begin(), after.end(), p)) << p;
    }
  }
}

TEST(SimplifyBlockMesh, FacesRetypedBySmallRegionAbsorptionCountAsChanged) {
  // A frontier speck (one cell, 1/36 m^2) on the settled box is absorbed into the surface; around
  // it, the box simplifies.
  SimplifyTolerance tolerance = kTolerance;
  tolerance.min_region_m2 = 0.05;
  SurfaceMesh mesh = griddedBox();
  const auto settled = sortedPoints(mesh);
  FaceTypeMap types = faceTypeMap(mesh);
  types[SurfaceMesh::Face_index(0)] = static_cast<uint8_t>(FaceType::kFrontierFar);
  types[SurfaceMesh::Face_index(1)] = static_cast<uint8_t>(FaceType::kFrontierFar);
  EXPECT_GT(simplifyBlockMesh(kBlock, tolerance, {}, &mesh, &settled), 0);
  for (auto f : mesh.faces()) EXPECT_EQ(faceTypeOf(mesh, f), FaceType::kObstacle);
}

TEST(SimplifyBlockMesh, FrontierInsideAnObstacleSimplifiesWithinTheFrontierTolerance) {
  // A frontier patch (4 x 4 cells) inside the box's observed top side (z = 2.5), its 9 inner
  // vertices pushed into the box by 0, 1.5 or 3 cm: more than the obstacle tolerance (1 cm), less
  // than the frontier one (5 cm). The last of them can only collapse onto the patch's border, which
  // touches the obstacle; a collapse changes only the faces around the vertex it removes, so that
  // collapse is held to the frontier tolerance and goes (held to the obstacle one, as it was, it
  // stayed). The obstacle faces stay exactly on the top.
  SurfaceMesh mesh = griddedBox();
  FaceTypeMap types = faceTypeMap(mesh);
  const double step = 1.0 / kBoxCells;
  auto inPatch = [&](const Kernel::Point_3& p) {  // cells 1..4 of the top, both ways
    return p.z() == 2.5 && p.x() >= 1.5 + step - 1e-12 && p.x() <= 1.5 + 5 * step + 1e-12 &&
           p.y() >= 1.5 + step - 1e-12 && p.y() <= 1.5 + 5 * step + 1e-12;
  };
  for (auto f : mesh.faces()) {
    bool patch = true;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      patch = patch && inPatch(mesh.point(v));
    if (patch) types[f] = static_cast<uint8_t>(FaceType::kFrontierFar);
  }
  int pushed = 0;
  for (auto v : mesh.vertices()) {
    const Kernel::Point_3 p = mesh.point(v);
    const bool inner = inPatch(p) && p.x() > 1.5 + 1.5 * step && p.x() < 1.5 + 4.5 * step &&
                       p.y() > 1.5 + 1.5 * step && p.y() < 1.5 + 4.5 * step;
    if (!inner) continue;
    mesh.point(v) = Kernel::Point_3(p.x(), p.y(), 2.5 - 0.015 * (pushed % 3));
    ++pushed;
  }
  ASSERT_EQ(pushed, 9);
  EXPECT_GT(simplifyBlockMesh(kBlock, kTolerance, {}, &mesh), 0);
  int below_the_top = 0, frontier_faces = 0;
  for (auto v : mesh.vertices()) {
    const Kernel::Point_3& p = mesh.point(v);
    if (p.z() < 2.5 && p.z() > 2.4) ++below_the_top;
  }
  for (auto f : mesh.faces()) {
    if (faceTypeOf(mesh, f) != FaceType::kObstacle) {
      ++frontier_faces;
      continue;
    }
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      const Kernel::Point_3& p = mesh.point(v);
      if (p.z() > 2.4) {
        EXPECT_EQ(p.z(), 2.5) << "an obstacle face on the top moved";
      }
    }
  }
  EXPECT_EQ(below_the_top, 0);
  EXPECT_GT(frontier_faces, 0);
}

}  // namespace
}  // namespace polyhedral_exploration
