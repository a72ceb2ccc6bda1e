// The voxel baseline's planner: Yamauchi's frontier exploration on an OctoMap OcTree, in 3D (as
// larics uav_frontier_exploration_3d and the "classic" rows of FUEL's and AEP's tables). It takes
// the polyhedral planner's request and gives its result (plan_request.h), so that one exploration
// loop drives either mapper.
//
// Frontier voxels are free voxels with an unknown 6-neighbour. They are clustered (26-connected,
// each cluster within cluster_radius of its first voxel); a cluster's frontier faces are the
// free-unknown voxel faces, its area theirs, its normal their mean direction into the unknown, and
// its centroid the face centre nearest their mean (so that a frontier is still there exactly when
// a face is). The robot may be at a free voxel whose centre keeps robot_radius from every occupied
// voxel (their centres less half a voxel) and frontier_clearance from every unknown voxel under a
// free one (the unknown below a frontier facing down may hold the top of an obstacle). Paths run
// through such voxels (26-connected, Euclidean steps; Dijkstra to the nearest frontier, A* to a
// point), and a frontier cluster is reached from one of them when a frontier voxel of the cluster
// lies within reach_distance through free voxels: the last stretch need not keep the robot's
// clearance, as the polyhedral planner's last edge into a frontier's node need not.
//
// Frames and units: the tree's (world frame), metres.
#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/plan_request.h"
#include "polyhedral_exploration/core/voxel_grid.h"

namespace polyhedral_exploration {

struct VoxelPlannerConfig {
  double robot_radius = 0.2;        // metres from occupied voxels
  double min_frontier_area = 0.01;  // square metres of a cluster's faces: smaller are no goals
  double min_goal_distance = 0.5;   // metres: frontier voxels this near the start are no goals
  double blacklist_radius = 0.3;    // metres: clusters with a centroid this near a blacklisted
                                    // point are no goals
  double cluster_radius = 0.5;      // metres: a cluster grows at most this far from its seed
  double reach_distance = 1.0;      // metres through free voxels from the last robot voxel
  bool shortcut = true;             // line-of-sight shortcutting over the robot's voxels

  void validate() const;  // throws std::invalid_argument naming the field
};

// A frontier cluster (for tests and markers).
struct VoxelFrontier {
  Eigen::Vector3d centroid;  // the face centre nearest the faces' mean
  Eigen::Vector3d normal;    // unit: the faces' mean direction into the unknown
  double area_m2 = 0.0;
  std::vector<int64_t> cells;          // the frontier voxels' grid indices
  std::vector<Eigen::Vector3d> faces;  // the centres of its free-unknown voxel faces
};

class VoxelPlanner {
 public:
  // Lays out the tree's grid and finds its frontier clusters (the tree may change afterwards).
  // Throws std::invalid_argument for a bad config or a known space too large for the grid.
  VoxelPlanner(const octomap::OcTree& tree, const VoxelPlannerConfig& config);

  // Not thread-safe (the clearance of the last frontier_clearance asked is kept).
  PlanResult plan(const PlanRequest& request) const;

  const VoxelGrid& grid() const { return grid_; }
  const std::vector<VoxelFrontier>& frontiers() const { return frontiers_; }
  // Whether the robot may be at cell i with the given frontier clearance (metres).
  bool robotFits(int64_t i, double frontier_clearance) const;

 private:
  void findFrontiers();
  const std::vector<uint8_t>& robotCells(double frontier_clearance) const;
  // The start's voxel, or the nearest robot voxel within reach_distance through free voxels; -1.
  int64_t startCell(const Eigen::Vector3d& start, const std::vector<uint8_t>& robot,
                    bool* moved) const;
  bool lineClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const std::vector<uint8_t>& robot) const;
  void finishPath(const std::vector<int64_t>& cells, const Eigen::Vector3d& start,
                  const Eigen::Vector3d* end, const std::vector<uint8_t>& robot,
                  PlanResult* result) const;

  VoxelPlannerConfig config_;
  VoxelGrid grid_;
  std::vector<float> obstacle_distance2_;  // cells^2 to the nearest occupied voxel
  std::vector<VoxelFrontier> frontiers_;
  std::vector<int32_t> cluster_of_;  // per cell: its frontier cluster, or -1
  // The robot's voxels for the last frontier_clearance asked (computed on first use).
  mutable double robot_clearance_ = -1.0;
  mutable std::vector<uint8_t> robot_;
  // The search's per-voxel state, kept between plans (a voxel's entries count only when `seen`
  // holds the plan's generation), so that a plan does not clear a grid's worth of memory.
  struct Search {
    uint32_t generation = 0;
    std::vector<uint32_t> seen;
    std::vector<float> g;        // path length from the start, voxels
    std::vector<float> stretch;  // of it, the last stretch off the robot's voxels
    std::vector<int32_t> parent;
  };
  mutable Search search_;
};

}  // namespace polyhedral_exploration
