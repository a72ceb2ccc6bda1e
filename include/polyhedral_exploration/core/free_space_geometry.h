// What the planner asks of the world map's geometry: is a point in free space, does a segment stay
// in it, and does it keep a robot's clearance from every obstacle. AABB trees (CGAL) over the
// map's faces, world frame, metres.
#pragma once

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

class FreeSpaceGeometry {
 public:
  // Copies the faces of `map`'s blocks; the map may change afterwards.
  explicit FreeSpaceGeometry(const WorldMap& map);
  ~FreeSpaceGeometry();
  FreeSpaceGeometry(const FreeSpaceGeometry&) = delete;
  FreeSpaceGeometry& operator=(const FreeSpaceGeometry&) = delete;

  // Strictly inside the map's free space (inside the closed polyhedron of the block holding p).
  bool isFree(const Eigen::Vector3d& p) const;

  // The segment crosses or touches no obstacle or frontier face (block walls are passable: free
  // space continues through them), so with a free end it lies in free space.
  bool segmentInside(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  // Which faces a clearance keeps away from: the obstacles (observed surface) or the frontiers
  // with the unknown below them (far and occlusion frontiers facing down, within
  // kHiddenBelowAngleDeg): the top of what lies below a level camera's view, furniture seen only
  // from below, is never observed, and the unknown over it is all the map knows of it. Frontiers
  // facing sideways (past a door's edge) and the side faces of the views (the cones above and
  // below the camera's own path) are left out: paths kept from those reach nothing.
  enum class Faces { kObstacles, kFrontiers };
  // Degrees from straight down within which a frontier face's normal (into the unknown) counts as
  // facing down: the faces over an unseen top lean with the rays that grazed its edge.
  static constexpr double kHiddenBelowAngleDeg = 60.0;

  // Every point of the segment is at least `clearance_m` from every face of the kind (exact
  // segment-triangle distances against the faces near the segment).
  bool segmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double clearance_m,
                    Faces faces = Faces::kObstacles) const;

  // Distance (m) from p to the nearest obstacle face; infinity when the map has none.
  double obstacleDistance(const Eigen::Vector3d& p) const;
  // Distance (m) from p to the nearest frontier face of the clearance's kind (Faces::kFrontiers);
  // infinity when none.
  double frontierDistance(const Eigen::Vector3d& p) const;

  int obstacleFaces() const { return static_cast<int>(obstacle_triangles_.size()); }

 private:
  using Triangle = Kernel::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  struct BlockInside;

  BlockGrid grid_;
  std::vector<Triangle> obstacle_triangles_;  // obstacle faces
  std::vector<Triangle> frontier_triangles_;  // frontiers with the unknown below (Faces)
  std::vector<Triangle> surface_triangles_;   // obstacle and frontier faces
  Tree obstacle_tree_, frontier_tree_, surface_tree_;
  std::map<BlockKey, std::unique_ptr<BlockInside>> blocks_;
};

}  // namespace polyhedral_exploration
