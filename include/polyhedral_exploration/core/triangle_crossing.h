// Whether two triangles of one mesh cross: intersect other than in the vertices and the edge they
// share (exact predicates), and the pairs of faces of a mesh that do.
#pragma once

#include <CGAL/intersections.h>

#include <utility>
#include <vector>

#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {

// Would triangles t and u (corner vertex ids ti, ui; equal ids are the same vertex) intersect other
// than in the vertices and edge they share? Exact predicates.
template <class K>
bool trianglesCross(const typename K::Triangle_3& t, const int ti[3],
                    const typename K::Triangle_3& u, const int ui[3]) {
  int shared_t[3], shared_u[3], shared = 0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (ti[i] == ui[j]) {
        shared_t[shared] = i;
        shared_u[shared] = j;
        ++shared;
      }
    }
  }
  if (shared == 0) return CGAL::do_intersect(t, u);
  if (shared >= 3) return true;  // a duplicate face
  if (shared == 1) {
    // They touch in vertex p; they cross if the edge of one opposite p meets the other.
    const int a = shared_t[0], b = shared_u[0];
    const typename K::Segment_3 t_far(t[(a + 1) % 3], t[(a + 2) % 3]),
        u_far(u[(b + 1) % 3], u[(b + 2) % 3]);
    return CGAL::do_intersect(t_far, u) || CGAL::do_intersect(u_far, t);
  }
  // They share an edge: they overlap if they are coplanar with their third corners on the same
  // side.
  const int t_third = 3 - shared_t[0] - shared_t[1], u_third = 3 - shared_u[0] - shared_u[1];
  const auto& p = t[shared_t[0]];
  const auto& q = t[shared_t[1]];
  if (!CGAL::coplanar(p, q, t[t_third], u[u_third])) return false;
  return CGAL::coplanar_orientation(p, q, t[t_third], u[u_third]) == CGAL::POSITIVE;
}

// The pairs of faces of `mesh` that cross, of the pairs with a face that is not a face of
// `unchanged` (one with the same corners). `unchanged` must be free of crossings (the valid block
// that `mesh` was made from): its pairs are not tested, so a mesh that keeps most of it is checked
// in the time of what changed. With an empty `unchanged`, every pair is tested, as by
// PMP::self_intersections.
std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> crossingFacesOutside(
    const SurfaceMesh& mesh, const SurfaceMesh& unchanged);

}  // namespace polyhedral_exploration
