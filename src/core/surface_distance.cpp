#include "polyhedral_exploration/core/surface_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace polyhedral_exploration {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

}  // namespace

SurfaceDistance pointToMeshDistance(const std::vector<Eigen::Vector3f>& points,
                                    const std::vector<Eigen::Vector3d>& vertices,
                                    const std::vector<std::array<int, 3>>& faces) {
  Triangles triangles;
  triangles.reserve(faces.size());
  auto point = [&](int i) {
    const Eigen::Vector3d& v = vertices[i];
    return Kernel::Point_3(v.x(), v.y(), v.z());
  };
  for (const auto& f : faces) {
    Kernel::Triangle_3 triangle(point(f[0]), point(f[1]), point(f[2]));
    if (!triangle.is_degenerate()) triangles.push_back(triangle);
  }
  if (triangles.empty()) throw std::invalid_argument("mesh has no triangle to measure against");
  Tree tree(triangles.begin(), triangles.end());
  tree.accelerate_distance_queries();
  SurfaceDistance result;
  double sum = 0.0, sum_squared = 0.0;
  for (const auto& p : points) {
    const double squared = tree.squared_distance(Kernel::Point_3(p.x(), p.y(), p.z()));
    sum_squared += squared;
    sum += std::sqrt(squared);
    result.max_m = std::max(result.max_m, std::sqrt(squared));
  }
  result.points = points.size();
  if (!points.empty()) {
    result.rms_m = std::sqrt(sum_squared / points.size());
    result.mean_m = sum / points.size();
  }
  return result;
}

}  // namespace polyhedral_exploration
