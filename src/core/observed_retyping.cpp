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

ObservedSurface::ObservedSurface(const SurfaceMesh& scan) : tree_(std::make_unique<Tree>()) {
  for (const auto f : scan.faces()) {
    if (faceTypeOf(scan, f) != FaceType::kObstacle) continue;
    const auto h = scan.halfedge(f);
    const Kernel::Triangle_3 triangle(scan.point(scan.source(h)), scan.point(scan.target(h)),
                                      scan.point(scan.target(scan.next(h))));
    if (!triangle.is_degenerate()) triangles_.push_back(triangle);
  }
  if (triangles_.empty()) return;
  tree_->tree.insert(triangles_.begin(), triangles_.end());
  tree_->tree.build();
  tree_->tree.accelerate_distance_queries();
}

ObservedSurface::~ObservedSurface() = default;

int ObservedSurface::retypeFrontiers(SurfaceMesh* block, double tolerance) const {
  if (empty() || !(tolerance > 0.0)) return 0;
  const double squared = tolerance * tolerance;
  auto near = [&](const Kernel::Point_3& p) { return tree_->tree.squared_distance(p) <= squared; };
  FaceTypeMap types = faceTypeMap(*block);
  int retyped = 0;
  for (const auto f : block->faces()) {
    if (!isFrontier(static_cast<FaceType>(types[f]))) continue;
    std::array<Kernel::Point_3, 3> corner;
    int i = 0;
    for (const auto v : CGAL::vertices_around_face(block->halfedge(f), *block)) {
      corner[i++] = block->point(v);
    }
    bool observed = near(CGAL::centroid(corner[0], corner[1], corner[2]));
    for (int k = 0; k < 3 && observed; ++k) {
      observed = near(corner[k]) && near(CGAL::midpoint(corner[k], corner[(k + 1) % 3]));
    }
    if (!observed) continue;
    types[f] = static_cast<uint8_t>(FaceType::kObstacle);
    ++retyped;
  }
  return retyped;
}

}  // namespace polyhedral_exploration
