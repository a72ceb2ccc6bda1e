// What a planner is asked (a path to the nearest reachable frontier or to a point) and what it
// answers: the polyhedral planner (path_planner.h) and the voxel baseline's (voxel_planner.h) take
// the same request and give the same result, as the mapper's ~plan_path service does.
// Frames and units: world frame, metres.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "polyhedral_exploration/core/face_type.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {

struct PlanRequest {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  // A point goal instead of the nearest frontier.
  bool has_goal = false;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  // Point goals: A* with the Euclidean distance as heuristic; false: h = 0 (Dijkstra).
  bool euclidean_heuristic = true;
  // Frontiers found unreachable before (their centroids).
  std::vector<Eigen::Vector3d> blacklist;
  // The exploration bounds (world frame, metres): a frontier face is a goal only when the unknown
  // just beyond it (kBeyondFrontierM along its normal from its centroid) lies inside. Empty (the
  // default): no bounds.
  Eigen::AlignedBox3d bounds;
  static constexpr double kBeyondFrontierM = 0.1;
  // Metres to keep from the frontier faces with the unknown below them too (far and occlusion
  // frontiers facing down; see FreeSpaceGeometry::Faces), besides robot_radius from obstacles: the
  // unknown there may hold the top of an obstacle the sensor has not seen (for the paths a robot
  // follows). 0: the thesis's clearance from observed obstacles alone.
  double frontier_clearance = 0.0;
};

// The ranges of the goal rules both planners' configs share (PlannerConfig, VoxelPlannerConfig):
// throws std::invalid_argument naming the first parameter out of range.
inline void validateGoalRules(double robot_radius, double min_frontier_area,
                              double min_goal_distance, double blacklist_radius) {
  requireInRange("robot_radius", robot_radius, closedRange(0.0, 5.0), "m");
  requireInRange("min_frontier_area", min_frontier_area, closedRange(0.0, 100.0), "m^2");
  requireInRange("min_goal_distance", min_goal_distance, closedRange(0.0, 1000.0), "m");
  requireInRange("blacklist_radius", blacklist_radius, closedRange(0.0, 100.0), "m");
}

// Each plan (milliseconds).
struct PlanTimes {
  double connect_ms = 0.0;   // joining the start (and a point goal) to the graph
  double search_ms = 0.0;    // A*, with the edge checks it triggers
  double shortcut_ms = 0.0;  // line-of-sight shortcutting
  double total() const { return connect_ms + search_ms + shortcut_ms; }
};

struct PlanResult {
  std::string goal_type =
      "none";           // "frontier", "point" or "none" (nothing reachable: not an error)
  std::string message;  // why "none"; that the start was moved; empty otherwise
  std::vector<Eigen::Vector3d> path;      // start first; shortcut if configured
  std::vector<Eigen::Vector3d> raw_path;  // the graph path, before shortcutting
  double length_m = 0.0;                  // of `path`
  double raw_length_m = 0.0;              // of `raw_path` (the search's cost)
  bool start_moved = false;  // the start was not in free space with clearance: path.front() is the
                             // nearest node that is
  // The frontier face reached (goal_type "frontier"): its centroid and unit normal (pointing into
  // the unknown).
  Eigen::Vector3d frontier_centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d frontier_normal = Eigen::Vector3d::Zero();
  double frontier_area_m2 = 0.0;
  FaceType frontier_type = FaceType::kFrontierFar;
  // The frontier faces that could be goals by size and bounds (min_frontier_area, within
  // PlanRequest::bounds), and of them those near a blacklisted point and those the search did not
  // reach (with goal_type "none": unreachable with robot_radius clearance).
  int frontiers_in_bounds = 0;
  int frontiers_blacklisted = 0;
  int frontiers_unreached = 0;
  int expanded = 0;       // nodes taken off the open list
  int edges_checked = 0;  // edge segments tested against the map during this plan
  PlanTimes times;
};

}  // namespace polyhedral_exploration
