// The world map's blocks in canonical form, their cubes, wall snapping and the defect checks (see
// block_operations.h).
#include "polyhedral_exploration/core/block_operations.h"

#include "polyhedral_exploration/core/block_simplification.h"
#include "polyhedral_exploration/core/box_clipping.h"
#include "polyhedral_exploration/core/deadline.h"
#include "polyhedral_exploration/core/rounding_repair.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/triangle_crossing.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/core/vertex_welding.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <utility>
#include <vector>

namespace polyhedral_exploration {
namespace block_operations {

// The block's cube as a closed mesh, outward-oriented, every face a block wall.
SurfaceMesh cubeMesh(const BlockKey& key, const BlockGrid& grid) {
  const auto box = grid.cubeOf(key);
  SurfaceMesh mesh;
  Vertex v[8];
  for (int i = 0; i < 8; ++i) {
    v[i] = mesh.add_vertex(Kernel::Point_3(i & 1 ? box.xmax() : box.xmin(),
                                           i & 2 ? box.ymax() : box.ymin(),
                                           i & 4 ? box.zmax() : box.zmin()));
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  auto types = typesOf(mesh);
  for (const auto& q : quads) {
    types[mesh.add_face(v[q[0]], v[q[1]], v[q[2]])] =
        static_cast<uint8_t>(FaceType::kBlockBoundary);
    types[mesh.add_face(v[q[0]], v[q[2]], v[q[3]])] =
        static_cast<uint8_t>(FaceType::kBlockBoundary);
  }
  return mesh;
}

// `mesh` rebuilt in an order that depends only on its geometry: vertices sorted by their
// coordinates, faces (each from its lowest vertex, orientation kept) by their vertices. A
// corefinement numbers its output in the order it meets the intersections, which follows heap
// addresses; the re-simplification breaks ties by index; so without this the same scans give maps
// that differ from process to process. (A rarer dependence stays inside the corefinement: on some
// memory layouts it triangulates identical operands differently.)
struct CanonicalTriangle {
  std::array<uint32_t, 3> corners;
  uint8_t type;
};

// The mesh of `points` and `triangles` (corners index `points`) in canonical order. Throws
// Rejected if they do not form a manifold mesh.
SurfaceMesh canonicalMesh(const std::vector<Kernel::Point_3>& points,
                          std::vector<CanonicalTriangle> triangles) {
  std::vector<uint32_t> order(points.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<uint32_t>(k);
  std::sort(order.begin(), order.end(), [&points](uint32_t a, uint32_t b) {
    const auto &p = points[a], &q = points[b];
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;  // coincident vertices (a degenerate mesh, rejected later anyway)
  });
  std::vector<uint32_t> number(points.size());
  for (size_t k = 0; k < order.size(); ++k) number[order[k]] = static_cast<uint32_t>(k);
  for (CanonicalTriangle& t : triangles) {
    for (uint32_t& corner : t.corners) corner = number[corner];
    std::rotate(t.corners.begin(), std::min_element(t.corners.begin(), t.corners.end()),
                t.corners.end());
  }
  std::sort(
      triangles.begin(), triangles.end(),
      [](const CanonicalTriangle& a, const CanonicalTriangle& b) { return a.corners < b.corners; });
  SurfaceMesh canonical;
  canonical.reserve(static_cast<SurfaceMesh::size_type>(order.size()),
                    static_cast<SurfaceMesh::size_type>(3 * triangles.size() / 2),
                    static_cast<SurfaceMesh::size_type>(triangles.size()));
  for (uint32_t v : order) canonical.add_vertex(points[v]);
  auto canonical_types = typesOf(canonical);
  for (const CanonicalTriangle& t : triangles) {
    const Face f =
        canonical.add_face(Vertex(t.corners[0]), Vertex(t.corners[1]), Vertex(t.corners[2]));
    if (f == SurfaceMesh::null_face()) throw Rejected("the result is not a manifold mesh");
    canonical_types[f] = t.type;
  }
  return canonical;
}

// `mesh` rebuilt in an order that depends only on its geometry: vertices sorted by their
// coordinates, faces (each from its lowest vertex, orientation kept) by their vertices. A
// corefinement numbers its output in the order it meets the intersections, which follows heap
// addresses; the re-simplification breaks ties by index; so without this the same scans give maps
// that differ from process to process. (A rarer dependence stays inside the corefinement: on some
// memory layouts it triangulates identical operands differently.)
SurfaceMesh canonicalMesh(const SurfaceMesh& mesh) {
  std::vector<Kernel::Point_3> points;
  points.reserve(mesh.number_of_vertices());
  std::vector<uint32_t> number(mesh.number_of_vertices() + mesh.number_of_removed_vertices());
  for (Vertex v : mesh.vertices()) {
    number[v.idx()] = static_cast<uint32_t>(points.size());
    points.push_back(mesh.point(v));
  }
  std::vector<CanonicalTriangle> triangles;
  triangles.reserve(mesh.number_of_faces());
  const auto types = mesh.property_map<Face, uint8_t>(kFaceTypePropertyName);
  for (Face f : mesh.faces()) {
    CanonicalTriangle t{{0, 0, 0}, types.second ? types.first[f] : uint8_t(0)};
    int i = 0;
    for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (i < 3) t.corners[i] = number[v.idx()];
      ++i;
    }
    if (i != 3) throw Rejected("the result has a face that is not a triangle");
    triangles.push_back(t);
  }
  return canonicalMesh(points, std::move(triangles));
}

// The same for a polyhedron.
SurfaceMesh canonicalMesh(const Polyhedron& polyhedron) {
  std::vector<Kernel::Point_3> points;
  points.reserve(polyhedron.vertices.size());
  for (const auto& v : polyhedron.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<CanonicalTriangle> triangles;
  triangles.reserve(polyhedron.faces.size());
  for (int f = 0; f < polyhedron.faceCount(); ++f) {
    const auto& face = polyhedron.faces[f];
    triangles.push_back({{static_cast<uint32_t>(face[0]), static_cast<uint32_t>(face[1]),
                          static_cast<uint32_t>(face[2])},
                         static_cast<uint8_t>(polyhedron.face_types[f])});
  }
  return canonicalMesh(points, std::move(triangles));
}

// Snaps the vertices of block walls exactly onto the wall planes (rounded intersection points may
// miss them by an ulp, and walls must match across operations exactly).
void snapWalls(const BlockKey& key, const BlockGrid& grid, SurfaceMesh* mesh) {
  const auto box = grid.cubeOf(key);
  const double low[3] = {box.xmin(), box.ymin(), box.zmin()},
               high[3] = {box.xmax(), box.ymax(), box.zmax()};
  const double tolerance = 1e-9 * std::max(1.0, grid.size_m);
  const auto types = typesOf(*mesh);
  for (Face f : mesh->faces()) {
    if (types[f] != static_cast<uint8_t>(FaceType::kBlockBoundary)) continue;
    std::vector<Vertex> corners;
    for (Vertex v : CGAL::vertices_around_face(mesh->halfedge(f), *mesh)) corners.push_back(v);
    for (int axis = 0; axis < 3; ++axis) {
      for (double plane : {low[axis], high[axis]}) {
        bool on_plane = true;
        for (Vertex v : corners)
          on_plane = on_plane && std::abs(mesh->point(v)[axis] - plane) <= tolerance;
        if (!on_plane) continue;
        for (Vertex v : corners) {
          const auto& p = mesh->point(v);
          double c[3] = {p.x(), p.y(), p.z()};
          c[axis] = plane;
          mesh->point(v) = Kernel::Point_3(c[0], c[1], c[2]);
        }
      }
    }
  }
}

// `unchanged` (optional): a valid mesh that `mesh` shares faces with (the block it was made from):
// only pairs with a face not in it are tested for crossings.
Defect findDefect(const SurfaceMesh& mesh, Checks checks, const SurfaceMesh* unchanged) {
  Defect defect;
  if (mesh.is_empty()) return defect;
  if (!CGAL::is_closed(mesh)) {
    defect.reason = "the result is not closed";
    return defect;
  }
  std::vector<SurfaceMesh::Halfedge_index> pinched;
  PMP::non_manifold_vertices(mesh, std::back_inserter(pinched));
  for (auto h : pinched) defect.regions.push_back(mesh.point(mesh.target(h)).bbox());
  if (!pinched.empty()) defect.reason = "the result has non-manifold vertices";
  for (Face f : mesh.faces()) {
    // Degenerate exactly, or so thin that its normal vanishes in double precision (the planner and
    // every consumer of the map compute normals in doubles).
    // From every corner: which corner a consumer starts from changes the rounding.
    bool vanishes = false;
    for (auto h : CGAL::halfedges_around_face(mesh.halfedge(f), mesh)) {
      const Kernel::Vector_3 normal =
          CGAL::cross_product(mesh.point(mesh.target(h)) - mesh.point(mesh.source(h)),
                              mesh.point(mesh.target(mesh.next(h))) - mesh.point(mesh.source(h)));
      vanishes = vanishes || normal.squared_length() == 0.0;
    }
    if (!PMP::is_degenerate_triangle_face(f, mesh) && !vanishes) continue;
    if (defect.reason.empty()) defect.reason = "the result has a degenerate face";
    defect.degenerate_faces = true;
    for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      defect.regions.push_back(mesh.point(v).bbox());
  }
  if (!defect.reason.empty() || checks == Checks::kTopology) return defect;
  std::vector<std::pair<Face, Face>> crossing;
  if (unchanged == nullptr) {
    PMP::self_intersections(mesh, std::back_inserter(crossing));
  } else {
    crossing = crossingFacesOutside(mesh, *unchanged);
  }
  for (const auto& pair : crossing) {
    for (Face f : {pair.first, pair.second}) {
      for (Vertex v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
        defect.regions.push_back(mesh.point(v).bbox());
    }
  }
  if (!crossing.empty()) {
    defect.reason = "the result intersects itself";
    return defect;
  }
  if (!(PMP::volume(mesh) > 0.0)) {
    defect.reason = "the result is not outward-oriented";
    return defect;
  }
  // Closed, manifold and intersection-free is not enough for the next corefinement: an inside-out
  // component outside the rest (simplification or rounding can turn a small piece of free space
  // over) breaks its inside/outside classification, and every later union of the block fails.
  if (!PMP::does_bound_a_volume(mesh)) {
    defect.reason = "the result does not bound a volume (an inside-out component)";
    defect.inside_out = true;
  }
  return defect;
}

// The defect of `mesh`, after turning its inside-out components the right way out if that was one
// (PMP::orient_to_bound_a_volume; they are small pieces of free space that a collapse or rounding
// turned over, and only their orientation is wrong).
Defect findDefectReorienting(SurfaceMesh* mesh, const SurfaceMesh* unchanged) {
  Defect defect = findDefect(*mesh, Checks::kAll, unchanged);
  if (!defect.inside_out) return defect;
  PMP::orient_to_bound_a_volume(*mesh);
  return findDefect(*mesh, Checks::kAll, unchanged);
}

}  // namespace block_operations
}  // namespace polyhedral_exploration
