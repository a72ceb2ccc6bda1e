// The planner (thesis chapter 4, 5.7): the map's free space tetrahedralized, the dual graph of its
// tetrahedra and frontier faces, and A* on it to the nearest reachable frontier or to a point.
//
// Tetrahedralization. CGAL 5.5 has no constrained Delaunay tetrahedralization, and Mesh_3 on a
// polyhedral domain refines to a size criterion (seconds per map, and its cells still only
// approximate the faces). We take the 3D Delaunay triangulation of the map's vertices plus one
// point just inside every frontier face. Its cells are not bound to respect the map's faces, so no
// cell is trusted to be free: a dual-graph edge is used only if its segment crosses no obstacle or
// frontier face (AABB tree, exact predicates) and keeps the robot's clearance from every obstacle
// face (exact segment-triangle distances). The search starts at a point in free space, so every
// node it reaches is in free space, and every returned path is a chain of such segments.
//
// Graph (thesis 4.3.2, 4.4.2): nodes are the cells' centroids and the frontier faces (at the point
// just inside the face; faces smaller than min_frontier_area are never goals and get no node);
// edges join cells through shared facets and a frontier face to the cells around its point;
// weights are Euclidean lengths. Edges are checked when the search first relaxes them, and
// remembered. A frontier is reachable when a cell beside it is: the last edge, into the frontier's
// node, needs free space but not the robot's clearance (the robot looks at a frontier from afar,
// and the floor just below a frontier face is no reason to skip it), so frontier nodes only end
// paths; paths run through cells.
//
// Frames and units: world frame (the map's), metres.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/face_type.h"
#include "polyhedral_exploration/core/free_space_geometry.h"
#include "polyhedral_exploration/core/plan_request.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

struct PlannerConfig {
  // Metres: no path comes nearer than this to an obstacle face (0: only never crossing one).
  double robot_radius = 0.2;
  // Square metres: smaller frontier faces are not goals (and not nodes of the graph).
  double min_frontier_area = 0.01;
  // Metres: frontier faces whose centroid is nearer than this to the start are not goals (the
  // frontier the robot stands at is the one it just came to).
  double min_goal_distance = 0.5;
  // Metres: frontier faces whose centroid is this near a blacklisted point are not goals.
  double blacklist_radius = 0.3;
  // Metres: a frontier face's node lies this far inside the free space from its centroid.
  double frontier_offset = 0.01;
  // Metres: spacing of a grid of extra points (those in free space) added to the triangulation,
  // so that rooms and doorways have cells of about this size however few vertices bound them.
  double sample_spacing = 0.3;
  // Line-of-sight shortcutting of the path found (never through an obstacle or the clearance).
  bool shortcut = true;

  void validate() const;  // throws std::invalid_argument naming the field
};

// Building the planner, once per map (milliseconds).
struct PlannerBuildTimes {
  double geometry_ms = 0.0;        // AABB trees and inside tests of the map's faces
  double points_ms = 0.0;          // choosing the points to triangulate (grid inside tests)
  double tetrahedralize_ms = 0.0;  // the Delaunay triangulation
  double graph_ms = 0.0;           // nodes and CSR adjacency
  double total() const { return geometry_ms + points_ms + tetrahedralize_ms + graph_ms; }
};

// A node of the dual graph and its neighbours (for tests and visualisation).
struct PlannerNode {
  Eigen::Vector3d position;
  bool frontier = false;  // a frontier face's node, else a cell centroid
};

class PathPlanner {
 public:
  // The largest grid of sample points (PlannerConfig::sample_spacing over the map's blocks) the
  // planner lays out; a larger one is refused before any work.
  static constexpr double kMaxGridPoints = 5e6;
  // Metres inside free space from every frontier face where the triangulation gets a point (a
  // cell corner), so that paths kept clear of the frontiers (PlanRequest::frontier_clearance, up
  // to about this) find nodes in thin free space.
  static constexpr double kFrontierNodeDepthM = 0.15;

  // Builds the tetrahedralization and the graph of `map` (copied: the map may change afterwards).
  // Throws std::invalid_argument for a bad config and std::runtime_error for a map with a block
  // that is not a closed polyhedron.
  PathPlanner(const WorldMap& map, const PlannerConfig& config = PlannerConfig());
  ~PathPlanner();
  PathPlanner(const PathPlanner&) = delete;
  PathPlanner& operator=(const PathPlanner&) = delete;

  // Not thread-safe (edges checked are remembered).
  PlanResult plan(const PlanRequest& request) const;

  const PlannerConfig& config() const { return config_; }
  const FreeSpaceGeometry& geometry() const { return *geometry_; }
  const PlannerBuildTimes& buildTimes() const { return build_times_; }
  int cellCount() const { return cell_count_; }
  // Frontier faces with a node (those of at least min_frontier_area).
  int frontierCount() const { return static_cast<int>(nodes_.size()) - cell_count_; }

  // The graph as the search sees it: nodes, and the neighbours of a node joined to it by an edge
  // that passes the checks (checked now if not yet).
  int nodeCount() const { return static_cast<int>(nodes_.size()); }
  const PlannerNode& node(int i) const { return nodes_[i]; }
  std::vector<int> usableNeighbours(int i) const;
  // The nodes a point joins with a usable segment (nearest first, at most 8 of the 64 nearest);
  // none when p is not in free space with the robot's clearance. The search's start and point
  // goal are joined to the graph this way.
  std::vector<int> linkedNodes(const Eigen::Vector3d& p) const;

 private:
  struct Frontier {
    Eigen::Vector3d centroid;
    Eigen::Vector3d normal;  // unit, outward: into the unknown
    double area_m2;
    FaceType type;
  };
  // Whether the frontier may be a goal within `bounds` (PlanRequest::bounds).
  static bool inBounds(const Frontier& frontier, const Eigen::AlignedBox3d& bounds);
  enum class EdgeState : uint8_t { kUnknown, kUsable, kBlocked };

  // Whether frontier node i may end a search from `start` (area, bounds, distance, blacklist).
  bool isGoal(int i, const Eigen::Vector3d& start, const Eigen::AlignedBox3d& bounds,
              const std::vector<Eigen::Vector3d>& blacklist) const;
  bool edgeUsable(int from, int slot) const;
  // A point's distances to the obstacle faces and (when they are kept clear of) the frontiers.
  struct Clearance {
    double obstacles;
    double frontiers;
  };
  Clearance clearanceAt(const Eigen::Vector3d& p) const;
  Clearance nodeClearance(int i) const;
  bool clear(const Clearance& c, bool of_frontiers) const;
  // The segment lies in free space and keeps robot_radius from the obstacles and, with
  // `of_frontiers`, frontier_clearance from the frontiers.
  bool segmentUsable(const Eigen::Vector3d& a, const Clearance& clearance_a,
                     const Eigen::Vector3d& b, const Clearance& clearance_b,
                     bool of_frontiers) const;
  // Whether the segment from a cell's node (its clearance given) to a frontier's node may end a
  // path: the cell keeps robot_radius from the obstacles and the segment lies in free space, but
  // the segment need not keep the robot's clearance. The robot looks at a frontier from afar and
  // never flies to its node; a frontier beside the floor or in a gap is still worth a look.
  bool reachesFrontierNode(const Eigen::Vector3d& cell, const Clearance& clearance,
                           const Eigen::Vector3d& frontier) const;
  // `ends_at_frontier`: the path's last point is a frontier's node.
  std::vector<Eigen::Vector3d> shortcut(const std::vector<Eigen::Vector3d>& path,
                                        bool ends_at_frontier) const;

  PlannerConfig config_;
  std::unique_ptr<FreeSpaceGeometry> geometry_;
  std::vector<PlannerNode> nodes_;
  std::vector<Frontier> frontiers_;  // node cell_count_ + i
  int cell_count_ = 0;
  // Adjacency (CSR): neighbours of node i are targets_[offsets_[i] .. offsets_[i + 1]).
  std::vector<int> offsets_, targets_;
  // Per CSR slot: [0] clear of obstacles, [1] also of frontiers by frontier_clearance_ (reset when
  // a request asks another frontier clearance).
  mutable std::vector<EdgeState> edge_state_[2];
  mutable double edge_state_frontier_clearance_ = 0.0;
  mutable double frontier_clearance_ = 0.0;           // of the request being planned (metres)
  mutable std::vector<float> node_clearance_;         // metres from obstacles; NaN: not measured
  mutable std::vector<float> frontier_clearance_of_;  // metres from frontiers; NaN: not measured
  mutable int edges_checked_ = 0;
  PlannerBuildTimes build_times_;
};

}  // namespace polyhedral_exploration
