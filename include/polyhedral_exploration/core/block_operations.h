// The world map's block operations (world_map.cpp's internals, in block_operations.cpp): the typed
// boolean operations of a scan with a block (corefinement with face types kept, coincident-type
// resolution, exact fallback, simplification within a tolerance), clipping a scan to a block,
// canonical block form, welding, the defect checks, and the scan's erosion.
#pragma once

#include <CGAL/Bbox_3.h>
#include <CGAL/Polygon_mesh_processing/measure.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/block_simplification.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {
namespace block_operations {

namespace PMP = CGAL::Polygon_mesh_processing;
using Face = SurfaceMesh::Face_index;
using Vertex = SurfaceMesh::Vertex_index;
using Edge = SurfaceMesh::Edge_index;

// A failure that rejects the whole scan.
struct Rejected : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Why a mesh is not a valid block polyhedron ("" if it is), and where.
struct Defect {
  std::string reason;
  std::vector<CGAL::Bbox_3> regions;  // the corners of the offending faces, the pinched vertices
  bool degenerate_faces = false;      // the reason is a degenerate face
  bool inside_out = false;  // the reason is an inside-out component (no regions: it is reoriented)
};

// What findDefect checks: everything, or only the cheap part (closed, manifold, no degenerate face)
// when the full check follows on the simplified mesh.
enum class Checks { kAll, kTopology };

enum class BooleanOperation { kIntersection, kUnion };

struct StageTimes {
  double boolean_ms = 0.0, simplify_ms = 0.0, validate_ms = 0.0;
  int simplifications_dropped = 0;
  int frozen_regions = 0;  // places where the simplification was held back to keep the block valid
  int exact_operations = 0;  // operations redone with exact constructions
  int rounding_repairs = 0;  // rounded exact results whose crossings were pushed apart
  int clip_fallbacks = 0;    // pieces cut by the corefinement because clipToBox could not
  // Of the results of the operations, before re-simplification: vertices at none of the operands'
  // points (where the corefinement cut one operand's faces with the other's), and faces. integrate
  // reports the unions' (a clip by the corefinement, a rare fallback, counts here too, unreported).
  int intersection_vertices = 0;
  int unsimplified_faces = 0;
  // With `measure` (WorldMapConfig::measure_simplification): see IntegrationReport.
  bool measure = false;
  double measured_m2 = 0.0, beyond_m2 = 0.0, max_m = 0.0;
};

// `unchanged` (optional): a valid mesh that `mesh` shares faces with (the block it was made from):
// only pairs with a face not in it are tested for crossings.
Defect findDefect(const SurfaceMesh& mesh, Checks checks = Checks::kAll,
                  const SurfaceMesh* unchanged = nullptr);

// The block's cube as a closed mesh, outward-oriented, every face a block wall.
SurfaceMesh cubeMesh(const BlockKey& key, const BlockGrid& grid);

// The scan simplified as the blocks are (within `tolerance`; it lies on no block wall), if that
// leaves it valid, else the scan as it is. Its pieces are cut from the simplified scan: simplifying
// only each piece simplified the scan over again in every block it reaches. (On the shipped frames,
// a 1,358-face scan came out at 616 faces.)
SurfaceMesh simplifiedScan(const SurfaceMesh& scan, const SimplifyTolerance& tolerance,
                           StageTimes* times);

// a op b with face types, simplified within `tolerance` (0: not simplified), as a valid block.
// Double precision first; if its rounded intersection points leave the result invalid, the
// operation is redone with exact constructions, rounded, repaired where rounding broke it, checked
// and then simplified. Throws Rejected with the reason when neither works.
SurfaceMesh booleanWithTypes(const SurfaceMesh& a_in, const SurfaceMesh& b_in, BooleanOperation op,
                             const BlockKey& key, const BlockGrid& grid,
                             const SimplifyTolerance& tolerance, StageTimes* times);

// The scan's share of the block (scan and cube intersected), simplified within `tolerance` and
// checked like the result of every operation. Cut by clipToBox; where that leaves a case to the
// corefinement, or its piece is not a valid block, by booleanWithTypes. Throws Rejected as that.
SurfaceMesh clipToBlock(const SurfaceMesh& scan, const Polyhedron& scan_faces, const BlockKey& key,
                        const BlockGrid& grid, const SimplifyTolerance& tolerance,
                        StageTimes* times);

// `block` (valid) with its clusters of vertices under kWeldEdgeM apart welded (vertex_welding.h)
// where the welded block stays valid (checked where it changed): all at once, else one cluster
// after another, each kept if the block stays valid with it.
SurfaceMesh weldedBlock(SurfaceMesh block, const BlockKey& key, const BlockGrid& grid,
                        IntegrationReport* report);

// Per vertex of `scan`: 1 if it is a corner of a face of `type`.
std::vector<uint8_t> verticesOnType(const Polyhedron& scan, FaceType type);

// The scan shrunk towards its sensor: every vertex by `erosion` metres, and the vertices of the far
// frontier (those on frontier-far faces and on no obstacle face) by `far_erosion` more; never past
// the sensor.
Polyhedron erode(const Polyhedron& scan, const Eigen::Vector3d& sensor, double erosion,
                 double far_erosion);

// Canonical block form: the mesh rebuilt in an order that depends only on its geometry (so that
// the same scans give the same map in every process).
SurfaceMesh canonicalMesh(const SurfaceMesh& mesh);
SurfaceMesh canonicalMesh(const Polyhedron& polyhedron);

// Snaps the vertices of block walls exactly onto the wall planes.
void snapWalls(const BlockKey& key, const BlockGrid& grid, SurfaceMesh* mesh);

// findDefect after turning inside-out components the right way out, if that was the defect.
Defect findDefectReorienting(SurfaceMesh* mesh, const SurfaceMesh* unchanged = nullptr);

// The byte per face named `name` (added, 0, where the mesh has none yet).
template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Face_index, uint8_t> faceBytes(
    Mesh& mesh, const char* name) {
  return mesh.template add_property_map<typename Mesh::Face_index, uint8_t>(name, 0).first;
}

template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Face_index, uint8_t> typesOf(Mesh& mesh) {
  return faceBytes(mesh, kFaceTypePropertyName);
}

// A mesh of another kernel (the exact fallback's) with the face types; throws Rejected where
// rounding breaks the connectivity.
template <class From, class To>
To convertMesh(const From& from) {
  To to;
  std::vector<typename To::Vertex_index> vertices(from.number_of_vertices() +
                                                  from.number_of_removed_vertices());
  for (auto v : from.vertices()) {
    const auto& p = from.point(v);
    vertices[v.idx()] = to.add_vertex(
        typename To::Point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())));
  }
  auto from_types =
      from.template property_map<typename From::Face_index, uint8_t>(kFaceTypePropertyName);
  auto to_types = typesOf(to);
  for (auto f : from.faces()) {
    std::vector<typename To::Vertex_index> corners;
    for (auto v : CGAL::vertices_around_face(from.halfedge(f), from))
      corners.push_back(vertices[v.idx()]);
    const auto g = to.add_face(corners);
    if (g == To::null_face()) throw Rejected("rounding the exact union broke its connectivity");
    to_types[g] = from_types.second ? from_types.first[f] : 0;
  }
  return to;
}

}  // namespace block_operations
}  // namespace polyhedral_exploration
