#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

std::array<int, kFaceTypeCount> Polyhedron::faceTypeCounts() const {
  std::array<int, kFaceTypeCount> counts{};
  for (FaceType type : face_types) ++counts[static_cast<int>(type)];
  return counts;
}

Polyhedron buildScanPolyhedron(const GridMesh& mesh, bool connect_origin) {
  Polyhedron polyhedron;
  std::vector<int> index(mesh.vertexSlots(), -1);
  polyhedron.vertices.reserve(mesh.vertexCount() + 1);
  for (int v = 0; v < mesh.vertexSlots(); ++v) {
    if (!mesh.vertexAlive(v)) continue;
    index[v] = polyhedron.vertexCount();
    polyhedron.vertices.push_back(mesh.point(v).cast<double>());
  }
  const int origin = polyhedron.vertexCount();
  if (connect_origin) polyhedron.vertices.emplace_back(Eigen::Vector3d::Zero());
  polyhedron.faces.reserve(mesh.faceCount() + 2 * (mesh.width() + mesh.height()));
  for (int f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto& fv = mesh.faceVertices(f);
    polyhedron.faces.push_back({index[fv[0]], index[fv[1]], index[fv[2]]});
    polyhedron.face_types.push_back(mesh.faceType(f));
  }
  if (!connect_origin) return polyhedron;
  // Every border edge a->b of a grid face gets the closing face b->a->origin: each edge is then
  // used once in each direction, so the polyhedron is closed and consistently oriented.
  for (int f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto& fv = mesh.faceVertices(f);
    for (int i = 0; i < 3; ++i) {
      if (mesh.faceNeighbors(f)[i] >= 0) continue;
      const int a = fv[(i + 1) % 3], b = fv[(i + 2) % 3];
      polyhedron.faces.push_back({index[b], index[a], origin});
      polyhedron.face_types.push_back(FaceType::kFrontierSide);
    }
  }
  return polyhedron;
}

void transformPolyhedron(const Eigen::Isometry3d& T_world_camera, Polyhedron* polyhedron) {
  for (Eigen::Vector3d& vertex : polyhedron->vertices) vertex = T_world_camera * vertex;
}

}  // namespace polyhedral_exploration
