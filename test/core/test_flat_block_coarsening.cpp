// Flat blocks replaced by fans before the vertex-by-vertex reduction: the mesh stays a planar
// triangulation of the pixel rectangle, type regions keep every pixel, and removed points stay
// near the new surface.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/flat_block_coarsening.h"
#include "polyhedral_exploration/core/mesh_reduction.h"
#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/scan_grid.h"
#include "polyhedral_exploration/core/surface_distance.h"

namespace pe = polyhedral_exploration;

namespace {

pe::PinholeIntrinsics centredIntrinsics(int width, int height) {
  pe::PinholeIntrinsics k;
  k.fx = k.fy = 525.0;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

// A tilted plane, with `noise_m` uniform noise inside the pixel rectangle [u0, u1) x [v0, v1),
// depths `checker_m` nearer and farther on alternate pixels, a missing disc and a depth step;
// every part optional.
struct Scene {
  int width = 65, height = 49;
  double noise_m = 0.0;
  double checker_m = 0.0;
  int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  double hole_radius = 0.0, hole_u = 0.0, hole_v = 0.0;
  int step_column = std::numeric_limits<int>::max();
  unsigned seed = 1;

  pe::DepthImage render() const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-noise_m, noise_m);
    const pe::PinholeIntrinsics k = centredIntrinsics(width, height);
    const Eigen::Vector3d normal(0.2, -0.1, 1.0);
    pe::DepthImage depth = pe::testing::planeDepth(width, height, 1.0f);
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        double z = 1.5 / normal.dot(ray) + (u >= step_column ? 0.5 : 0.0);
        z += (u + v) % 2 == 0 ? checker_m : -checker_m;
        if (u >= u0 && u < u1 && v >= v0 && v < v1) z += jitter(rng);
        if (std::hypot(u - hole_u, v - hole_v) < hole_radius) {
          z = std::numeric_limits<double>::quiet_NaN();
        }
        depth.depth_m[v * width + u] = static_cast<float>(z);
      }
    }
    return depth;
  }
};

pe::GridMesh fullResolutionMesh(const Scene& scene, std::vector<Eigen::Vector3f>* measured) {
  const auto k = centredIntrinsics(scene.width, scene.height);
  pe::ScanPreparationConfig prep;
  prep.fill_holes = 0;
  pe::ScanGrid grid = pe::prepareScanGrid(scene.render(), k, prep);
  if (measured != nullptr) {
    for (size_t i = 0; i < grid.points_camera.size(); ++i) {
      if (!grid.missing[i]) measured->push_back(grid.points_camera[i]);
    }
  }
  return pe::GridMesh::triangulate(std::move(grid), pe::GridTypingConfig());
}

}  // namespace

TEST(FlatBlockCoarsening, APlaneBecomesSixteenPixelFans) {
  // 64 x 48 pixel cells: 4 x 3 blocks of 16, each a fan of 4 faces around its centre.
  std::vector<Eigen::Vector3f> measured;
  pe::GridMesh mesh = fullResolutionMesh(Scene(), &measured);
  const pe::FlatBlockReport report = pe::coarsenFlatBlocks(&mesh, 0.001);
  EXPECT_EQ(report.blocks, 12);
  EXPECT_EQ(mesh.vertexCount(), 5 * 4 + 12);
  EXPECT_EQ(mesh.faceCount(), 12 * 4);
  EXPECT_EQ(report.vertices_removed, 65 * 49 - mesh.vertexCount());
  ASSERT_EQ(mesh.checkConsistency(), "");
  const pe::Polyhedron surface = pe::buildScanPolyhedron(mesh, false);
  EXPECT_LT(pe::pointToMeshDistance(measured, surface.vertices, surface.faces).max_m, 1e-5);
}

TEST(FlatBlockCoarsening, NoiseAboveTheToleranceStaysAtFullResolution) {
  Scene scene;
  scene.noise_m = 0.01;
  scene.u1 = scene.width;
  scene.v1 = scene.height;
  pe::GridMesh mesh = fullResolutionMesh(scene, nullptr);
  const int vertices = mesh.vertexCount(), faces = mesh.faceCount();
  const pe::FlatBlockReport report = pe::coarsenFlatBlocks(&mesh, 0.001);
  EXPECT_EQ(report.blocks, 0);
  EXPECT_EQ(mesh.vertexCount(), vertices);
  EXPECT_EQ(mesh.faceCount(), faces);
}

TEST(FlatBlockCoarsening, KeepsTheTilingTheTypesAndTheSurface) {
  // Noisy patches, missing discs and depth steps at random: blocks of every size meet cells and
  // each other, and fans take the vertices of their smaller neighbours.
  for (unsigned seed = 1; seed <= 30; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> pick(0, 1 << 20);
    Scene scene;
    scene.seed = seed;
    scene.width = 40 + pick(rng) % 60;
    scene.height = 30 + pick(rng) % 50;
    scene.noise_m = 0.004 * (pick(rng) % 4);
    scene.u0 = pick(rng) % scene.width;
    scene.u1 = scene.u0 + pick(rng) % 30;
    scene.v0 = pick(rng) % scene.height;
    scene.v1 = scene.v0 + pick(rng) % 30;
    scene.hole_radius = pick(rng) % 12;
    scene.hole_u = pick(rng) % scene.width;
    scene.hole_v = pick(rng) % scene.height;
    if (seed % 2 == 0) scene.step_column = pick(rng) % scene.width;
    const double tolerance = 0.002 * (1 + seed % 3);
    std::vector<Eigen::Vector3f> measured;
    pe::GridMesh mesh = fullResolutionMesh(scene, &measured);
    const pe::FlatBlockReport report = pe::coarsenFlatBlocks(&mesh, tolerance);
    EXPECT_GT(report.blocks, 0) << "seed " << seed;
    ASSERT_EQ(mesh.checkConsistency(), "") << "seed " << seed;
    EXPECT_EQ(pe::measureTypeAgreement(mesh), 1.0) << "seed " << seed;
    // Each removed point and its new surface lie within the tolerance of one plane.
    const pe::Polyhedron surface = pe::buildScanPolyhedron(mesh, false);
    EXPECT_LE(pe::pointToMeshDistance(measured, surface.vertices, surface.faces).max_m,
              2.0 * tolerance + 1e-6)
        << "seed " << seed;
    // The reduction goes on from the coarse mesh.
    pe::ReductionConfig config;
    config.limit = std::numeric_limits<double>::infinity();
    config.target_faces = 40;
    pe::reduceGridMesh(&mesh, config);
    EXPECT_EQ(mesh.checkConsistency(), "") << "seed " << seed;
  }
}

TEST(FlatBlockCoarsening, OnlyAFullResolutionMeshIsCoarsened) {
  pe::GridMesh mesh = fullResolutionMesh(Scene(), nullptr);
  pe::ReductionConfig config;
  config.flat_block_tolerance = 0.0;
  config.limit = std::numeric_limits<double>::infinity();
  config.target_faces = 3000;
  pe::reduceGridMesh(&mesh, config);
  const int vertices = mesh.vertexCount();
  EXPECT_EQ(pe::coarsenFlatBlocks(&mesh, 0.01).blocks, 0);
  EXPECT_EQ(mesh.vertexCount(), vertices);
}

TEST(FlatBlockCoarsening, TheReductionCapsTheToleranceAtHalfTheLimit) {
  Scene scene;
  scene.checker_m = 0.002;  // a block's edge midpoints lie ~4 mm off the plane of its corners
  for (double limit : {0.002, 0.02}) {
    pe::GridMesh mesh = fullResolutionMesh(scene, nullptr);
    pe::ReductionConfig config;
    config.limit = limit;
    config.flat_block_tolerance = 0.005;
    const pe::ReductionReport report = pe::reduceGridMesh(&mesh, config);
    if (limit < 0.004) {
      EXPECT_EQ(report.flat_blocks, 0);
    } else {
      EXPECT_GT(report.flat_blocks, 0);
    }
  }
}
