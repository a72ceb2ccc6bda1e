#include "polyhedral_exploration/core/triangle_crossing.h"

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>

namespace polyhedral_exploration {

namespace PMP = CGAL::Polygon_mesh_processing;
using Face = SurfaceMesh::Face_index;
using Vertex = SurfaceMesh::Vertex_index;

std::vector<std::pair<Face, Face>> crossingFacesOutside(const SurfaceMesh& mesh,
                                                        const SurfaceMesh& unchanged) {
  using Corners = std::array<Kernel::Point_3, 3>;
  auto cornersOf = [](const SurfaceMesh& m, Face f) {
    Corners c;
    int k = 0;
    for (Vertex v : CGAL::vertices_around_face(m.halfedge(f), m)) c[k++] = m.point(v);
    std::sort(c.begin(), c.end());
    return c;
  };
  std::vector<Corners> old_faces;
  old_faces.reserve(unchanged.number_of_faces());
  for (Face f : unchanged.faces()) old_faces.push_back(cornersOf(unchanged, f));
  std::sort(old_faces.begin(), old_faces.end());
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, Face>;
  std::vector<Box> changed, all;
  std::vector<char> is_changed(mesh.number_of_faces() + mesh.number_of_removed_faces(), 0);
  for (Face f : mesh.faces()) {
    const CGAL::Bbox_3 box = PMP::face_bbox(f, mesh);
    all.emplace_back(box, f);
    if (!std::binary_search(old_faces.begin(), old_faces.end(), cornersOf(mesh, f))) {
      changed.emplace_back(box, f);
      is_changed[f.idx()] = 1;
    }
  }
  auto triangle = [&](Face f, int ids[3]) {
    Kernel::Point_3 p[3];
    int k = 0;
    for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      ids[k] = static_cast<int>(v.idx());
      p[k++] = mesh.point(v);
    }
    return Kernel::Triangle_3(p[0], p[1], p[2]);
  };
  std::vector<std::pair<Face, Face>> crossing;
  CGAL::box_intersection_d(changed.begin(), changed.end(), all.begin(), all.end(),
                           [&](const Box& a, const Box& b) {
                             const Face f = a.info(), g = b.info();
                             // Two changed faces meet twice, as (f, g) and (g, f).
                             if (f == g || (is_changed[g.idx()] && g < f)) return;
                             int fi[3], gi[3];
                             const Kernel::Triangle_3 t = triangle(f, fi), u = triangle(g, gi);
                             if (trianglesCross<Kernel>(t, fi, u, gi)) crossing.emplace_back(f, g);
                           });
  return crossing;
}

}  // namespace polyhedral_exploration
