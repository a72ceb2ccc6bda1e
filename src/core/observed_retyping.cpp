#include "polyhedral_exploration/core/observed_retyping.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <array>

namespace polyhedral_exploration {

struct ObservedSurface::Tree {
  using Primitive =
      CGAL::AABB_triangle_primitive<Kernel, std::vector<Kernel::Triangle_3>::const_iterator>;
  using Type = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Type tree;
};

ObservedSurface::ObservedSurface(const Polyhedron& scan) : tree_(std::make_unique<Tree>()) {
  auto point = [&](int i) {
    const Eigen::Vector3d& v = scan.vertices[i];
    return Kernel::Point_3(v.x(), v.y(), v.z());
  };
  for (int f = 0; f < scan.faceCount(); ++f) {
    if (scan.face_types[f] != FaceType::kObstacle) continue;
    const auto& face = scan.faces[f];
    const Kernel::Triangle_3 triangle(point(face[0]), point(face[1]), point(face[2]));
    if (!triangle.is_degenerate()) triangles_.push_back(triangle);
  }
  if (triangles_.empty()) return;
  tree_->tree.insert(triangles_.begin(), triangles_.end());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

ObservedSurface::~ObservedSurface() = default;

std::vector<SurfaceMesh::Face_index> ObservedSurface::observedFrontiers(const SurfaceMesh& block,
                                                                        double tolerance) const {
  std::vector<SurfaceMesh::Face_index> observed;
  if (triangles_.empty() || !(tolerance > 0.0)) return observed;
  const double squared = tolerance * tolerance;
  auto near = [&](const Kernel::Point_3& p) { return tree_->tree.squared_distance(p) <= squared; };
  for (const auto f : block.faces()) {
    if (!isFrontier(faceTypeOf(block, f))) continue;
    std::array<Kernel::Point_3, 3> corner;
    int i = 0;
    for (const auto v : CGAL::vertices_around_face(block.halfedge(f), block)) {
      corner[i++] = block.point(v);
    }
    bool seen = near(CGAL::centroid(corner[0], corner[1], corner[2]));
    for (int k = 0; k < 3 && seen; ++k) {
      seen = near(corner[k]) && near(CGAL::midpoint(corner[k], corner[(k + 1) % 3]));
    }
    if (seen) observed.push_back(f);
  }
  return observed;
}

void markObserved(const std::vector<SurfaceMesh::Face_index>& faces, SurfaceMesh* block) {
  FaceTypeMap types = faceTypeMap(*block);
  for (const auto f : faces) types[f] = static_cast<uint8_t>(FaceType::kObstacle);
}

}  // namespace polyhedral_exploration
