#include "polyhedral_exploration/core/rounding_repair.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <cmath>
#include <utility>
#include <vector>

namespace polyhedral_exploration {

namespace PMP = CGAL::Polygon_mesh_processing;
using Face = SurfaceMesh::Face_index;
using Vertex = SurfaceMesh::Vertex_index;

bool pushApartRoundedCrossings(const std::vector<ExactKernel::Point_3>& exact,
                               SurfaceMesh* rounded) {
  constexpr double kNearPlane = 1e-7;  // metres: vertices farther from the face are left alone
  constexpr double kMargin = 1e-8;     // metres: how far to the right side they are moved
  const FaceTypeMap types = faceTypeMap(*rounded);
  auto onWall = [&](Vertex v) {
    for (Face f : CGAL::faces_around_target(rounded->halfedge(v), *rounded)) {
      if (f != SurfaceMesh::null_face() &&
          types[f] == static_cast<uint8_t>(FaceType::kBlockBoundary))
        return true;
    }
    return false;
  };
  for (int round = 0; round < 4; ++round) {
    std::vector<std::pair<Face, Face>> crossing;
    PMP::self_intersections(*rounded, std::back_inserter(crossing));
    if (crossing.empty()) return true;
    std::vector<char> moved(rounded->number_of_vertices(), 0);
    int moves = 0;
    for (const auto& pair : crossing) {
      for (int side = 0; side < 2; ++side) {
        const Face a = side == 0 ? pair.first : pair.second;
        const Face b = side == 0 ? pair.second : pair.first;
        Vertex corner[3];
        int k = 0;
        for (Vertex v : CGAL::vertices_around_face(rounded->halfedge(b), *rounded)) corner[k++] = v;
        const Kernel::Point_3 b0 = rounded->point(corner[0]), b1 = rounded->point(corner[1]),
                              b2 = rounded->point(corner[2]);
        Kernel::Vector_3 normal = CGAL::cross_product(b1 - b0, b2 - b0);
        const double length = std::sqrt(normal.squared_length());
        if (!(length > 0.0)) continue;
        normal = normal / length;
        for (Vertex v : CGAL::vertices_around_face(rounded->halfedge(a), *rounded)) {
          if (v == corner[0] || v == corner[1] || v == corner[2] || moved[v.idx()] || onWall(v))
            continue;
          const double distance = normal * (rounded->point(v) - b0);
          if (std::abs(distance) > kNearPlane) continue;
          const CGAL::Orientation wanted =
              CGAL::orientation(exact[corner[0].idx()], exact[corner[1].idx()],
                                exact[corner[2].idx()], exact[v.idx()]);
          if (wanted == CGAL::COPLANAR) continue;
          const double target = wanted == CGAL::POSITIVE ? kMargin : -kMargin;
          rounded->point(v) = rounded->point(v) + normal * (target - distance);
          moved[v.idx()] = 1;
          ++moves;
        }
      }
    }
    if (moves == 0) return false;
  }
  return !PMP::does_self_intersect(*rounded);
}

}  // namespace polyhedral_exploration
