// Data-dependent edge flips after the reduction: a flip needs a strictly convex quadrilateral in
// pixel space, keeps the mesh a planar triangulation of the pixel rectangle and its type regions,
// and is made only where the other diagonal fits the measured points better.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/edge_flipping.h"
#include "polyhedral_exploration/core/mesh_reduction.h"
#include "polyhedral_exploration/core/scan_grid.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr int kWidth = 33, kHeight = 25;

pe::PinholeIntrinsics centredIntrinsics() {
  pe::PinholeIntrinsics k;
  k.fx = k.fy = 525.0;
  k.cx = (kWidth - 1) / 2.0;
  k.cy = (kHeight - 1) / 2.0;
  return k;
}

// A fold: inverse depth is affine in pixel coordinates on either side of the pixel diagonal from
// (0, 0) to (32, 24), so both sides are planes in 3D that meet in a ridge above that diagonal.
// Optional uniform depth noise and a missing disc.
pe::GridMesh foldMesh(double noise_m = 0.0, double hole_radius = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-noise_m, noise_m);
  pe::DepthImage depth = pe::testing::planeDepth(kWidth, kHeight, 1.0f);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const double side = (24.0 * u - 32.0 * v) / 40.0;  // pixels from the diagonal
      double z = 1.0 / (0.5 + 0.01 * std::abs(side)) + jitter(rng);
      if (std::hypot(u - 22.0, v - 8.0) < hole_radius) z = std::nan("");
      depth.depth_m[v * kWidth + u] = static_cast<float>(z);
    }
  }
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;
  return pe::GridMesh::triangulate(pe::prepareScanGrid(depth, centredIntrinsics(), prep),
                                   pe::GridTypingConfig());
}

int vertexAt(int col, int row) { return row * kWidth + col; }

// The grid's corner vertices.
const int c00 = vertexAt(0, 0), c10 = vertexAt(kWidth - 1, 0), c01 = vertexAt(0, kHeight - 1),
          c11 = vertexAt(kWidth - 1, kHeight - 1);

// The fold as two faces split along the anti-diagonal c10-c01: each spans both of its planes.
pe::GridMesh antiDiagonalFold(pe::FaceType second_type = pe::FaceType::kObstacle) {
  pe::GridMesh mesh = foldMesh();
  mesh.retile({{c00, c10, c01}, {c10, c11, c01}}, {pe::FaceType::kObstacle, second_type});
  return mesh;
}

// The live faces, each as its vertices rotated to start at the smallest id, and sorted.
std::vector<std::array<int32_t, 3>> canonicalFaces(const pe::GridMesh& mesh) {
  std::vector<std::array<int32_t, 3>> faces;
  for (int f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    auto fv = mesh.faceVertices(f);
    while (fv[0] != std::min({fv[0], fv[1], fv[2]})) fv = {fv[1], fv[2], fv[0]};
    faces.push_back(fv);
  }
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace

TEST(EdgeFlipping, TheWrongDiagonalOfAFoldIsFlippedOntoTheRidge) {
  pe::GridMesh mesh = antiDiagonalFold();
  ASSERT_EQ(mesh.checkConsistency(), "");
  const pe::EdgeFlipReport report = pe::flipEdgesToFitSurface(&mesh, pe::EdgeFlipConfig());
  EXPECT_EQ(report.flips, 1);
  EXPECT_EQ(report.edges_checked, 1);
  EXPECT_GT(report.misfit_before_m2, 1e-3);
  EXPECT_LT(report.misfit_after_m2, 1e-9);  // both faces now lie on the fold's planes
  EXPECT_EQ(mesh.checkConsistency(), "");
  const std::vector<std::array<int32_t, 3>> expected{{c00, c10, c11}, {c00, c11, c01}};
  EXPECT_EQ(canonicalFaces(mesh), expected);
  // The ridge diagonal fits best: a second pass flips nothing.
  EXPECT_EQ(pe::flipEdgesToFitSurface(&mesh, pe::EdgeFlipConfig()).flips, 0);
}

TEST(EdgeFlipping, FlipsAreOffWhenConfiguredSo) {
  pe::GridMesh mesh = antiDiagonalFold();
  const auto before = canonicalFaces(mesh);
  pe::EdgeFlipConfig off;
  off.flip_edges = false;
  EXPECT_EQ(pe::flipEdgesToFitSurface(&mesh, off).flips, 0);
  EXPECT_EQ(canonicalFaces(mesh), before);
  pe::EdgeFlipConfig bad;
  bad.max_flips_per_face = -1;
  EXPECT_THROW(pe::flipEdgesToFitSurface(&mesh, bad), std::invalid_argument);
}

TEST(EdgeFlipping, FacesOfDifferentTypesAreNeverFlipped) {
  pe::GridMesh mesh = antiDiagonalFold(pe::FaceType::kFrontierFar);
  const auto before = canonicalFaces(mesh);
  EXPECT_EQ(pe::flipEdgesToFitSurface(&mesh, pe::EdgeFlipConfig()).flips, 0);
  EXPECT_EQ(canonicalFaces(mesh), before);
}

TEST(EdgeFlipping, FlipEdgeRefusesBorderEdgesAndConcaveQuadrilaterals) {
  pe::GridMesh mesh = foldMesh();
  const int m = vertexAt(8, 12);  // below the diagonal c00-c11
  const pe::FaceType o = pe::FaceType::kObstacle;
  // A fan around m. Edge c10-m: quadrilateral c00, c10, c11, m is convex. Edge c01-m:
  // quadrilateral c11, c01, c00, m is not (m and c01 lie on the same side of c00-c11).
  mesh.retile({{c00, c10, m}, {c10, c11, m}, {c11, c01, m}, {c01, c00, m}}, {o, o, o, o});
  ASSERT_EQ(mesh.checkConsistency(), "");
  auto faceWith = [&](int a, int b, int c) {
    for (int f = 0; f < mesh.faceSlots(); ++f) {
      const auto& fv = mesh.faceVertices(f);
      for (int i = 0; i < 3; ++i) {
        if (fv[i] == a && fv[(i + 1) % 3] == b && fv[(i + 2) % 3] == c) return std::make_pair(f, i);
      }
    }
    return std::make_pair(-1, -1);
  };
  const auto before = canonicalFaces(mesh);
  // Face (c00, c10, m): the edge opposite m is on the image border.
  const auto [border_face, border_i] = faceWith(m, c00, c10);
  ASSERT_GE(border_face, 0);
  EXPECT_FALSE(mesh.flipEdge(border_face, border_i));
  // Face (c11, c01, m), edge c01-m opposite c11: concave.
  const auto [concave_face, concave_i] = faceWith(c11, c01, m);
  ASSERT_GE(concave_face, 0);
  EXPECT_FALSE(mesh.flipEdge(concave_face, concave_i));
  EXPECT_EQ(canonicalFaces(mesh), before);
  EXPECT_EQ(mesh.checkConsistency(), "");
  // Face (c00, c10, m), edge c10-m opposite c00: convex, flips to c00-c11.
  const auto [convex_face, convex_i] = faceWith(c00, c10, m);
  ASSERT_GE(convex_face, 0);
  EXPECT_TRUE(mesh.flipEdge(convex_face, convex_i));
  EXPECT_EQ(mesh.checkConsistency(), "");
  const std::vector<std::array<int32_t, 3>> expected{
      {c00, c10, c11}, {c00, c11, m}, {c00, m, c01}, {m, c11, c01}};
  auto sorted = expected;
  for (auto& f : sorted) {
    while (f[0] != std::min({f[0], f[1], f[2]})) f = {f[1], f[2], f[0]};
  }
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(canonicalFaces(mesh), sorted);
}

// On reduced noisy meshes with a frontier region (fixed seeds): flips keep the mesh a planar
// triangulation, keep every type region's pixels and the vertex set, and never raise the misfit.
TEST(EdgeFlipping, FlipsAfterAReductionKeepTheMeshTypesAndVertices) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    pe::GridMesh mesh = foldMesh(0.004, 5.0, seed);
    pe::ReductionConfig reduction;
    reduction.target_faces = 60 + 20 * static_cast<int>(seed);
    reduction.limit = std::numeric_limits<double>::infinity();
    pe::reduceGridMesh(&mesh, reduction);
    const double agreement = pe::measureTypeAgreement(mesh);
    std::vector<int> live;
    for (int v = 0; v < mesh.vertexSlots(); ++v) {
      if (mesh.vertexAlive(v)) live.push_back(v);
    }
    const int faces = mesh.faceCount();
    const pe::EdgeFlipReport report = pe::flipEdgesToFitSurface(&mesh, pe::EdgeFlipConfig());
    const std::string what = "seed " + std::to_string(seed);
    EXPECT_EQ(mesh.checkConsistency(), "") << what;
    EXPECT_EQ(mesh.faceCount(), faces) << what;
    EXPECT_DOUBLE_EQ(pe::measureTypeAgreement(mesh), agreement) << what;
    std::vector<int> live_after;
    for (int v = 0; v < mesh.vertexSlots(); ++v) {
      if (mesh.vertexAlive(v)) live_after.push_back(v);
    }
    EXPECT_EQ(live_after, live) << what;
    EXPECT_LE(report.misfit_after_m2, report.misfit_before_m2) << what;
    EXPECT_GT(report.edges_checked, 0) << what;
  }
}
