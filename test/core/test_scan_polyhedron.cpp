// Scan polyhedra (thesis 3.8-3.9) on synthetic frames with exact ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/mesh_validation.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"

namespace pe = polyhedral_exploration;

namespace {

pe::PinholeIntrinsics centredIntrinsics(int width, int height, double f) {
  pe::PinholeIntrinsics k;
  k.fx = k.fy = f;
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  return k;
}

void expectValidSolid(const pe::Polyhedron& polyhedron, const std::string& what) {
  const pe::MeshValidity validity = pe::validateMesh(polyhedron);
  EXPECT_TRUE(validity.isValidSolid()) << what << ": " << validity.describe();
  EXPECT_TRUE(validity.closed()) << what;
  EXPECT_TRUE(validity.manifold()) << what;
  EXPECT_FALSE(validity.self_intersecting) << what;
  EXPECT_GT(validity.volume_m3, 0.0) << what;
  EXPECT_EQ(validity.euler_characteristic, 2) << what;
}

}  // namespace

TEST(ScanPolyhedron, AFrontoParallelPlaneGivesTheExactPyramid) {
  const int w = 64, h = 48;
  const auto k = centredIntrinsics(w, h, 100.0);
  const float z = 2.0f;
  const auto result =
      pe::scanToPolyhedron(pe::testing::planeDepth(w, h, z), k, Eigen::Isometry3d::Identity(), {});
  expectValidSolid(result.polyhedron, "plane pyramid");
  // Base: the rectangle through the corner pixels' points; apex: the camera.
  const double base = ((w - 1) / k.fx * z) * ((h - 1) / k.fy * z);
  EXPECT_NEAR(pe::validateMesh(result.polyhedron).volume_m3, base * z / 3.0, 1e-5);
  const auto counts = result.polyhedron.faceTypeCounts();
  EXPECT_EQ(counts[static_cast<int>(pe::FaceType::kObstacle)], 2);
  EXPECT_EQ(counts[static_cast<int>(pe::FaceType::kFrontierSide)], 4);
  EXPECT_EQ(result.polyhedron.vertexCount(), 5);
}

TEST(ScanPolyhedron, SyntheticRoomFramesAreValidSolidsWithFrontiers) {
  pe::testing::BoxScene scene;
  scene.obstacles.push_back({{0.5, -0.5, -1.5}, {1.0, 0.3, 0.2}});
  scene.obstacles.push_back({{1.2, 0.6, -1.5}, {1.5, 1.0, 1.5}});
  scene.max_range = 3.0;
  const int w = 160, h = 120;
  const auto k = centredIntrinsics(w, h, 130.0);
  for (int pose = 0; pose < 8; ++pose) {
    const Eigen::Isometry3d T = pe::testing::lookAlongX(
        Eigen::Vector3d(-1.5 + 0.2 * pose, -0.8 + 0.2 * pose, 0.1 * (pose % 3)), 0.35 * pose - 1.0);
    const auto depth = pe::testing::renderDepth(scene, T, k, w, h, 0.002, pose + 1);
    for (int target : {0, 300}) {
      pe::ScanToPolyhedronConfig config;
      config.reduction.target_faces = target;
      const auto result = pe::scanToPolyhedron(depth, k, T, config);
      expectValidSolid(result.polyhedron, "pose " + std::to_string(pose));
      int frontier = 0;
      for (pe::FaceType type : result.polyhedron.face_types) frontier += pe::isFrontier(type);
      EXPECT_GT(frontier, 0);
      EXPECT_GE(result.reduction.type_agreement, 0.99);
    }
  }
}

TEST(ScanPolyhedron, AnObstacleInFrontOfAWallCastsAnOcclusionFrontier) {
  pe::testing::BoxScene scene;
  scene.obstacles.push_back({{0.0, -0.3, -0.4}, {0.3, 0.3, 0.4}});
  const int w = 160, h = 120;
  const auto k = centredIntrinsics(w, h, 130.0);
  const auto depth = pe::testing::renderDepth(
      scene, pe::testing::lookAlongX(Eigen::Vector3d(-1.5, 0.0, 0.0)), k, w, h);
  const auto result = pe::scanToPolyhedron(depth, k, Eigen::Isometry3d::Identity(), {});
  expectValidSolid(result.polyhedron, "occluder");
  EXPECT_GT(result.polyhedron.faceTypeCounts()[static_cast<int>(pe::FaceType::kFrontierOcclusion)],
            0);
}

TEST(ScanPolyhedron, WithoutTheOriginItIsTheOpenSurface) {
  const int w = 40, h = 30;
  const auto k = centredIntrinsics(w, h, 60.0);
  pe::ScanToPolyhedronConfig config;
  config.connect_origin = false;
  const auto result = pe::scanToPolyhedron(pe::testing::planeDepth(w, h, 1.0f), k,
                                           Eigen::Isometry3d::Identity(), config);
  const auto validity = pe::validateMesh(result.polyhedron);
  EXPECT_FALSE(validity.closed());
  EXPECT_EQ(validity.euler_characteristic, 1);  // a disk
  EXPECT_EQ(result.polyhedron.faceTypeCounts()[static_cast<int>(pe::FaceType::kFrontierSide)], 0);
}

TEST(ScanPolyhedron, ThePoseMovesItIntoTheWorldFrame) {
  const int w = 40, h = 30;
  const auto k = centredIntrinsics(w, h, 60.0);
  const auto depth = pe::testing::planeDepth(w, h, 1.5f);
  const auto in_camera = pe::scanToPolyhedron(depth, k, Eigen::Isometry3d::Identity(), {});
  const Eigen::Isometry3d T = pe::testing::lookAlongX(Eigen::Vector3d(1, 2, 3), 0.7);
  const auto in_world = pe::scanToPolyhedron(depth, k, T, {});
  ASSERT_EQ(in_world.polyhedron.vertexCount(), in_camera.polyhedron.vertexCount());
  for (int i = 0; i < in_world.polyhedron.vertexCount(); ++i) {
    EXPECT_LT((in_world.polyhedron.vertices[i] - T * in_camera.polyhedron.vertices[i]).norm(),
              1e-9);
  }
  EXPECT_NEAR(pe::validateMesh(in_world.polyhedron).volume_m3,
              pe::validateMesh(in_camera.polyhedron).volume_m3, 1e-9);
  // The camera origin is a vertex: the closing faces meet at the camera position.
  bool has_camera = false;
  for (const auto& v : in_world.polyhedron.vertices)
    has_camera |= (v - T.translation()).norm() < 1e-9;
  EXPECT_TRUE(has_camera);
}

TEST(ScanPolyhedron, BadInputIsRejectedWithAReason) {
  const auto k = centredIntrinsics(40, 30, 60.0);
  pe::DepthImage empty = pe::testing::planeDepth(40, 30, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(pe::scanToPolyhedron(empty, k, Eigen::Isometry3d::Identity(), {}),
               std::invalid_argument);
  pe::PinholeIntrinsics bad = k;
  bad.fx = -1;
  EXPECT_THROW(pe::scanToPolyhedron(pe::testing::planeDepth(40, 30, 1.0f), bad,
                                    Eigen::Isometry3d::Identity(), {}),
               std::invalid_argument);
  pe::ScanToPolyhedronConfig config;
  config.preparation.crop = 20;  // leaves nothing of 40 x 30
  EXPECT_THROW(pe::scanToPolyhedron(pe::testing::planeDepth(40, 30, 1.0f), k,
                                    Eigen::Isometry3d::Identity(), config),
               std::invalid_argument);
  config = {};
  config.reduction.method = 7;
  EXPECT_THROW(pe::scanToPolyhedron(pe::testing::planeDepth(40, 30, 1.0f), k,
                                    Eigen::Isometry3d::Identity(), config),
               std::invalid_argument);
  config = {};
  config.refit.min_incidence_cos = 0.0;  // faces seen edge-on would not count at all
  EXPECT_THROW(pe::scanToPolyhedron(pe::testing::planeDepth(40, 30, 1.0f), k,
                                    Eigen::Isometry3d::Identity(), config),
               std::invalid_argument);
}
