#include "polyhedral_exploration/core/view_pyramid.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace polyhedral_exploration {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;

Kernel::Point_3 point(const Eigen::Vector3d& p) { return Kernel::Point_3(p.x(), p.y(), p.z()); }

}  // namespace

ViewPyramid::ViewPyramid(const PinholeIntrinsics& intrinsics, int width, int height) {
  // x / z between the left and right pixel edges, y / z between the top and bottom ones.
  const double left = (-0.5 - intrinsics.cx) / intrinsics.fx;
  const double right = (width - 0.5 - intrinsics.cx) / intrinsics.fx;
  const double top = (-0.5 - intrinsics.cy) / intrinsics.fy;
  const double bottom = (height - 0.5 - intrinsics.cy) / intrinsics.fy;
  normals_ = {Eigen::Vector3d(1.0, 0.0, -left), Eigen::Vector3d(-1.0, 0.0, right),
              Eigen::Vector3d(0.0, 1.0, -top), Eigen::Vector3d(0.0, -1.0, bottom),
              Eigen::Vector3d(0.0, 0.0, 1.0)};
}

double ViewPyramid::distanceTo(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) const {
  // The triangle clipped to each half-space in turn (Sutherland-Hodgman): a convex polygon.
  std::vector<Eigen::Vector3d> polygon = {a, b, c}, clipped;
  for (const Eigen::Vector3d& n : normals_) {
    clipped.clear();
    for (size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector3d& p = polygon[i];
      const Eigen::Vector3d& q = polygon[(i + 1) % polygon.size()];
      const double sp = n.dot(p), sq = n.dot(q);
      if (sp >= 0.0) clipped.push_back(p);
      if ((sp >= 0.0) != (sq >= 0.0)) clipped.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    polygon.swap(clipped);
    if (polygon.empty()) return std::numeric_limits<double>::infinity();
  }
  // Clipped to a point or a segment (a triangle touching a plane), it is a degenerate triangle.
  while (polygon.size() < 3) polygon.push_back(polygon.back());
  const Kernel::Point_3 origin(0.0, 0.0, 0.0);
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i + 1 < polygon.size(); ++i) {
    best = std::min(best, CGAL::squared_distance(
                              origin, Kernel::Triangle_3(point(polygon[0]), point(polygon[i]),
                                                         point(polygon[i + 1]))));
  }
  return std::sqrt(best);
}

}  // namespace polyhedral_exploration
