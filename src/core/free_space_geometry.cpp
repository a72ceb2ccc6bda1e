#include "polyhedral_exploration/core/free_space_geometry.h"

#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace polyhedral_exploration {

namespace {

Kernel::Point_3 toPoint(const Eigen::Vector3d& p) { return Kernel::Point_3(p.x(), p.y(), p.z()); }

// Squared distance between a segment and a triangle that it does not cross: the nearest pair of
// points lies on the segment's ends or on the triangle's edges.
double squaredDistance(const Kernel::Segment_3& s, const Kernel::Triangle_3& t) {
  double best =
      std::min(CGAL::squared_distance(s.source(), t), CGAL::squared_distance(s.target(), t));
  for (int i = 0; i < 3; ++i) {
    best = std::min(best, CGAL::squared_distance(s, Kernel::Segment_3(t[i], t[(i + 1) % 3])));
  }
  return best;
}

// Whether the unknown beyond a frontier face (its outward normal: blocks are oriented out of the
// free space) lies below it, within kHiddenBelowAngleDeg of straight down.
bool hidesBelow(const Kernel::Triangle_3& triangle) {
  const Kernel::Vector_3 normal =
      CGAL::cross_product(triangle[1] - triangle[0], triangle[2] - triangle[0]);
  const double length = std::sqrt(CGAL::to_double(normal.squared_length()));
  return length > 0.0 &&
         CGAL::to_double(normal.z()) <
             -std::cos(FreeSpaceGeometry::kHiddenBelowAngleDeg * M_PI / 180.0) * length;
}

}  // namespace

struct FreeSpaceGeometry::BlockInside {
  using BlockTree = CGAL::AABB_tree<
      CGAL::AABB_traits<Kernel, CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>>>;
  explicit BlockInside(const SurfaceMesh& block)
      : mesh(block), tree(faces(mesh).first, faces(mesh).second, mesh), inside(tree) {}
  SurfaceMesh mesh;
  BlockTree tree;
  CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, BlockTree> inside;
};

FreeSpaceGeometry::FreeSpaceGeometry(const WorldMap& map) : grid_(map.grid()) {
  std::vector<Triangle> other_frontiers;  // in the surface, not in the clearance
  for (const auto& entry : map.blocks()) {
    const SurfaceMesh& mesh = entry.second;
    for (auto f : mesh.faces()) {
      const FaceType type = faceTypeOf(mesh, f);
      if (!isSurfaceOrFrontier(type)) continue;
      auto h = mesh.halfedge(f);
      const Triangle triangle(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                              mesh.point(mesh.target(mesh.next(h))));
      if (triangle.is_degenerate()) continue;
      if (type == FaceType::kObstacle) {
        obstacle_triangles_.push_back(triangle);
      } else if (type != FaceType::kFrontierSide && hidesBelow(triangle)) {
        frontier_triangles_.push_back(triangle);
      } else {
        other_frontiers.push_back(triangle);
      }
    }
    blocks_.emplace(entry.first, std::make_unique<BlockInside>(mesh));
  }
  surface_triangles_ = obstacle_triangles_;
  surface_triangles_.insert(surface_triangles_.end(), frontier_triangles_.begin(),
                            frontier_triangles_.end());
  surface_triangles_.insert(surface_triangles_.end(), other_frontiers.begin(),
                            other_frontiers.end());
  obstacle_tree_.insert(obstacle_triangles_.begin(), obstacle_triangles_.end());
  frontier_tree_.insert(frontier_triangles_.begin(), frontier_triangles_.end());
  surface_tree_.insert(surface_triangles_.begin(), surface_triangles_.end());
  obstacle_tree_.build();
  frontier_tree_.build();
  surface_tree_.build();
  if (!obstacle_triangles_.empty()) obstacle_tree_.accelerate_distance_queries();
  if (!frontier_triangles_.empty()) frontier_tree_.accelerate_distance_queries();
}

FreeSpaceGeometry::~FreeSpaceGeometry() = default;

bool FreeSpaceGeometry::isFree(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return false;
  const BlockKey key = grid_.keyOf(p.x(), p.y(), p.z());
  const auto block = blocks_.find(key);
  return block != blocks_.end() && block->second->inside(toPoint(p)) == CGAL::ON_BOUNDED_SIDE;
}

bool FreeSpaceGeometry::segmentInside(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (surface_triangles_.empty()) return true;
  if (a == b) return !surface_tree_.do_intersect(toPoint(a));
  return !surface_tree_.do_intersect(Kernel::Segment_3(toPoint(a), toPoint(b)));
}

bool FreeSpaceGeometry::segmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double clearance_m, Faces faces) const {
  const bool frontiers = faces == Faces::kFrontiers;
  const Tree& tree = frontiers ? frontier_tree_ : obstacle_tree_;
  if (clearance_m <= 0.0 || (frontiers ? frontier_triangles_ : obstacle_triangles_).empty()) {
    return true;
  }
  // Pieces of at most a few clearances, so that each piece's box holds only nearby faces.
  const double length = (b - a).norm();
  const int pieces = std::max(1, static_cast<int>(std::ceil(length / (4.0 * clearance_m))));
  const double squared_clearance = clearance_m * clearance_m;
  std::vector<Primitive::Id> nearby;
  for (int i = 0; i < pieces; ++i) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / pieces);
    const Eigen::Vector3d q = a + (b - a) * (static_cast<double>(i + 1) / pieces);
    const Eigen::Vector3d lo = p.cwiseMin(q).array() - clearance_m;
    const Eigen::Vector3d hi = p.cwiseMax(q).array() + clearance_m;
    nearby.clear();
    tree.all_intersected_primitives(CGAL::Bbox_3(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()),
                                    std::back_inserter(nearby));
    const Kernel::Segment_3 piece(toPoint(p), toPoint(q));
    for (const auto& id : nearby) {
      if (p == q
              ? CGAL::squared_distance(piece.source(), *id) < squared_clearance
              : (CGAL::do_intersect(piece, *id) || squaredDistance(piece, *id) < squared_clearance))
        return false;
    }
  }
  return true;
}

double FreeSpaceGeometry::obstacleDistance(const Eigen::Vector3d& p) const {
  if (obstacle_triangles_.empty()) return std::numeric_limits<double>::infinity();
  return std::sqrt(obstacle_tree_.squared_distance(toPoint(p)));
}

double FreeSpaceGeometry::frontierDistance(const Eigen::Vector3d& p) const {
  if (frontier_triangles_.empty()) return std::numeric_limits<double>::infinity();
  return std::sqrt(frontier_tree_.squared_distance(toPoint(p)));
}

}  // namespace polyhedral_exploration
