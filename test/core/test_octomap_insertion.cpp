// The voxel baseline (octomap_insertion): a frame's measured pixels end in occupied voxels, its
// missing ones claim free space up to their re-projected depth and no surface.
#include <gtest/gtest.h>

#include <stdexcept>

#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/octomap_insertion.h"
#include "polyhedral_exploration/core/scan_grid.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr int kWidth = 160, kHeight = 120;

pe::PinholeIntrinsics smallKinect() {  // a Kinect's field of view at a quarter of its pixels
  pe::PinholeIntrinsics k;
  k.fx = k.fy = 131.25;
  k.cx = (kWidth - 1) / 2.0;
  k.cy = (kHeight - 1) / 2.0;
  return k;
}

// Occupied (1), free (0) or unknown (-1) at a world point.
int stateAt(const octomap::OcTree& tree, double x, double y, double z) {
  const octomap::OcTreeNode* node = tree.search(x, y, z);
  if (node == nullptr) return -1;
  return tree.isNodeOccupied(node) ? 1 : 0;
}

octomap::OcTree insertView(const pe::testing::BoxScene& scene, double frontier_distance,
                           pe::OctomapInsertion* report, int stride = 1) {
  const Eigen::Isometry3d pose = pe::testing::lookAlongX(Eigen::Vector3d::Zero());
  const pe::DepthImage depth =
      pe::testing::renderDepth(scene, pose, smallKinect(), kWidth, kHeight);
  pe::ScanPreparationConfig preparation;
  preparation.frontier_distance = frontier_distance;
  const pe::ScanGrid grid = pe::prepareScanGrid(depth, smallKinect(), preparation);
  octomap::OcTree tree = pe::makeOcTree(pe::OctomapConfig());
  *report = pe::insertScanGrid(&tree, grid, pose, stride);
  return tree;
}

}  // namespace

TEST(OctomapInsertion, MeasuredPixelsEndInOccupiedVoxelsWithFreeSpaceBeforeThem) {
  pe::testing::BoxScene room;  // the camera at its centre sees the wall at x = 2 m
  pe::OctomapInsertion report;
  const octomap::OcTree tree = insertView(room, 4.0, &report);
  EXPECT_EQ(report.rays, kWidth * kHeight);
  EXPECT_EQ(report.measured_rays, kWidth * kHeight);
  EXPECT_EQ(stateAt(tree, 2.025, 0.0, 0.0), 1) << "the wall's voxel";
  EXPECT_EQ(stateAt(tree, 1.0, 0.0, 0.0), 0) << "in front of the wall";
  EXPECT_EQ(stateAt(tree, 1.9, 0.5, -0.5), 0);
  EXPECT_EQ(stateAt(tree, 2.5, 0.0, 0.0), -1) << "behind the wall";
  EXPECT_EQ(stateAt(tree, -1.0, 0.0, 0.0), -1) << "behind the camera";
  size_t occupied_behind = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it) && it.getX() < 1.95) ++occupied_behind;
  }
  EXPECT_EQ(occupied_behind, 0u) << "every measured point lies on the wall";
}

TEST(OctomapInsertion, MissingPixelsClaimFreeSpaceToTheirDepthAndNoSurface) {
  // The walls lie beyond the sensor's range: only a box ahead is measured; every other pixel is
  // missing, re-projected to 1.2 m.
  pe::testing::BoxScene scene;
  scene.obstacles.push_back({{1.0, -0.3, -0.3}, {1.5, 0.3, 0.3}});
  scene.max_range = 1.8;
  pe::OctomapInsertion report;
  const octomap::OcTree tree = insertView(scene, 1.2, &report);
  EXPECT_GT(report.measured_rays, 0);
  EXPECT_LT(report.measured_rays, report.rays);
  EXPECT_EQ(stateAt(tree, 1.025, 0.0, 0.0), 1) << "the box's front";
  EXPECT_EQ(stateAt(tree, 1.1, 0.6, 0.0), 0) << "a missing pixel's ray";
  EXPECT_EQ(stateAt(tree, 1.6, 0.6, 0.0), -1) << "beyond the frontier distance";
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (tree.isNodeOccupied(*it)) {
      EXPECT_NEAR(it.getX(), 1.025, 0.03) << "an occupied voxel off the box's front";
    }
  }
}

TEST(OctomapInsertion, StrideTakesEveryNthPixelAndBadSettingsAreRefused) {
  pe::testing::BoxScene room;
  pe::OctomapInsertion report;
  insertView(room, 4.0, &report, 4);
  EXPECT_EQ(report.rays, (kWidth / 4) * (kHeight / 4));
  octomap::OcTree tree = pe::makeOcTree(pe::OctomapConfig());
  EXPECT_THROW(pe::insertScanGrid(&tree, pe::ScanGrid(), Eigen::Isometry3d::Identity(), 0),
               std::invalid_argument);
  pe::OctomapConfig bad;
  bad.resolution = 0.0;
  EXPECT_THROW(pe::makeOcTree(bad), std::invalid_argument);
  bad = pe::OctomapConfig();
  bad.prob_hit = 0.4;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}
