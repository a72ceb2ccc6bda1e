// Polygon reduction (thesis 3.5-3.7): planarity in pixel space, exactness on planes, type
// regions, stopping rules.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/mesh_reduction.h"
#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/scan_grid.h"
#include "polyhedral_exploration/core/surface_distance.h"

namespace pe = polyhedral_exploration;

namespace {

pe::PinholeIntrinsics centredIntrinsics(int width, int height, double f = 525.0) {
  pe::PinholeIntrinsics k;
  k.fx = k.fy = f;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

// Depth of the plane n . p = c along each pixel's ray.
pe::DepthImage tiltedPlane(int width, int height, const pe::PinholeIntrinsics& k,
                           const Eigen::Vector3d& n, double c) {
  pe::DepthImage depth = pe::testing::planeDepth(width, height, 1.0f);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      depth.depth_m[v * width + u] = static_cast<float>(c / n.dot(ray));
    }
  }
  return depth;
}

// A noisy scene with missing blobs and depth steps, from a seed.
pe::DepthImage randomScene(std::mt19937& rng, int width, int height) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  pe::DepthImage depth = pe::testing::planeDepth(width, height, 1.0f);
  const double step_column = width * unit(rng), hole_u = width * unit(rng),
               hole_v = height * unit(rng);
  const double hole_radius = 2 + 8 * unit(rng), noise = 0.002 * unit(rng);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      double z = 1.0 + 0.004 * u + 0.3 * std::sin(0.2 * v) * (u > step_column ? 1.0 : 0.0);
      if (u > step_column) z += 0.8;
      z += noise * gauss(rng);
      if (std::hypot(u - hole_u, v - hole_v) < hole_radius || unit(rng) < 0.01) {
        z = std::numeric_limits<double>::quiet_NaN();
      }
      depth.depth_m[v * width + u] = static_cast<float>(z);
    }
  }
  return depth;
}

std::vector<Eigen::Vector3f> validPoints(const pe::ScanGrid& grid) {
  std::vector<Eigen::Vector3f> points;
  for (size_t i = 0; i < grid.points_camera.size(); ++i) {
    if (!grid.missing[i] && !grid.filled[i]) points.push_back(grid.points_camera[i]);
  }
  return points;
}

}  // namespace

TEST(MeshReduction, APlaneReducesToAHandfulOfFacesWithZeroError) {
  const int w = 80, h = 60;
  const auto k = centredIntrinsics(w, h);
  for (int method : {0, 2, 3}) {
    pe::ScanGrid grid = pe::prepareScanGrid(
        tiltedPlane(w, h, k, Eigen::Vector3d(0.2, -0.1, 1.0), 1.5), k, pe::ScanPreparationConfig());
    const auto points = validPoints(grid);
    pe::GridMesh mesh = pe::GridMesh::triangulate(std::move(grid), pe::GridTypingConfig());
    pe::ReductionConfig config;
    config.method = method;
    const pe::ReductionReport report = pe::reduceGridMesh(&mesh, config);
    EXPECT_LE(report.faces_after, 4) << "method " << method;
    EXPECT_EQ(mesh.checkConsistency(), "");
    const pe::Polyhedron surface = pe::buildScanPolyhedron(mesh, false);
    EXPECT_LT(pe::pointToMeshDistance(points, surface.vertices, surface.faces).max_m, 1e-5);
  }
}

TEST(MeshReduction, ReTriangulationNeverFlipsATriangle) {
  // Random scenes and configurations: after reduction the faces are still counter-clockwise in
  // pixel space and tile the image rectangle exactly (GridMesh::checkConsistency).
  for (unsigned seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    const int w = 30 + seed % 23, h = 20 + seed % 17;
    const auto k = centredIntrinsics(w, h);
    pe::ScanPreparationConfig prep;
    prep.fill_holes = seed % 3 == 0 ? 0 : 16;
    pe::GridMesh mesh =
        pe::GridMesh::triangulate(pe::prepareScanGrid(randomScene(rng, w, h), k, prep), {});
    pe::ReductionConfig config;
    config.method = seed % 4;
    config.value_band = seed % 2 == 0 ? 0.0 : 1.0;
    config.limit = std::numeric_limits<double>::infinity();
    config.target_faces = 2 + static_cast<int>(rng() % (2 * w * h / 3));
    config.max_type_change = seed % 4 == 0 ? 1.0 : 0.01;
    config.type_change_cost = seed % 3 == 1 ? 0.002 : 0.0;
    config.pace_type_budget = seed % 5 != 2;
    config.flat_block_tolerance = seed % 5 == 0 ? 0.0 : 0.001 * (seed % 7);
    const pe::ReductionReport report = pe::reduceGridMesh(&mesh, config);
    ASSERT_EQ(mesh.checkConsistency(), "") << "seed " << seed;
    EXPECT_EQ(report.faces_after, mesh.faceCount());
    // The incremental agreement bookkeeping matches a measurement from scratch.
    EXPECT_NEAR(pe::measureTypeAgreement(mesh), report.type_agreement, 1e-12) << "seed " << seed;
    EXPECT_GE(report.type_agreement, 1.0 - config.max_type_change - 1e-12);
    if (report.stop_reason == "target_faces") {
      EXPECT_LE(mesh.faceCount(), config.target_faces);
    }
  }
}

TEST(MeshReduction, StopsAtTheTargetFaceCount) {
  std::mt19937 rng(3);
  const int w = 64, h = 48;
  const auto k = centredIntrinsics(w, h);
  for (double band : {0.0, 1.0}) {
    pe::GridMesh mesh = pe::GridMesh::triangulate(
        pe::prepareScanGrid(randomScene(rng, w, h), k, pe::ScanPreparationConfig()), {});
    pe::ReductionConfig config;
    config.limit = std::numeric_limits<double>::infinity();
    config.target_faces = 500;
    config.max_type_change = 1.0;
    config.value_band = band;
    const auto report = pe::reduceGridMesh(&mesh, config);
    EXPECT_EQ(report.stop_reason, "target_faces");
    EXPECT_GE(mesh.faceCount(), 499);
    EXPECT_LE(mesh.faceCount(), 500);
  }
}

TEST(MeshReduction, ALowerLimitKeepsMoreFaces) {
  std::mt19937 rng(11);
  const int w = 64, h = 48;
  const auto k = centredIntrinsics(w, h);
  const pe::DepthImage depth = randomScene(rng, w, h);
  int previous = 0;
  for (double limit : {0.01, 0.002, 0.0005, 0.0}) {
    pe::GridMesh mesh =
        pe::GridMesh::triangulate(pe::prepareScanGrid(depth, k, pe::ScanPreparationConfig()), {});
    pe::ReductionConfig config;
    config.limit = limit;
    const auto report = pe::reduceGridMesh(&mesh, config);
    if (limit == 0.0) {
      EXPECT_EQ(report.stop_reason, "limit");
    }
    if (report.stop_reason == "limit") {  // every removable vertex left is worth more
      EXPECT_GT(report.stop_value, limit);
    }
    EXPECT_GE(mesh.faceCount(), previous);
    previous = mesh.faceCount();
  }
}

TEST(MeshReduction, TypeRegionsSurviveReduction) {
  // A room corner seen through a range limit: far walls are missing, near ones measured.
  pe::testing::BoxScene scene;
  scene.obstacles.push_back({{1.0, -0.4, -0.6}, {1.4, 0.2, 0.3}});
  scene.max_range = 2.6;
  const int w = 160, h = 120;
  const auto k = centredIntrinsics(w, h, 130.0);
  const auto depth = pe::testing::renderDepth(
      scene, pe::testing::lookAlongX(Eigen::Vector3d(-1.2, 0.3, 0.1), 0.4), k, w, h, 0.001);
  for (int target : {0, 400}) {
    pe::GridMesh mesh =
        pe::GridMesh::triangulate(pe::prepareScanGrid(depth, k, pe::ScanPreparationConfig()), {});
    pe::ReductionConfig config;
    config.target_faces = target;
    if (target > 0) config.limit = std::numeric_limits<double>::infinity();
    const auto report = pe::reduceGridMesh(&mesh, config);
    const double agreement = pe::measureTypeAgreement(mesh);
    EXPECT_GE(agreement, 0.99) << "target " << target;
    EXPECT_NEAR(agreement, report.type_agreement, 1e-12);
    int frontier = 0;
    for (int f = 0; f < mesh.faceSlots(); ++f) {
      frontier += mesh.faceAlive(f) && pe::isFrontier(mesh.faceType(f));
    }
    EXPECT_GT(frontier, 0);
  }
}
