// Block re-simplification: small type regions take the type of the region around them.
#include <gtest/gtest.h>

#include <functional>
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

}  // namespace
}  // namespace polyhedral_exploration
