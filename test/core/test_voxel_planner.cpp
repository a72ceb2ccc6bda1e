// The voxel baseline's planner (voxel_grid, voxel_planner) on hand-made trees whose answers are
// known: the distance transform against brute force, frontier clusters where the known space
// ends, paths that keep the robot's clearance through a door, and the request's bounds, blacklist,
// point goals and frontier clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "polyhedral_exploration/core/voxel_planner.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr double kRes = 0.1;

// A room x 0..4, y 0..2, z 0..2 m: occupied floor, ceiling and walls at y and at x = 0, free
// inside, and open at x = 4 (unknown beyond). A partition at x = 2 with a door (y 0.6..1.4, z up
// to 1.6) when `door`. With `hole`, the floor under x 0.5..1.5 is unknown.
octomap::OcTree room(bool door = true, bool hole = false) {
  octomap::OcTree tree(kRes);
  for (double x = -0.05; x < 4.0; x += kRes) {
    for (double y = -0.05; y < 2.1; y += kRes) {
      for (double z = -0.05; z < 2.1; z += kRes) {
        if (hole && z < 0.0 && x > 0.5 && x < 1.5 && y > 0.0 && y < 2.0) continue;
        const bool shell = x < 0.0 || y < 0.0 || y > 2.0 || z < 0.0 || z > 2.0;
        const bool partition =
            std::abs(x - 2.05) < 0.01 && !(door && y > 0.6 && y < 1.4 && z < 1.6);
        tree.updateNode(x, y, z, shell || partition);
      }
    }
  }
  return tree;
}

pe::VoxelPlannerConfig config() {
  pe::VoxelPlannerConfig c;
  c.robot_radius = 0.25;
  c.min_goal_distance = 0.5;
  return c;
}

// The distance (metres) from p to the nearest occupied voxel's surface (its centre less half a
// voxel), by brute force over the tree.
double obstacleDistance(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  double best = 1e9;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    best = std::min(best, (c - p).norm() - 0.5 * it.getSize());
  }
  return best;
}

}  // namespace

TEST(VoxelGrid, DistanceTransformIsExact) {
  const int size[3] = {9, 7, 5};
  std::vector<float> f(9 * 7 * 5, pe::kNoSource);
  std::mt19937 rng(3);
  std::vector<Eigen::Vector3i> sources;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3i s(rng() % 9, rng() % 7, rng() % 5);
    sources.push_back(s);
    f[(s.z() * 7 + s.y()) * 9 + s.x()] = 0.0f;
  }
  pe::squaredDistanceTransform(&f, size);
  for (int z = 0; z < 5; ++z) {
    for (int y = 0; y < 7; ++y) {
      for (int x = 0; x < 9; ++x) {
        int best = 1 << 30;
        for (const auto& s : sources)
          best = std::min(best, (s - Eigen::Vector3i(x, y, z)).squaredNorm());
        EXPECT_FLOAT_EQ(f[(z * 7 + y) * 9 + x], static_cast<float>(best))
            << x << " " << y << " " << z;
      }
    }
  }
}

TEST(VoxelGrid, HoldsTheTreesStatesWithAnUnknownRim) {
  const octomap::OcTree tree = room();
  const pe::VoxelGrid grid(tree);
  EXPECT_DOUBLE_EQ(grid.resolution(), kRes);
  const auto state = [&](double x, double y, double z) {
    const Eigen::Vector3i c = grid.cellOf(Eigen::Vector3d(x, y, z));
    return grid.state(c.x(), c.y(), c.z());
  };
  EXPECT_EQ(state(1.02, 1.02, 1.02), pe::VoxelState::kFree);
  EXPECT_EQ(state(1.02, 1.02, -0.05), pe::VoxelState::kOccupied);
  EXPECT_EQ(state(4.05, 1.02, 1.02), pe::VoxelState::kUnknown);
  EXPECT_EQ(state(1.02, 1.02, -0.15), pe::VoxelState::kUnknown);  // the rim
  const Eigen::Vector3i c = grid.cellOf(Eigen::Vector3d(1.02, 1.02, 1.02));
  EXPECT_TRUE(grid.centre(c).isApprox(Eigen::Vector3d(1.05, 1.05, 1.05), 1e-9));
  EXPECT_EQ(grid.cellAt(grid.index(c.x(), c.y(), c.z())), c);
}

TEST(VoxelPlanner, ReachesTheOpenEndThroughTheDoorWithClearance) {
  const octomap::OcTree tree = room();
  const pe::VoxelPlanner planner(tree, config());
  ASSERT_FALSE(planner.frontiers().empty());
  for (const auto& f : planner.frontiers()) {  // every frontier lies at the open end
    EXPECT_GT(f.centroid.x(), 3.9);
    EXPECT_GT(f.normal.x(), 0.9);
  }
  pe::PlanRequest request;
  request.start = Eigen::Vector3d(1.0, 1.0, 1.0);
  const pe::PlanResult result = planner.plan(request);
  ASSERT_EQ(result.goal_type, "frontier") << result.message;
  EXPECT_GT(result.frontier_centroid.x(), 3.9);
  EXPECT_TRUE(result.path.front().isApprox(request.start));
  EXPECT_EQ(result.frontiers_in_bounds, static_cast<int>(planner.frontiers().size()));
  // The path's segments but the last (into the frontier voxel, which need not keep the robot's
  // clearance) keep robot_radius from the occupied voxels; the path passes the door once.
  int crossings = 0;
  for (size_t i = 1; i < result.path.size(); ++i) {
    const Eigen::Vector3d a = result.path[i - 1], b = result.path[i];
    for (int k = 0; k <= 20 && i + 1 < result.path.size(); ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 20.0);
      EXPECT_GE(obstacleDistance(tree, p), 0.25 - 1e-6) << p.transpose();
    }
    if ((a.x() - 2.05) * (b.x() - 2.05) <= 0.0 && a.x() != b.x()) {
      const Eigen::Vector3d p = a + (b - a) * ((2.05 - a.x()) / (b.x() - a.x()));
      EXPECT_TRUE(p.y() > 0.6 && p.y() < 1.4 && p.z() < 1.6) << p.transpose();
      ++crossings;
    }
  }
  EXPECT_EQ(crossings, 1);
  EXPECT_GE(result.length_m, (result.path.back() - request.start).norm() - 1e-9);
}

TEST(VoxelPlanner, AClosedDoorLeavesTheFrontierUnreached) {
  const octomap::OcTree tree = room(false);
  const pe::VoxelPlanner planner(tree, config());
  pe::PlanRequest request;
  request.start = Eigen::Vector3d(1.0, 1.0, 1.0);
  const pe::PlanResult result = planner.plan(request);
  EXPECT_EQ(result.goal_type, "none");
  EXPECT_EQ(result.frontiers_unreached, result.frontiers_in_bounds);
  EXPECT_GT(result.frontiers_in_bounds, 0);
}

TEST(VoxelPlanner, BoundsAndBlacklistRemoveGoals) {
  const octomap::OcTree tree = room();
  const pe::VoxelPlanner planner(tree, config());
  pe::PlanRequest request;
  request.start = Eigen::Vector3d(1.0, 1.0, 1.0);
  request.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(4.0, 3, 3));
  const pe::PlanResult outside = planner.plan(request);
  EXPECT_EQ(outside.goal_type, "none");
  EXPECT_EQ(outside.frontiers_in_bounds, 0);

  request.bounds.setEmpty();
  for (const auto& f : planner.frontiers()) request.blacklist.push_back(f.centroid);
  const pe::PlanResult blacklisted = planner.plan(request);
  EXPECT_EQ(blacklisted.goal_type, "none");
  EXPECT_EQ(blacklisted.frontiers_blacklisted, blacklisted.frontiers_in_bounds);
}

TEST(VoxelPlanner, PointGoalsNeedTheRobotsClearance) {
  const octomap::OcTree tree = room();
  const pe::VoxelPlanner planner(tree, config());
  pe::PlanRequest request;
  request.start = Eigen::Vector3d(1.0, 1.0, 1.0);
  request.has_goal = true;
  request.goal = Eigen::Vector3d(3.0, 1.0, 0.8);
  const pe::PlanResult result = planner.plan(request);
  ASSERT_EQ(result.goal_type, "point") << result.message;
  EXPECT_LT((result.path.back() - request.goal).norm(), kRes);
  request.goal = Eigen::Vector3d(3.0, 1.9, 0.8);  // 0.1 m from the wall
  EXPECT_EQ(planner.plan(request).goal_type, "none");
  request.goal = Eigen::Vector3d(2.05, 0.3, 0.8);  // in the partition
  EXPECT_EQ(planner.plan(request).goal_type, "none");
}

TEST(VoxelPlanner, FrontierClearanceKeepsOffTheUnknownBelow) {
  // The room with its floor unknown under x 0.5..1.5: free voxels over it, unknown below them.
  const octomap::OcTree tree = room(true, true);
  pe::VoxelPlannerConfig c = config();
  c.robot_radius = 0.1;
  const pe::VoxelPlanner planner(tree, c);
  const Eigen::Vector3i low = planner.grid().cellOf(Eigen::Vector3d(1.0, 1.0, 0.25));
  const int64_t i = planner.grid().index(low.x(), low.y(), low.z());
  EXPECT_TRUE(planner.robotFits(i, 0.0));
  EXPECT_FALSE(planner.robotFits(i, 0.3));
  EXPECT_TRUE(planner.robotFits(i, 0.0));  // the clearance asked last is not kept for the others
}
