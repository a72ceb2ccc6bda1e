#include "polyhedral_exploration/core/typed_surface_mesh.h"

#include <algorithm>
#include <vector>

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>

#include <stdexcept>
#include <vector>

namespace polyhedral_exploration {
namespace {
constexpr const char* kFaceTypeProperty = kFaceTypePropertyName;
}

FaceTypeMap faceTypeMap(SurfaceMesh& mesh) {
  return mesh.add_property_map<SurfaceMesh::Face_index, uint8_t>(kFaceTypeProperty, 0).first;
}

FaceType faceTypeOf(const SurfaceMesh& mesh, SurfaceMesh::Face_index f) {
  const auto found = mesh.property_map<SurfaceMesh::Face_index, uint8_t>(kFaceTypeProperty);
  return found.second ? static_cast<FaceType>(found.first[f]) : FaceType::kObstacle;
}

SurfaceMesh toSurfaceMesh(const Polyhedron& polyhedron) {
  std::vector<Kernel::Point_3> points;
  points.reserve(polyhedron.vertices.size());
  for (const auto& v : polyhedron.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(polyhedron.faces.size());
  for (const auto& f : polyhedron.faces) {
    polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  }
  namespace PMP = CGAL::Polygon_mesh_processing;
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    throw std::invalid_argument("faces do not form a manifold, consistently oriented mesh");
  }
  SurfaceMesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  // polygon_soup_to_polygon_mesh adds faces in soup order, so face i is polygon i.
  FaceTypeMap types = faceTypeMap(mesh);
  for (std::size_t i = 0; i < polyhedron.face_types.size(); ++i) {
    types[SurfaceMesh::Face_index(static_cast<SurfaceMesh::size_type>(i))] =
        static_cast<uint8_t>(polyhedron.face_types[i]);
  }
  return mesh;
}

Polyhedron toPolyhedron(const SurfaceMesh& mesh) {
  Polyhedron result;
  result.vertices.reserve(mesh.number_of_vertices());
  // Vertices numbered in index order, skipping removed ones.
  std::vector<int> number(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), -1);
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    number[v.idx()] = result.vertexCount();
    result.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  result.faces.reserve(mesh.number_of_faces());
  for (auto f : mesh.faces()) {
    std::array<int, 3> face{};
    int i = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
      if (i < 3) face[i] = number[v.idx()];
      ++i;
    }
    if (i != 3) throw std::invalid_argument("mesh has a face that is not a triangle");
    // Canonical: the lowest vertex first (orientation kept), whichever half-edge the face names.
    const int lowest = static_cast<int>(std::min_element(face.begin(), face.end()) - face.begin());
    std::rotate(face.begin(), face.begin() + lowest, face.end());
    result.faces.push_back(face);
    result.face_types.push_back(faceTypeOf(mesh, f));
  }
  return result;
}

size_t memoryBytes(const SurfaceMesh& mesh) {
  // Surface_mesh: per vertex a point and a halfedge; per halfedge next, previous, vertex, face;
  // per face a halfedge and the type.
  return mesh.number_of_vertices() * (sizeof(Kernel::Point_3) + 4) +
         mesh.number_of_halfedges() * 16 + mesh.number_of_faces() * (4 + 1);
}

}  // namespace polyhedral_exploration
