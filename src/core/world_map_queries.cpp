// WorldMap's queries that read the blocks alone: distances to observed obstacles, the keyframe
// rule, sizes and measures, the surface. The integration and its inside tests: world_map.cpp.
#include <CGAL/Polygon_mesh_processing/measure.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "polyhedral_exploration/core/keyframe_rule.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

namespace PMP = CGAL::Polygon_mesh_processing;
using Face = SurfaceMesh::Face_index;

template <typename TriangleDistance>
double WorldMap::nearestObstacle(const Eigen::Vector3d& p, double within,
                                 const TriangleDistance& distance) const {
  const BlockGrid grid = this->grid();
  const BlockKey lo = grid.keyOf(p.x() - within, p.y() - within, p.z() - within),
                 hi = grid.keyOf(p.x() + within, p.y() + within, p.z() + within);
  double best = within;
  for (const auto& [key, block] : blocks_) {
    if (key.x < lo.x || key.x > hi.x || key.y < lo.y || key.y > hi.y || key.z < lo.z ||
        key.z > hi.z) {
      continue;
    }
    for (const auto f : block.faces()) {
      if (faceTypeOf(block, f) != FaceType::kObstacle) continue;
      const auto h = block.halfedge(f);
      best = std::min(best, distance(block.point(block.source(h)), block.point(block.target(h)),
                                     block.point(block.target(block.next(h)))));
    }
  }
  return best;
}

double WorldMap::obstacleDistance(const Eigen::Vector3d& p, double within) const {
  const Kernel::Point_3 point(p.x(), p.y(), p.z());
  return nearestObstacle(p, within, [&point](const auto& a, const auto& b, const auto& c) {
    return std::sqrt(CGAL::to_double(CGAL::squared_distance(point, Kernel::Triangle_3(a, b, c))));
  });
}

double WorldMap::obstacleDistanceInView(const Eigen::Isometry3d& T_world_camera,
                                        const ViewPyramid& view, double within) const {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  auto inCamera = [&T_camera_world](const Kernel::Point_3& p) {
    return Eigen::Vector3d(T_camera_world * Eigen::Vector3d(CGAL::to_double(p.x()),
                                                            CGAL::to_double(p.y()),
                                                            CGAL::to_double(p.z())));
  };
  return nearestObstacle(T_world_camera.translation(), within,
                         [&](const auto& a, const auto& b, const auto& c) {
                           return view.distanceTo(inCamera(a), inCamera(b), inCamera(c));
                         });
}

bool WorldMap::isNewView(const Eigen::Isometry3d& T_world_sensor, std::string* why) const {
  return !nearKeyframe(T_world_sensor, 1.0, why);
}

bool WorldMap::standsAtKeyframe(const Eigen::Isometry3d& T_world_sensor) const {
  return nearKeyframe(T_world_sensor, kStandingStillShare, nullptr);
}

bool WorldMap::nearKeyframe(const Eigen::Isometry3d& T_world_sensor, double share,
                            std::string* why) const {
  const KeyframeNear near =
      keyframeNear(keyframes_, T_world_sensor, share * config_.keyframe_distance,
                   share * config_.keyframe_angle);
  if (near.index < 0) return false;
  if (why) {
    char text[128];
    std::snprintf(text, sizeof(text), "no new view (%.0f mm and %.1f deg from keyframe %d)",
                  1000 * near.distance_m, near.angle_deg, near.index);
    *why = text;
  }
  return true;
}

MapStats WorldMap::size() const {
  MapStats stats;
  stats.blocks = static_cast<int>(blocks_.size());
  for (const auto& entry : blocks_) {
    stats.faces += static_cast<int>(entry.second.number_of_faces());
    stats.vertices += static_cast<int>(entry.second.number_of_vertices());
    stats.bytes += memoryBytes(entry.second);
  }
  return stats;
}

MapStats WorldMap::stats() const {
  MapStats stats;
  stats.blocks = static_cast<int>(blocks_.size());
  for (const auto& entry : blocks_) {
    const SurfaceMesh& mesh = entry.second;
    stats.faces += static_cast<int>(mesh.number_of_faces());
    stats.vertices += static_cast<int>(mesh.number_of_vertices());
    stats.bytes += memoryBytes(mesh);
    stats.volume_m3 += PMP::volume(mesh);
    for (Face f : mesh.faces()) {
      const FaceType type = faceTypeOf(mesh, f);
      const double area = PMP::face_area(f, mesh);
      if (type == FaceType::kObstacle) stats.obstacle_area_m2 += area;
      if (isFrontier(type)) stats.frontier_area_m2 += area;
    }
  }
  return stats;
}

Polyhedron WorldMap::surface() const {
  Polyhedron result;
  for (const auto& entry : blocks_) {
    const Polyhedron block = toPolyhedron(entry.second);
    const int offset = result.vertexCount();
    result.vertices.insert(result.vertices.end(), block.vertices.begin(), block.vertices.end());
    for (int f = 0; f < block.faceCount(); ++f) {
      if (!isSurfaceOrFrontier(block.face_types[f])) continue;
      const auto& face = block.faces[f];
      result.faces.push_back({face[0] + offset, face[1] + offset, face[2] + offset});
      result.face_types.push_back(block.face_types[f]);
    }
  }
  return result;
}

}  // namespace polyhedral_exploration
