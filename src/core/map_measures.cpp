#include "polyhedral_exploration/core/map_measures.h"

#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Side_of_triangle_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "polyhedral_exploration/core/box_clipping.h"

namespace polyhedral_exploration {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;

// The area of the part of triangle (a, b, c) inside `box` (Sutherland-Hodgman against its six
// planes).
double clippedArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::AlignedBox3d& box) {
  std::vector<Eigen::Vector3d> polygon = {a, b, c}, next;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const double plane = side == 0 ? box.min()[axis] : box.max()[axis];
      auto inside = [&](const Eigen::Vector3d& p) {
        return side == 0 ? p[axis] >= plane : p[axis] <= plane;
      };
      next.clear();
      for (size_t i = 0; i < polygon.size(); ++i) {
        const Eigen::Vector3d& p = polygon[i];
        const Eigen::Vector3d& q = polygon[(i + 1) % polygon.size()];
        if (inside(p)) next.push_back(p);
        if (inside(p) != inside(q)) {
          const double t = (plane - p[axis]) / (q[axis] - p[axis]);
          next.push_back(p + t * (q - p));
        }
      }
      polygon.swap(next);
      if (polygon.size() < 3) return 0.0;
    }
  }
  Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
  for (size_t i = 1; i + 1 < polygon.size(); ++i) {
    twice_area += (polygon[i] - polygon[0]).cross(polygon[i + 1] - polygon[0]);
  }
  return 0.5 * twice_area.norm();
}

double volumeOf(const Polyhedron& solid) {
  double six_volume = 0.0;
  for (const auto& f : solid.faces) {
    six_volume += solid.vertices[f[0]].dot(solid.vertices[f[1]].cross(solid.vertices[f[2]]));
  }
  return six_volume / 6.0;
}

// The free volume of `block` inside `box` by sampling the overlap every `spacing` metres.
double sampledVolume(const SurfaceMesh& block, const Eigen::AlignedBox3d& box, double spacing) {
  const CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel> inside(block);
  const Eigen::Vector3d size = box.sizes();
  const int nx = std::max(1, static_cast<int>(std::ceil(size.x() / spacing)));
  const int ny = std::max(1, static_cast<int>(std::ceil(size.y() / spacing)));
  const int nz = std::max(1, static_cast<int>(std::ceil(size.z() / spacing)));
  long count = 0;
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      for (int k = 0; k < nz; ++k) {
        const Eigen::Vector3d p =
            box.min() + Eigen::Vector3d((i + 0.5) * size.x() / nx, (j + 0.5) * size.y() / ny,
                                        (k + 0.5) * size.z() / nz);
        count += inside(Kernel::Point_3(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE ? 1 : 0;
      }
    }
  }
  return box.volume() * count / (static_cast<double>(nx) * ny * nz);
}

// One block's measures within `box`.
MeasuresWithin measureBlock(const BlockKey& key, const SurfaceMesh& mesh, const BlockGrid& grid,
                            const Eigen::AlignedBox3d& box) {
  MeasuresWithin measures;
  const auto cube = grid.cubeOf(key);
  const Eigen::AlignedBox3d cube_box(Eigen::Vector3d(cube.xmin(), cube.ymin(), cube.zmin()),
                                     Eigen::Vector3d(cube.xmax(), cube.ymax(), cube.zmax()));
  const Eigen::AlignedBox3d overlap = box.isEmpty() ? cube_box : cube_box.intersection(box);
  if (overlap.isEmpty()) return measures;
  const Polyhedron block = toPolyhedron(mesh);
  for (int f = 0; f < block.faceCount(); ++f) {
    const FaceType type = block.face_types[f];
    if (!isSurfaceOrFrontier(type)) continue;
    const auto& face = block.faces[f];
    const double area = clippedArea(block.vertices[face[0]], block.vertices[face[1]],
                                    block.vertices[face[2]], overlap);
    (type == FaceType::kObstacle ? measures.obstacle_area_m2 : measures.frontier_area_m2) += area;
  }
  if (overlap.isApprox(cube_box)) {
    measures.volume_m3 = volumeOf(block);
    return measures;
  }
  Polyhedron clipped;
  if (clipToBox(block, overlap, FaceType::kBlockBoundary, &clipped)) {
    measures.volume_m3 = volumeOf(clipped);
    return measures;
  }
  try {  // the corefinement's clip, exact
    SurfaceMesh copy = mesh;
    const Kernel::Iso_cuboid_3 cut(overlap.min().x(), overlap.min().y(), overlap.min().z(),
                                   overlap.max().x(), overlap.max().y(), overlap.max().z());
    if (PMP::clip(copy, cut, CGAL::parameters::clip_volume(true))) {
      measures.volume_m3 = PMP::volume(copy);
      return measures;
    }
  } catch (const std::exception&) {
  }
  measures.volume_m3 = sampledVolume(mesh, overlap, 0.05);
  ++measures.approximated_blocks;
  return measures;
}

}  // namespace

MeasuresWithin measureWithin(const WorldMap& map, const Eigen::AlignedBox3d& box,
                             MeasureCache* cache) {
  if (cache != nullptr && !cache->box.isApprox(box)) {
    cache->blocks.clear();
    cache->box = box;
  }
  MeasuresWithin measures;
  const BlockGrid grid = map.grid();
  for (const auto& entry : map.blocks()) {
    const uint64_t revision = map.blockRevision(entry.first);
    if (cache == nullptr) {
      measures += measureBlock(entry.first, entry.second, grid, box);
      continue;
    }
    auto& cached = cache->blocks[entry.first];
    if (cached.first != revision || revision == 0) {
      cached = {revision, measureBlock(entry.first, entry.second, grid, box)};
    }
    measures += cached.second;
  }
  return measures;
}

}  // namespace polyhedral_exploration
