#include "polyhedral_exploration/core/mesh_validation.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <sstream>
#include <unordered_map>
#include <vector>

namespace polyhedral_exploration {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

}  // namespace

std::string MeshValidity::describe() const {
  if (isValidSolid()) return "valid solid";
  std::ostringstream out;
  const char* separator = "";
  auto add = [&](const std::string& text) {
    out << separator << text;
    separator = ", ";
  };
  if (boundary_edges > 0) add("open (" + std::to_string(boundary_edges) + " boundary edges)");
  if (nonmanifold_edges > 0) add(std::to_string(nonmanifold_edges) + " non-manifold edges");
  if (nonmanifold_vertices > 0)
    add(std::to_string(nonmanifold_vertices) + " non-manifold vertices");
  if (degenerate_faces > 0) add(std::to_string(degenerate_faces) + " degenerate faces");
  if (!self_intersection_checked) add("self-intersection not checked");
  if (self_intersecting) add("self-intersecting");
  if (self_intersection_checked && !self_intersecting && !bounds_volume)
    add("does not bound a volume (an inside-out component)");
  if (!(volume_m3 > 0.0)) add("volume " + std::to_string(volume_m3) + " m^3 (not outward)");
  if (euler_characteristic != 2)
    add("Euler characteristic " + std::to_string(euler_characteristic));
  return out.str();
}

MeshValidity validateMesh(const Polyhedron& mesh, bool check_self_intersections) {
  MeshValidity validity;
  validity.faces = mesh.faceCount();
  std::unordered_map<uint64_t, int> directed;  // directed edge -> number of faces using it
  directed.reserve(3 * mesh.faces.size());
  std::vector<int> faces_at(mesh.vertexCount(), 0);
  double six_volume = 0.0;
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d& p0 = mesh.vertices[face[0]];
    const Eigen::Vector3d& p1 = mesh.vertices[face[1]];
    const Eigen::Vector3d& p2 = mesh.vertices[face[2]];
    if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2] ||
        (p1 - p0).cross(p2 - p0).squaredNorm() == 0.0) {
      ++validity.degenerate_faces;
    }
    six_volume += p0.dot(p1.cross(p2));
    for (int i = 0; i < 3; ++i) {
      ++directed[directedEdgeKey(face[i], face[(i + 1) % 3])];
      ++faces_at[face[i]];
    }
  }
  validity.volume_m3 = six_volume / 6.0;
  int half_edges = 0;
  for (const auto& entry : directed) {
    const int a = static_cast<int>(entry.first >> 32),
              b = static_cast<int>(entry.first & 0xffffffffu);
    const auto reverse = directed.find(directedEdgeKey(b, a));
    const int back = reverse == directed.end() ? 0 : reverse->second;
    if (entry.second > 1) ++validity.nonmanifold_edges;
    if (back == 0) ++validity.boundary_edges;
    half_edges += entry.second;
    if (back == 0) ++half_edges;  // a boundary edge counts once in E
  }
  validity.edges = half_edges / 2;
  // Vertex fans: at vertex v, face (v, b, c) links b -> c; a manifold closed fan is one cycle.
  std::vector<std::vector<std::pair<int, int>>> links(mesh.vertexCount());
  for (const auto& face : mesh.faces) {
    for (int i = 0; i < 3; ++i) links[face[i]].emplace_back(face[(i + 1) % 3], face[(i + 2) % 3]);
  }
  for (int v = 0; v < mesh.vertexCount(); ++v) {
    if (faces_at[v] == 0) continue;
    ++validity.vertices_used;
    const auto& link = links[v];
    std::unordered_map<int, int> next;
    for (const auto& step : link) next[step.first] = step.second;
    int length = 0;
    int at = link.front().first;
    do {
      const auto it = next.find(at);
      if (it == next.end()) break;
      at = it->second;
      ++length;
    } while (at != link.front().first && length <= static_cast<int>(link.size()));
    if (length != static_cast<int>(link.size()) || next.size() != link.size()) {
      ++validity.nonmanifold_vertices;
    }
  }
  validity.euler_characteristic = validity.vertices_used - validity.edges + validity.faces;
  if (check_self_intersections && validity.manifold() && validity.degenerate_faces == 0) {
    std::vector<Kernel::Point_3> points;
    points.reserve(mesh.vertices.size());
    for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
    std::vector<std::array<std::size_t, 3>> polygons;
    polygons.reserve(mesh.faces.size());
    for (const auto& f : mesh.faces)
      polygons.push_back({std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
    if (CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons)) {
      SurfaceMesh surface;
      CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, surface);
      validity.self_intersecting = CGAL::Polygon_mesh_processing::does_self_intersect(surface);
      validity.self_intersection_checked = true;
      validity.bounds_volume = !validity.self_intersecting && validity.closed() &&
                               CGAL::Polygon_mesh_processing::does_bound_a_volume(surface);
    }
  }
  return validity;
}

}  // namespace polyhedral_exploration
