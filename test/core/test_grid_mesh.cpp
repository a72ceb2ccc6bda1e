// The triangulated pixel grid (thesis 3.4): structure, rings, typing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/grid_mesh.h"
#include "polyhedral_exploration/core/scan_grid.h"

namespace pe = polyhedral_exploration;

namespace {

pe::GridMesh meshOf(const pe::DepthImage& depth, pe::ScanPreparationConfig prep = {},
                    pe::GridTypingConfig typing = {}) {
  pe::PinholeIntrinsics k;
  k.cx = (depth.width - 1) / 2.0;
  k.cy = (depth.height - 1) / 2.0;
  return pe::GridMesh::triangulate(pe::prepareScanGrid(depth, k, prep), typing);
}

}  // namespace

TEST(GridMesh, TriangulatesEveryCellIntoTwoCounterClockwiseFaces) {
  const pe::GridMesh mesh = meshOf(pe::testing::planeDepth(9, 7, 2.0f));
  EXPECT_EQ(mesh.faceCount(), 2 * 8 * 6);
  EXPECT_EQ(mesh.vertexCount(), 63);
  EXPECT_EQ(mesh.checkConsistency(), "");
}

TEST(GridMesh, RingsAreOrderedAndBorderRingsOpen) {
  const pe::GridMesh mesh = meshOf(pe::testing::planeDepth(5, 5, 1.0f));
  pe::VertexRing ring;
  const int centre = 2 * 5 + 2;
  mesh.ring(centre, &ring);
  EXPECT_TRUE(ring.closed);
  ASSERT_EQ(ring.faces.size(), 6);  // right, down, down-right, left, up, up-left neighbours
  std::set<int> neighbours(ring.vertices.begin(), ring.vertices.end());
  EXPECT_EQ(neighbours, (std::set<int>{centre + 1, centre - 1, centre + 5, centre - 5, centre + 6,
                                       centre - 6}));
  // Counter-clockwise: consecutive ring vertices turn positively around the centre.
  for (int j = 0; j < ring.vertices.size(); ++j) {
    EXPECT_GT(pe::orient2d(mesh.pixel(centre), mesh.pixel(ring.vertices[j]),
                           mesh.pixel(ring.vertices[(j + 1) % ring.vertices.size()])),
              0);
  }
  const int border = 2;  // top row
  mesh.ring(border, &ring);
  EXPECT_FALSE(ring.closed);
  EXPECT_EQ(ring.vertices.size(), ring.faces.size() + 1);
  EXPECT_TRUE(mesh.isBorder(ring.vertices.front()) && mesh.isBorder(ring.vertices.back()));
}

TEST(GridMesh, FacesTouchingMissingDataAreFrontierFar) {
  pe::DepthImage depth = pe::testing::planeDepth(6, 6, 1.0f);
  depth.depth_m[3 * 6 + 3] = std::numeric_limits<float>::quiet_NaN();
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;
  const pe::GridMesh mesh = meshOf(depth, prep);
  int far = 0;
  for (int f = 0; f < mesh.faceSlots(); ++f) far += mesh.faceType(f) == pe::FaceType::kFrontierFar;
  EXPECT_EQ(far, 6);  // the six faces around the missing pixel
}

TEST(GridMesh, SmallHolesAreFilledNotFrontier) {
  pe::DepthImage depth = pe::testing::planeDepth(8, 8, 1.0f);
  depth.depth_m[3 * 8 + 3] = std::numeric_limits<float>::quiet_NaN();
  const pe::GridMesh mesh = meshOf(depth);  // default fill_holes fills a one-pixel dropout
  for (int f = 0; f < mesh.faceSlots(); ++f) EXPECT_EQ(mesh.faceType(f), pe::FaceType::kObstacle);
  EXPECT_FALSE(mesh.isMissing(3 * 8 + 3));
  EXPECT_NEAR(mesh.point(3 * 8 + 3).z(), 1.0f, 1e-6);
}

TEST(GridMesh, EnclosedMissingDataCanStopAtTheDepthAroundIt) {
  // A 10 x 10 px hole inside a wall whose right half is deeper, and a missing band along the top
  // border: with the option the hole lies at the deepest depth around it, the band stays at the
  // frontier distance; both stay missing data (frontier-far).
  const int w = 40, h = 30;
  pe::DepthImage depth = pe::testing::planeDepth(w, h, 1.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      if (u >= 20) depth.depth_m[v * w + u] = 1.5f;
      if ((u >= 15 && u < 25 && v >= 10 && v < 20) || v < 3) {
        depth.depth_m[v * w + u] = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
  const int hole = 15 * w + 17, band = 1 * w + 5;
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;
  for (bool bounded : {false, true}) {
    prep.bound_enclosed_missing = bounded;
    const pe::GridMesh mesh = meshOf(depth, prep);
    EXPECT_TRUE(mesh.isMissing(hole) && mesh.isMissing(band));
    EXPECT_NEAR(mesh.point(hole).z(), bounded ? 1.5f : prep.frontier_distance, 1e-5);
    EXPECT_NEAR(mesh.point(band).z(), prep.frontier_distance, 1e-5);
  }
  prep.frontier_distance = 1.2;  // never beyond the frontier distance
  EXPECT_NEAR(meshOf(depth, prep).point(hole).z(), 1.2f, 1e-5);
}

TEST(GridMesh, ADepthStepMakesAnOcclusionStrip) {
  // Left half at 1 m, right half at 2 m: the cells across the step span a depth discontinuity.
  const int w = 60, h = 50;
  pe::DepthImage depth = pe::testing::planeDepth(w, h, 1.0f);
  for (int v = 0; v < h; ++v) {
    for (int u = w / 2; u < w; ++u) depth.depth_m[v * w + u] = 2.0f;
  }
  const pe::GridMesh mesh = meshOf(depth);
  int occlusion = 0;
  for (int f = 0; f < mesh.faceSlots(); ++f) {
    if (mesh.faceType(f) != pe::FaceType::kFrontierOcclusion) continue;
    ++occlusion;
    // Every occlusion face lies in the column of cells across the step.
    for (int v : mesh.faceVertices(f)) EXPECT_NEAR(mesh.pixel(v).x, w / 2 - 0.5, 0.5 + 1e-9);
  }
  EXPECT_EQ(occlusion, 2 * (h - 1));
}
