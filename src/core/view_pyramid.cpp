#include "polyhedral_exploration/core/view_pyramid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace polyhedral_exploration {
namespace {

// Squared distance from the origin to triangle (a, b, c): the closest point by the triangle's
// Voronoi regions (Ericson, Real-Time Collision Detection, 5.1.5).
double squaredDistanceFromOrigin(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a.squaredNorm();
  const Eigen::Vector3d bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (a + d1 / (d1 - d3) * ab).squaredNorm();
  const Eigen::Vector3d cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (a + d2 / (d2 - d6) * ac).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)).squaredNorm();
  }
  const double denominator = va + vb + vc;
  if (!(denominator > 0.0)) {  // a degenerate triangle: its nearest edge
    return std::min({a.squaredNorm(), b.squaredNorm(), c.squaredNorm()});
  }
  return (a + ab * (vb / denominator) + ac * (vc / denominator)).squaredNorm();
}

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
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i + 1 < polygon.size(); ++i) {
    best = std::min(best, squaredDistanceFromOrigin(polygon[0], polygon[i], polygon[i + 1]));
  }
  for (const Eigen::Vector3d& p : polygon) {  // clipped to a point or a segment: its ends
    if (polygon.size() < 3) best = std::min(best, p.squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace polyhedral_exploration
