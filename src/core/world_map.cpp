#include "polyhedral_exploration/core/world_map.h"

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
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Face = SurfaceMesh::Face_index;
using Vertex = SurfaceMesh::Vertex_index;
using Edge = SurfaceMesh::Edge_index;

// A failure that rejects the whole scan.
struct Rejected : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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

// Faces that may lie on a face of the other operand of an operation whose type outranks theirs (1;
// see markMayCoincide): the only ones resolveCoincidentTypes has to look at.
constexpr const char* kMayCoincidePropertyName = "f:may_coincide";

template <class Mesh>
typename Mesh::template Property_map<typename Mesh::Face_index, uint8_t> mayCoincideOf(Mesh& mesh) {
  return faceBytes(mesh, kMayCoincidePropertyName);
}

// Carries face types (and kMayCoincidePropertyName) through a corefinement: sub-faces inherit their
// parent's, copies keep theirs.
template <class Mesh>
struct TypeVisitor : PMP::Corefinement::Default_visitor<Mesh> {
  using FaceIndex = typename Mesh::Face_index;
  using FaceByteMap = typename Mesh::template Property_map<FaceIndex, uint8_t>;
  struct Maps {
    const Mesh* mesh;
    FaceByteMap types, may_coincide;
  };
  std::vector<Maps> maps;
  uint8_t parent_type = 0, parent_may_coincide = 0;

  Maps& of(const Mesh& mesh) {
    for (auto& entry : maps) {
      if (entry.mesh == &mesh) return entry;
    }
    throw std::logic_error("face type map missing for a corefinement operand");
  }
  void add(Mesh& mesh) { maps.push_back({&mesh, typesOf(mesh), mayCoincideOf(mesh)}); }

  void before_subface_creations(FaceIndex f, Mesh& mesh) {
    const Maps& m = of(mesh);
    parent_type = m.types[f];
    parent_may_coincide = m.may_coincide[f];
  }
  void after_subface_created(FaceIndex f, Mesh& mesh) {
    Maps& m = of(mesh);
    m.types[f] = parent_type;
    m.may_coincide[f] = parent_may_coincide;
  }
  void after_face_copy(FaceIndex from, const Mesh& source, FaceIndex to, Mesh& target) {
    const Maps& s = of(source);
    Maps& t = of(target);
    t.types[to] = s.types[from];
    t.may_coincide[to] = s.may_coincide[from];
  }
  // The corefinement's progress callbacks: an operation past the integration's deadline is
  // abandoned (deadline.h; the operands are copies, the map is untouched).
  void progress_filtering_intersections(double) const { checkDeadline(); }
  void edge_face_intersections_step() const { checkDeadline(); }
  void triangulating_faces_step() const { checkDeadline(); }
  void build_output_step() const { checkDeadline(); }
};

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

// `unchanged` (optional): a valid mesh that `mesh` shares faces with (the block it was made from):
// only pairs with a face not in it are tested for crossings.
Defect findDefect(const SurfaceMesh& mesh, Checks checks = Checks::kAll,
                  const SurfaceMesh* unchanged = nullptr) {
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
Defect findDefectReorienting(SurfaceMesh* mesh, const SurfaceMesh* unchanged = nullptr) {
  Defect defect = findDefect(*mesh, Checks::kAll, unchanged);
  if (!defect.inside_out) return defect;
  PMP::orient_to_bound_a_volume(*mesh);
  return findDefect(*mesh, Checks::kAll, unchanged);
}

// Grows each region by `margin` metres on every side and adds it to `frozen`.
void freeze(const std::vector<CGAL::Bbox_3>& regions, double margin,
            std::vector<CGAL::Bbox_3>* frozen) {
  for (const auto& r : regions) {
    frozen->emplace_back(r.xmin() - margin, r.ymin() - margin, r.zmin() - margin, r.xmax() + margin,
                         r.ymax() + margin, r.zmax() + margin);
  }
}

// How many times a simplification that broke the block is redone with the broken places frozen.
constexpr int kSimplificationRounds = 6;

// Rank of a face type where faces of two operands coincide: the higher one is kept.
int rankInClip(FaceType type) {  // the scan's own faces beat the cube's walls
  return type == FaceType::kObstacle ? 3 : (type == FaceType::kBlockBoundary ? 0 : 2);
}
int rankInUnion(FaceType type) {  // free space continuing through a wall beats any surface there
  return type == FaceType::kBlockBoundary ? 4 : (type == FaceType::kObstacle ? 3 : 2);
}

// Marks (kMayCoincidePropertyName) the faces of `a` and of `b` that are coplanar with a face of the
// other whose type outranks theirs and whose box meets theirs (exact predicates; a degenerate face
// is coplanar with anything): the faces of an operation's result that lie on a face of an operand
// are parts of these. On the shipped frames (0.02 m^2 minimum change area; counted in an
// instrumented build), 42 of the 65,008 faces of the 51 unions' results (none in 38 unions; most
// coplanar pairs are walls on walls, of one rank): marking and resolving took ~2.3 ms per keyframe,
// against ~8.8 ms for a search from every result face (medians).
template <class Mesh>
void markMayCoincide(int (*rank)(FaceType), Mesh* a, Mesh* b) {
  using Face = typename Mesh::Face_index;
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, Face>;
  auto boxesOf = [](const Mesh& mesh) {
    std::vector<Box> boxes;
    boxes.reserve(mesh.number_of_faces());
    for (Face f : mesh.faces()) boxes.emplace_back(PMP::face_bbox(f, mesh), f);
    return boxes;
  };
  std::vector<Box> boxes_a = boxesOf(*a), boxes_b = boxesOf(*b);
  const auto types_a = typesOf(*a), types_b = typesOf(*b);
  auto marks_a = mayCoincideOf(*a), marks_b = mayCoincideOf(*b);
  auto cornersOf = [](const Mesh& mesh, Face f, typename Mesh::Point* corners) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) corners[k++] = mesh.point(v);
  };
  auto markLowerIfCoplanar = [&](const Box& box_a, const Box& box_b) {
    const Face fa = box_a.info(), fb = box_b.info();
    const int rank_a = rank(static_cast<FaceType>(types_a[fa])),
              rank_b = rank(static_cast<FaceType>(types_b[fb]));
    if (rank_a == rank_b) return;
    auto& mark = rank_a < rank_b ? marks_a[fa] : marks_b[fb];
    if (mark != 0) return;
    typename Mesh::Point p[3], q[3];
    cornersOf(*a, fa, p);
    cornersOf(*b, fb, q);
    for (const auto& corner : q) {
      if (!CGAL::coplanar(p[0], p[1], p[2], corner)) return;
    }
    mark = 1;
  };
  CGAL::box_intersection_d(boxes_a.begin(), boxes_a.end(), boxes_b.begin(), boxes_b.end(),
                           markLowerIfCoplanar);
}

// Where an output face lies on a face of an operand (coplanar, same orientation), keeps the type
// of higher rank. `only_marked`: only the faces markMayCoincide marked (carried into `out` by the
// corefinement) can.
void resolveCoincidentTypes(const SurfaceMesh& a, const SurfaceMesh& b, int (*rank)(FaceType),
                            SurfaceMesh* out, bool only_marked = false) {
  using Triangles = std::vector<Kernel::Triangle_3>;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  auto triangleOf = [](const SurfaceMesh& mesh, Face f) {
    const auto h = mesh.halfedge(f);
    return Kernel::Triangle_3(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)),
                              mesh.point(mesh.target(mesh.next(h))));
  };
  const FaceType all_types[] = {FaceType::kObstacle, FaceType::kFrontierFar,
                                FaceType::kFrontierSide, FaceType::kFrontierOcclusion,
                                FaceType::kBlockBoundary};
  int lowest = rank(all_types[0]), highest = lowest;
  for (FaceType type : all_types) {
    lowest = std::min(lowest, rank(type));
    highest = std::max(highest, rank(type));
  }
  auto out_types = typesOf(*out);
  std::vector<Face> looked_at;
  const auto marks = out->property_map<Face, uint8_t>(kMayCoincidePropertyName);
  for (Face f : out->faces()) {
    if (rank(static_cast<FaceType>(out_types[f])) >= highest) continue;
    if (only_marked && !(marks.second && marks.first[f] != 0)) continue;
    looked_at.push_back(f);
  }
  if (looked_at.empty()) return;
  // The operand faces that can win somewhere: those above the lowest rank, in one tree.
  Triangles triangles;
  std::vector<FaceType> types;
  for (const SurfaceMesh* operand : {&a, &b}) {
    for (Face g : operand->faces()) {
      const FaceType type = faceTypeOf(*operand, g);
      if (rank(type) <= lowest) continue;
      Kernel::Triangle_3 triangle = triangleOf(*operand, g);
      if (triangle.is_degenerate()) continue;
      triangles.push_back(std::move(triangle));
      types.push_back(type);
    }
  }
  if (triangles.empty()) return;
  const Tree tree(triangles.cbegin(), triangles.cend());
  std::vector<Triangles::const_iterator> candidates;
  for (Face f : looked_at) {
    const Kernel::Triangle_3 triangle = triangleOf(*out, f);
    const Kernel::Point_3 centroid = CGAL::centroid(triangle);
    // Operand faces whose boxes hold the centroid (a box query: no distance search).
    const double e = 1e-9;
    candidates.clear();
    tree.all_intersected_primitives(
        CGAL::Bbox_3(centroid.x() - e, centroid.y() - e, centroid.z() - e, centroid.x() + e,
                     centroid.y() + e, centroid.z() + e),
        std::back_inserter(candidates));
    const Kernel::Vector_3 n_out = triangle.supporting_plane().orthogonal_vector();
    for (const auto candidate : candidates) {
      const FaceType other = types[candidate - triangles.cbegin()];
      if (rank(other) <= rank(static_cast<FaceType>(out_types[f]))) continue;
      if (CGAL::squared_distance(*candidate, centroid) > 1e-20) continue;
      if (n_out * candidate->supporting_plane().orthogonal_vector() > 0)
        out_types[f] = static_cast<uint8_t>(other);
    }
  }
}

enum class BooleanOperation { kIntersection, kUnion };
auto rankOf(BooleanOperation op) {
  return op == BooleanOperation::kUnion ? rankInUnion : rankInClip;
}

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

template <class Mesh>
bool corefine(BooleanOperation op, Mesh& a, Mesh& b, Mesh& out) {
  TypeVisitor<Mesh> visitor;
  visitor.add(a);
  visitor.add(b);
  if (&out != &a && &out != &b) visitor.add(out);  // in place: out is an operand
  return op == BooleanOperation::kUnion
             ? PMP::corefine_and_compute_union(a, b, out, CGAL::parameters::visitor(visitor))
             : PMP::corefine_and_compute_intersection(a, b, out,
                                                      CGAL::parameters::visitor(visitor));
}

// What the result of an operation was made from, where that saves work (both optional): the
// sorted points of its operands (the simplification works around the others, see
// simplifyBlockMesh) and the valid block it changed (pairs of that block's faces cannot cross).
struct Origin {
  const std::vector<Kernel::Point_3>* settled = nullptr;
  const SurfaceMesh* unchanged = nullptr;
};

// `mesh` simplified within `tolerance` (not if it is off or the mesh is a bare box) and its defect
// after the full check.
Defect simplifyAndCheck(const SurfaceMesh& mesh, const Kernel::Iso_cuboid_3& cube,
                        const SimplifyTolerance& tolerance, const std::vector<CGAL::Bbox_3>& frozen,
                        const Origin& origin, StageTimes* times, SurfaceMesh* simplified) {
  StageClock clock;
  *simplified = mesh;
  if (!tolerance.off() && mesh.number_of_faces() > 12)
    simplifyBlockMesh(cube, tolerance, frozen, simplified, origin.settled);
  times->simplify_ms += clock.lapMs();
  const Defect defect = findDefectReorienting(simplified, origin.unchanged);
  times->validate_ms += clock.lapMs();
  return defect;
}

// `valid` re-simplified within `tolerance` (around what changed, see Origin). Where a
// simplification breaks the block (a collapse folds a face through one farther away than the
// simplifier checks), it is redone with the corners of the offending faces frozen; if that does not
// converge, the block stays unsimplified. `first_defect`: the defect of the simplification without
// frozen places, if the caller tried it.
SurfaceMesh simplifyValidBlock(const SurfaceMesh& valid, const Kernel::Iso_cuboid_3& cube,
                               const SimplifyTolerance& tolerance, const Origin& origin,
                               StageTimes* times, const Defect* first_defect = nullptr) {
  if (tolerance.off() || valid.number_of_faces() <= 12) return valid;
  std::vector<CGAL::Bbox_3> frozen;
  int round = 0;
  if (first_defect != nullptr) {
    if (first_defect->regions.empty()) {
      ++times->simplifications_dropped;
      return valid;
    }
    freeze(first_defect->regions, 1e-9, &frozen);
    round = 1;
  }
  for (; round < kSimplificationRounds; ++round) {
    SurfaceMesh simplified;
    const Defect defect =
        simplifyAndCheck(valid, cube, tolerance, frozen, origin, times, &simplified);
    if (defect.reason.empty()) {
      times->frozen_regions += static_cast<int>(frozen.size());
      return simplified;
    }
    if (defect.regions.empty()) break;
    freeze(defect.regions, 1e-9, &frozen);
  }
  ++times->simplifications_dropped;
  return valid;
}

// `result` of an operation (closed, manifold, no degenerate face: the caller checked) simplified
// within `tolerance` into a valid block. The full check runs on the simplified mesh; only when that
// fails is `result` itself checked, to tell a simplification that broke the block (redone with
// frozen places) from a result that is broken: false then, with the reason.
bool simplifyIntoBlock(const SurfaceMesh& result, const Kernel::Iso_cuboid_3& cube,
                       const SimplifyTolerance& tolerance, const Origin& origin, StageTimes* times,
                       SurfaceMesh* block, std::string* reason) {
  const Defect first = simplifyAndCheck(result, cube, tolerance, {}, origin, times, block);
  if (first.reason.empty()) return true;
  StageClock clock;  // simplifyAndCheck booked its own time
  *reason = findDefect(result, Checks::kAll, origin.unchanged).reason;
  times->validate_ms += clock.lapMs();
  if (!reason->empty()) return false;
  *block = simplifyValidBlock(result, cube, tolerance, origin, times, &first);
  return true;
}

// The scan simplified as the blocks are (within `tolerance`; it lies on no block wall), if that
// leaves it valid, else the scan as it is. Its pieces are cut from the simplified scan: simplifying
// only each piece simplified the scan over again in every block it reaches. (On the shipped frames,
// a 1,358-face scan came out at 616 faces.)
SurfaceMesh simplifiedScan(const SurfaceMesh& scan, const SimplifyTolerance& tolerance,
                           StageTimes* times) {
  if (tolerance.off()) return scan;
  const CGAL::Bbox_3 box = PMP::bbox(scan);
  const double margin = 1.0;  // metres: no vertex on the planes of this cube
  const Kernel::Iso_cuboid_3 around(box.xmin() - margin, box.ymin() - margin, box.zmin() - margin,
                                    box.xmax() + margin, box.ymax() + margin, box.zmax() + margin);
  SurfaceMesh simplified;
  const Defect defect = simplifyAndCheck(scan, around, tolerance, {}, Origin(), times, &simplified);
  if (!defect.reason.empty()) {
    ++times->simplifications_dropped;
    return scan;
  }
  return simplified;
}

// The points of both meshes, sorted (see Origin::settled).
std::vector<Kernel::Point_3> pointsOf(const SurfaceMesh& a, const SurfaceMesh& b) {
  std::vector<Kernel::Point_3> points;
  points.reserve(a.number_of_vertices() + b.number_of_vertices());
  for (const SurfaceMesh* mesh : {&a, &b}) {
    for (auto v : mesh->vertices()) points.push_back(mesh->point(v));
  }
  std::sort(points.begin(), points.end());
  return points;
}

// With times->measure: the obstacle surface of `before`, about one sample per square centimetre
// (a low-discrepancy sequence on each face, at least one sample per face, each standing for an
// equal share of its face), against `after` (see IntegrationReport::simplification_*).
void measureSimplification(const SurfaceMesh& before, const SurfaceMesh& after, double tolerance_m,
                           StageTimes* times) {
  if (!times->measure) return;
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  const Tree tree(faces(after).first, faces(after).second, after);
  const auto types = before.property_map<SurfaceMesh::Face_index, uint8_t>(kFaceTypePropertyName);
  if (!types.second || tree.empty()) return;
  constexpr double kSamplesPerM2 = 1e4;
  // The R2 sequence (Roberts 2018): k * (1 / g, 1 / g^2) modulo 1, g^3 = g + 1.
  constexpr double kG = 1.32471795724474602596, kStepU = 1.0 / kG, kStepV = 1.0 / (kG * kG);
  for (auto f : before.faces()) {
    if (static_cast<FaceType>(types.first[f]) != FaceType::kObstacle) continue;
    const auto h = before.halfedge(f);
    const Kernel::Point_3& a = before.point(before.source(h));
    const Kernel::Vector_3 u = before.point(before.target(h)) - a,
                           v = before.point(before.target(before.next(h))) - a;
    const double area = std::sqrt(CGAL::cross_product(u, v).squared_length()) / 2.0;
    const int count = std::max(1, static_cast<int>(std::ceil(area * kSamplesPerM2)));
    for (int k = 0; k < count; ++k) {
      double s = std::fmod(0.5 + k * kStepU, 1.0), t = std::fmod(0.5 + k * kStepV, 1.0);
      if (s + t > 1.0) {  // folded into the triangle
        s = 1.0 - s;
        t = 1.0 - t;
      }
      const double distance = std::sqrt(tree.squared_distance(a + s * u + t * v));
      times->measured_m2 += area / count;
      if (distance > tolerance_m) times->beyond_m2 += area / count;
      times->max_m = std::max(times->max_m, distance);
    }
  }
}

// Books the size of an operation's result before re-simplification (see StageTimes).
void countCut(const SurfaceMesh& result, const std::vector<Kernel::Point_3>& settled,
              StageTimes* times) {
  for (auto v : result.vertices()) {
    if (!std::binary_search(settled.begin(), settled.end(), result.point(v)))
      ++times->intersection_vertices;
  }
  times->unsimplified_faces += static_cast<int>(result.number_of_faces());
}

// a op b with face types, simplified within `tolerance` (0: not simplified), as a valid block.
// Double precision first; if its rounded intersection points leave the result invalid, the
// operation is redone with exact constructions, rounded, repaired where rounding broke it, checked
// and then simplified. Throws Rejected with the reason when neither works.
SurfaceMesh booleanWithTypes(const SurfaceMesh& a_in, const SurfaceMesh& b_in, BooleanOperation op,
                             const BlockKey& key, const BlockGrid& grid,
                             const SimplifyTolerance& tolerance, StageTimes* times) {
  const char* operation = op == BooleanOperation::kUnion ? "union" : "block clip";
  const auto cube = grid.cubeOf(key);
  StageClock clock;
  std::string reason;
  // The operands were simplified before: only the result's new parts are (see simplifyBlockMesh).
  const std::vector<Kernel::Point_3> settled = pointsOf(a_in, b_in);
  // A block unioned with its piece (a valid block) keeps most of its faces.
  const Origin origin{&settled, op == BooleanOperation::kUnion ? &a_in : nullptr};
  try {
    // In place, into the copy of a: its faces that stay are kept, not copied (7% less time).
    SurfaceMesh a = a_in, b = b_in, out;
    markMayCoincide(rankOf(op), &a, &b);
    const bool ok = corefine(op, a, b, a);
    if (ok) {
      a.collect_garbage();
      resolveCoincidentTypes(a_in, b_in, rankOf(op), &a, /*only_marked=*/true);
      out = canonicalMesh(a);
    }
    times->boolean_ms += clock.lapMs();
    if (ok) {
      snapWalls(key, grid, &out);
      reason = findDefect(out, Checks::kTopology).reason;
      times->validate_ms += clock.lapMs();
      if (reason.empty()) {
        // A broken result is one that rounding broke: redone exactly below.
        SurfaceMesh block;
        if (simplifyIntoBlock(out, cube, tolerance, origin, times, &block, &reason)) {
          countCut(out, settled, times);  // the result kept, not one redone exactly
          measureSimplification(out, block, tolerance.obstacle_m, times);
          return block;
        }
        clock.lapMs();  // simplifyIntoBlock booked its own time
      }
    } else {
      reason = "the corefinement could not build a manifold result";
    }
  } catch (const std::exception& error) {
    reason = std::string("the corefinement failed: ") + error.what();
    times->boolean_ms += clock.lapMs();
  }
  try {
    ExactMesh a = convertMesh<SurfaceMesh, ExactMesh>(a_in),
              b = convertMesh<SurfaceMesh, ExactMesh>(b_in), out;
    const bool ok = corefine(op, a, b, out);
    times->boolean_ms += clock.lapMs();
    if (!ok) throw Rejected(reason + "; with exact constructions too");
    ++times->exact_operations;
    // Rounded; the faces rounding flattens (intersection points nanometres apart) are collapsed
    // away, the block checked, then simplified like any other. (Simplifying the exact mesh first
    // would remove more of what rounding breaks, but CGAL 5.5's edge collapse crashed on some exact
    // corefinement results.)
    out.collect_garbage();
    SurfaceMesh rounded = convertMesh<ExactMesh, SurfaceMesh>(out);
    snapWalls(key, grid, &rounded);
    Defect defect = findDefect(rounded);
    if (!defect.reason.empty()) {
      std::vector<ExactKernel::Point_3> exact;
      exact.reserve(out.number_of_vertices());
      for (auto v : out.vertices()) exact.push_back(out.point(v));
      if (pushApartRoundedCrossings(exact, &rounded)) ++times->rounding_repairs;
      defect = findDefect(rounded);
    }
    if (defect.degenerate_faces) {
      PMP::remove_degenerate_faces(rounded);
      rounded.collect_garbage();
      snapWalls(key, grid, &rounded);
      defect = findDefect(rounded);
    }
    if (defect.inside_out) defect = findDefectReorienting(&rounded);
    times->validate_ms += clock.lapMs();
    if (!defect.reason.empty())
      throw Rejected(reason + "; rounding the exact result: " + defect.reason);
    rounded = canonicalMesh(rounded);
    countCut(rounded, settled, times);
    resolveCoincidentTypes(a_in, b_in, rankOf(op), &rounded);
    SurfaceMesh block = simplifyValidBlock(rounded, cube, tolerance, origin, times);
    measureSimplification(rounded, block, tolerance.obstacle_m, times);
    return block;
  } catch (const Rejected& rejection) {
    throw Rejected(std::string(operation) + " in block " + key.text() + ": " + rejection.what());
  } catch (const std::exception& error) {
    throw Rejected(std::string(operation) + ": " + reason +
                   "; exact retry failed: " + error.what());
  }
}

// The scan's share of the block (scan and cube intersected), simplified within `tolerance` and
// checked like the result of every operation. Cut by clipToBox; where that leaves a case to the
// corefinement, or its piece is not a valid block, by booleanWithTypes. Throws Rejected as that.
SurfaceMesh clipToBlock(const SurfaceMesh& scan, const Polyhedron& scan_faces, const BlockKey& key,
                        const BlockGrid& grid, const SimplifyTolerance& tolerance,
                        StageTimes* times) {
  const auto cube = grid.cubeOf(key);
  const SurfaceMesh cube_mesh = cubeMesh(key, grid);
  StageClock clock;
  Polyhedron cut;
  const Eigen::AlignedBox3d box(Eigen::Vector3d(cube.xmin(), cube.ymin(), cube.zmin()),
                                Eigen::Vector3d(cube.xmax(), cube.ymax(), cube.zmax()));
  if (clipToBox(scan_faces, box, FaceType::kBlockBoundary, &cut)) {
    SurfaceMesh piece;
    bool built = true;
    try {
      if (!cut.faces.empty()) piece = canonicalMesh(cut);
    } catch (const Rejected&) {
      built = false;  // not a manifold mesh: the cut points' rounding pinched it
    }
    times->boolean_ms += clock.lapMs();
    if (built && piece.is_empty()) return piece;
    if (built && findDefect(piece, Checks::kTopology).reason.empty()) {
      times->validate_ms += clock.lapMs();
      // As after the corefinement: the cube's corners and the scan's vertices are settled.
      const std::vector<Kernel::Point_3> settled = pointsOf(scan, cube_mesh);
      SurfaceMesh block;
      std::string reason;
      if (simplifyIntoBlock(piece, cube, tolerance, Origin{&settled, nullptr}, times, &block,
                            &reason))
        return block;
      clock.lapMs();  // simplifyIntoBlock booked its own time
    }
    times->validate_ms += clock.lapMs();
  }
  ++times->clip_fallbacks;
  return booleanWithTypes(scan, cube_mesh, BooleanOperation::kIntersection, key, grid, tolerance,
                          times);
}

// `block` (valid) with its clusters of vertices under kWeldEdgeM apart welded (vertex_welding.h)
// where the welded block stays valid (checked where it changed): all at once, else one cluster
// after another, each kept if the block stays valid with it.
SurfaceMesh weldedBlock(SurfaceMesh block, const BlockKey& key, const BlockGrid& grid,
                        IntegrationReport* report) {
  const bool short_edge = std::any_of(block.edges().begin(), block.edges().end(), [&](Edge e) {
    return CGAL::squared_distance(block.point(block.vertex(e, 0)),
                                  block.point(block.vertex(e, 1))) < kWeldEdgeM * kWeldEdgeM;
  });
  if (!short_edge) return block;
  const Polyhedron faces = toPolyhedron(block);
  const auto cube = grid.cubeOf(key);
  const Eigen::AlignedBox3d walls(Eigen::Vector3d(cube.xmin(), cube.ymin(), cube.zmin()),
                                  Eigen::Vector3d(cube.xmax(), cube.ymax(), cube.zmax()));
  int unweldable = 0;
  const std::vector<WeldCluster> clusters = findWeldClusters(walls, kWeldEdgeM, faces, &unweldable);
  report->welds_refused += unweldable;
  // The block with `chosen` welded, if valid.
  auto tryWeld = [&](const std::vector<WeldCluster>& chosen, SurfaceMesh* welded) {
    Polyhedron candidate = faces;
    weldClusters(chosen, &candidate);
    try {
      *welded = canonicalMesh(candidate);
    } catch (const Rejected&) {
      return false;  // the welded faces do not form a manifold mesh
    }
    return findDefect(*welded, Checks::kAll, &block).reason.empty();
  };
  if (clusters.empty()) return block;
  SurfaceMesh welded;
  if (tryWeld(clusters, &welded)) {
    report->welded_clusters += static_cast<int>(clusters.size());
    return welded;
  }
  std::vector<WeldCluster> accepted;
  SurfaceMesh best = block;
  for (const WeldCluster& cluster : clusters) {
    accepted.push_back(cluster);
    if (tryWeld(accepted, &welded)) {
      best = std::move(welded);
    } else {
      accepted.pop_back();
    }
  }
  report->welded_clusters += static_cast<int>(accepted.size());
  report->welds_refused += static_cast<int>(clusters.size() - accepted.size());
  return best;
}

// Per vertex of `scan`: 1 if it is a corner of a face of `type`.
std::vector<uint8_t> verticesOnType(const Polyhedron& scan, FaceType type) {
  std::vector<uint8_t> on(scan.vertices.size(), 0);
  for (int f = 0; f < scan.faceCount(); ++f) {
    if (scan.face_types[f] != type) continue;
    for (int corner : scan.faces[f]) on[corner] = 1;
  }
  return on;
}

// The scan shrunk towards its sensor: every vertex by `erosion` metres, and the vertices of the far
// frontier (those on frontier-far faces and on no obstacle face) by `far_erosion` more; never past
// the sensor.
Polyhedron erode(const Polyhedron& scan, const Eigen::Vector3d& sensor, double erosion,
                 double far_erosion) {
  if (erosion <= 0.0 && far_erosion <= 0.0) return scan;
  const std::vector<uint8_t> far = verticesOnType(scan, FaceType::kFrontierFar),
                             observed = verticesOnType(scan, FaceType::kObstacle);
  Polyhedron eroded = scan;
  for (size_t i = 0; i < eroded.vertices.size(); ++i) {
    Eigen::Vector3d& v = eroded.vertices[i];
    const double shrink = erosion + (far[i] && !observed[i] ? far_erosion : 0.0);
    const Eigen::Vector3d ray = v - sensor;
    const double length = ray.norm();
    if (shrink > 0.0 && length > 2.0 * shrink) v -= ray * (shrink / length);
  }
  return eroded;
}

}  // namespace

std::string blockDefect(const SurfaceMesh& block) { return findDefect(block).reason; }

void WorldMapConfig::validate() const {
  requireInRange("block_size", block_size, closedRange(0.5, 1000.0), "m");
  requireInRange("block_grid_shift", block_grid_shift, Range{0.0, 1.0, false, true}, "blocks");
  requireInRange("simplify_tolerance", simplify_tolerance, closedRange(0.0, 1.0), "m");
  requireInRange("frontier_simplify_tolerance", frontier_simplify_tolerance, closedRange(0.0, 1.0),
                 "m");
  requireInRange("boundary_simplify_tolerance", boundary_simplify_tolerance, closedRange(0.0, 1.0),
                 "m");
  requireInRange("collapse_deviation_factor", collapse_deviation_factor, closedRange(0.0, 100.0));
  requireInRange("scan_erosion", scan_erosion, closedRange(0.0, 1.0), "m");
  requireInRange("far_frontier_erosion", far_frontier_erosion, closedRange(0.0, 10.0), "m");
  requireInRange("change_tolerance", change_tolerance, closedRange(0.0, 1.0), "m");
  requireInRange("settle_depth", settle_depth, closedRange(0.0, 1.0), "m");
  requireInRange("min_change_area", min_change_area, closedRange(0.0, 100.0), "m^2");
  requireInRange("min_region_area", min_region_area, closedRange(0.0, 100.0), "m^2");
  requireInRange("keyframe_distance", keyframe_distance, closedRange(0.0, 100.0), "m");
  requireInRange("keyframe_angle", keyframe_angle, closedRange(0.0, 180.0), "deg");
  requireInRange("keyframe_news_fraction", keyframe_news_fraction, closedRange(0.0, 1.0));
  requireInRange("union_retries", union_retries, closedRange(0, 10));
  requireInRange("max_coordinate", max_coordinate, aboveRange(0.0, 1e7), "m");
  requireInRange("integration_timeout", integration_timeout, closedRange(0.0, 3600.0), "s");
}

WorldMap::WorldMap(const WorldMapConfig& config) : config_(config) { config_.validate(); }

void WorldMap::setConfig(const WorldMapConfig& config) {
  config.validate();
  if ((config.block_size != config_.block_size ||
       config.block_grid_shift != config_.block_grid_shift) &&
      !blocks_.empty()) {
    throw std::invalid_argument(
        "block_size and block_grid_shift cannot change while the map has blocks");
  }
  config_ = config;
}

namespace {

using ScanPrimitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using ScanTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, ScanPrimitive>>;

// A point on the scan's surface, the area it stands for, whether it is observed surface (on an
// obstacle face) rather than frontier, and the scan vertex it lies at (-1: none).
struct SurfaceSample {
  Kernel::Point_3 point;
  double area_m2;
  bool observed;
  int32_t vertex;
};

// Points on the scan's surface, binned by block: on each face its corners and the centres of cells
// at most `spacing` wide in strips parallel to its longest edge (as many strips as its height
// needs: a side face, metres long and centimetres wide, takes a few dozen points, not the ~800 of a
// lattice as fine along every edge). Each stands for an equal share of its face's area.
std::map<BlockKey, std::vector<SurfaceSample>> surfaceSamples(const SurfaceMesh& scan,
                                                              const BlockGrid& grid,
                                                              double spacing) {
  std::map<BlockKey, std::vector<SurfaceSample>> bins;
  std::vector<SurfaceSample> face_samples;
  for (Face f : scan.faces()) {
    const bool observed = faceTypeOf(scan, f) == FaceType::kObstacle;
    // Corners from the longest edge (p, q) round to r.
    std::array<Vertex, 3> corner;
    int filled = 0;
    for (Vertex v : CGAL::vertices_around_face(scan.halfedge(f), scan)) corner[filled++] = v;
    double longest = -1.0;
    int longest_from = 0;
    for (int i = 0; i < 3; ++i) {
      const double squared =
          CGAL::squared_distance(scan.point(corner[i]), scan.point(corner[(i + 1) % 3]));
      if (squared > longest) {
        longest = squared;
        longest_from = i;
      }
    }
    std::rotate(corner.begin(), corner.begin() + longest_from, corner.end());
    const Kernel::Point_3 &p = scan.point(corner[0]), &q = scan.point(corner[1]),
                          &r = scan.point(corner[2]);
    const double area = std::sqrt(CGAL::squared_area(p, q, r));
    const double length = std::sqrt(longest), height = length > 0.0 ? 2.0 * area / length : 0.0;
    face_samples.clear();
    auto add = [&](const Kernel::Point_3& point, int32_t vertex) {
      face_samples.push_back(SurfaceSample{point, 0.0, observed, vertex});
    };
    for (Vertex v : corner) add(scan.point(v), static_cast<int32_t>(v.idx()));
    // The centres of cells about `spacing` wide along strips parallel to (p, q).
    const int strips = std::max(1, static_cast<int>(std::ceil(height / spacing)));
    for (int strip = 0; strip < strips; ++strip) {
      const double t = (strip + 0.5) / strips;
      const Kernel::Point_3 from = p + t * (r - p), to = q + t * (r - q);
      const int cells = std::max(1, static_cast<int>(std::ceil((1.0 - t) * length / spacing)));
      for (int cell = 0; cell < cells; ++cell) add(from + ((cell + 0.5) / cells) * (to - from), -1);
    }
    for (SurfaceSample& sample : face_samples) {
      sample.area_m2 = area / static_cast<double>(face_samples.size());
      bins[grid.keyOf(sample.point.x(), sample.point.y(), sample.point.z())].push_back(sample);
    }
  }
  return bins;
}

bool isFullCube(const SurfaceMesh& mesh) {
  if (mesh.number_of_faces() != 12) return false;
  for (Face f : mesh.faces()) {
    if (faceTypeOf(mesh, f) != FaceType::kBlockBoundary) return false;
  }
  return true;
}

}  // namespace

struct WorldMap::BlockIndex {
  explicit BlockIndex(const SurfaceMesh& block)
      : mesh(&block), tree(faces(block).first, faces(block).second, block), inside(tree) {
    tree.accelerate_distance_queries();
  }
  const SurfaceMesh* mesh;
  ScanTree tree;
  CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, ScanTree> inside;

  // How far p lies outside the block's free space (0 inside).
  double outsideDistance(const Kernel::Point_3& p) const {
    return inside(p) == CGAL::ON_UNBOUNDED_SIDE ? std::sqrt(tree.squared_distance(p)) : 0.0;
  }
  // Whether the scan's surface at `sample` tells the block something new: it lies outside the
  // block's free space, by more than `tolerance` or, if it is observed surface, within `tolerance`
  // of a frontier of the block (the scan sees a surface where the block only knows its free space
  // ends). A sample inside the free space is no news: the union leaves the block as it is there.
  // (Counting observed samples near a frontier inside it too, five views unioned ten rounds over
  // grew the map from 2,626 to 3,564 faces without adding to it: every view was news every time.)
  bool isNews(const SurfaceSample& sample, double tolerance) const {
    if (inside(sample.point) != CGAL::ON_UNBOUNDED_SIDE) return false;
    const auto nearest = tree.closest_point_and_primitive(sample.point);
    const bool near = CGAL::squared_distance(sample.point, nearest.first) <= tolerance * tolerance;
    return !near || (sample.observed && isFrontier(faceTypeOf(*mesh, nearest.second)));
  }
};

const WorldMap::BlockIndex& WorldMap::indexOf(const BlockKey& key) const {
  auto& index = indices_[key];
  if (!index) index = std::make_shared<BlockIndex>(blocks_.at(key));
  return *index;
}

Polyhedron WorldMap::settleIntoMap(const Polyhedron& scan_world,
                                   const Eigen::Vector3d& sensor_world) const {
  const double reach = config_.change_tolerance, depth = config_.settle_depth;
  if (blocks_.empty() || !(depth > 0.0) || !(reach > 0.0)) return scan_world;
  const std::vector<uint8_t> observed = verticesOnType(scan_world, FaceType::kObstacle);
  const BlockGrid grid = this->grid();
  auto keyOf = [&grid](const Eigen::Vector3d& p) { return grid.keyOf(p.x(), p.y(), p.z()); };
  using Hit = ScanTree::Intersection_and_primitive_id<Kernel::Segment_3>::Type;
  std::vector<Hit> hits;
  Polyhedron settled = scan_world;
  for (size_t i = 0; i < settled.vertices.size(); ++i) {
    checkDeadline();
    Eigen::Vector3d& v = settled.vertices[i];
    Eigen::Vector3d ray = v - sensor_world;
    const double range = ray.norm();
    if (!(range > 2.0 * (reach + depth))) continue;  // the sensor's own vertex, or too near it
    ray /= range;
    // Where along the ray, from `reach` before the vertex to `depth` beyond it, the ray leaves the
    // map's free space (through a face the vertex may settle onto) nearest to the vertex.
    const Eigen::Vector3d from = sensor_world + ray * (range - reach),
                          to = sensor_world + ray * (range + depth);
    const Kernel::Segment_3 segment(Kernel::Point_3(from.x(), from.y(), from.z()),
                                    Kernel::Point_3(to.x(), to.y(), to.z()));
    const BlockKey keys[2] = {keyOf(from), keyOf(to)};
    double exit_range = INFINITY;
    for (int k = 0; k < (keys[1] == keys[0] ? 1 : 2); ++k) {
      const auto block = blocks_.find(keys[k]);
      if (block == blocks_.end() || isFullCube(block->second)) continue;
      const SurfaceMesh& mesh = block->second;
      hits.clear();
      indexOf(keys[k]).tree.all_intersections(segment, std::back_inserter(hits));
      for (const Hit& hit : hits) {
        const Kernel::Point_3* p = boost::get<Kernel::Point_3>(&hit.first);
        const FaceType type = faceTypeOf(mesh, hit.second);
        if (p == nullptr || type == FaceType::kBlockBoundary) continue;  // walls are no exit
        if (observed[i] && type != FaceType::kObstacle) continue;
        const auto h = mesh.halfedge(hit.second);
        const Kernel::Vector_3 normal =
            CGAL::cross_product(mesh.point(mesh.target(h)) - mesh.point(mesh.source(h)),
                                mesh.point(mesh.target(mesh.next(h))) - mesh.point(mesh.source(h)));
        if (!(normal * Kernel::Vector_3(ray.x(), ray.y(), ray.z()) > 0.0)) continue;  // an entry
        const double at = (Eigen::Vector3d(p->x(), p->y(), p->z()) - sensor_world).dot(ray);
        if (std::abs(at - range) < std::abs(exit_range - range)) exit_range = at;
      }
    }
    if (std::isfinite(exit_range)) v = sensor_world + ray * std::min(range, exit_range - depth);
  }
  return settled;
}

IntegrationReport WorldMap::integrate(const Polyhedron& scan_world,
                                      const Eigen::Isometry3d& T_world_sensor, ViewRule rule) {
  IntegrationReport report;
  StageClock clock, wall;
  const Eigen::Vector3d sensor_world = T_world_sensor.translation();
  try {
    requirePoseWithin("the sensor pose", T_world_sensor, config_.max_coordinate);
  } catch (const std::invalid_argument& error) {
    report.status = error.what();
    return report;
  }
  const ScopedDeadline deadline(config_.integration_timeout, "integration_timeout");
  std::string known_view;
  if (rule == ViewRule::kPose && !isNewView(T_world_sensor, &known_view)) {
    report.ok = true;
    report.status = "ok: " + known_view;
    return report;
  }
  std::vector<std::pair<BlockKey, SurfaceMesh>> changed;
  const BlockGrid grid = this->grid();
  const SimplifyTolerance tolerance{config_.simplify_tolerance, config_.frontier_simplify_tolerance,
                                    config_.boundary_simplify_tolerance, config_.min_region_area,
                                    config_.collapse_deviation_factor};
  try {
    for (const auto& v : scan_world.vertices) {
      if (!v.allFinite()) throw Rejected("the scan has a non-finite vertex");
      if (v.cwiseAbs().maxCoeff() > config_.max_coordinate) {
        char text[160];
        std::snprintf(text, sizeof(text),
                      "the scan has a vertex at (%g, %g, %g) m; allowed: within max_coordinate "
                      "%g m of the origin",
                      v.x(), v.y(), v.z(), config_.max_coordinate);
        throw Rejected(text);
      }
    }
    // The scan shrunk and settled into the map (where it agrees with it), as it is unioned.
    const Polyhedron settled = settleIntoMap(
        erode(scan_world, sensor_world, config_.scan_erosion, config_.far_frontier_erosion),
        sensor_world);
    report.settle_ms = clock.lapMs();
    // The scan, perturbed for retry k: shrunk by a little more, and shifted by half that much.
    // (Shrinking alone slides vertices along their rays, which leaves the side faces in their
    // planes through the sensor; the shift moves those too.)
    auto scanMesh = [&](int attempt, StageTimes* times) {
      const double extra[6] = {0.0, 0.001, 0.003, 0.009, 0.027, 0.081};
      const double shrink = extra[std::min(attempt, 5)];
      const Eigen::Vector3d shift = 0.5 * shrink * Eigen::Vector3d(0.48, 0.64, 0.6).normalized();
      SurfaceMesh mesh;
      try {
        Polyhedron perturbed = erode(settled, sensor_world, shrink, 0.0);
        for (Eigen::Vector3d& v : perturbed.vertices) v += shift;
        mesh = toSurfaceMesh(perturbed);
      } catch (const std::exception& error) {
        throw Rejected(std::string("the scan is not a polyhedron: ") + error.what());
      }
      if (mesh.is_empty()) throw Rejected("the scan is empty");
      if (!CGAL::is_closed(mesh)) throw Rejected("the scan is not closed");
      if (!(PMP::volume(mesh) > 0.0)) throw Rejected("the scan is not outward-oriented");
      return simplifiedScan(mesh, tolerance, times);
    };
    StageTimes scan_times;
    const SurfaceMesh scan = scanMesh(0, &scan_times);
    // Its simplification counts as clipping; building and checking it, as validation.
    report.clip_ms += scan_times.simplify_ms;
    report.validate_ms += clock.lapMs() - scan_times.simplify_ms;
    report.simplifications_dropped += scan_times.simplifications_dropped;
    const Polyhedron scan_faces = toPolyhedron(scan);  // what clipToBox cuts
    const ScanTree scan_tree(faces(scan).first, faces(scan).second, scan);
    const CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, ScanTree> inside_scan(
        scan_tree);
    const auto samples = surfaceSamples(
        scan, grid, std::min(grid.size_m / 4.0, std::max(0.05, 2.0 * config_.change_tolerance)));
    report.validate_ms += clock.lapMs();

    std::vector<int8_t> vertex_news;  // see the news test below
    const CGAL::Bbox_3 box = PMP::bbox(scan);
    const double spanned =
        static_cast<double>(grid.index(box.xmax()) - grid.index(box.xmin()) + 1) *
        (grid.index(box.ymax()) - grid.index(box.ymin()) + 1) *
        (grid.index(box.zmax()) - grid.index(box.zmin()) + 1);
    if (spanned > kMaxBlocksPerScan) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "the scan spans %.0f blocks of %g m; at most %d (a larger block_size?)",
                    spanned, grid.size_m, kMaxBlocksPerScan);
      throw Rejected(text);
    }
    for (int32_t x = grid.index(box.xmin()); x <= grid.index(box.xmax()); ++x) {
      for (int32_t y = grid.index(box.ymin()); y <= grid.index(box.ymax()); ++y) {
        for (int32_t z = grid.index(box.zmin()); z <= grid.index(box.zmax()); ++z) {
          checkDeadline();
          const BlockKey key{x, y, z};
          const auto cube = grid.cubeOf(key);
          const auto existing = blocks_.find(key);
          const auto in_block = samples.find(key);
          const bool crossed = in_block != samples.end() || scan_tree.do_intersect(cube.bbox());
          if (!crossed &&
              inside_scan(CGAL::midpoint(cube.min(), cube.max())) != CGAL::ON_BOUNDED_SIDE) {
            continue;  // the scan does not reach this block
          }
          ++report.blocks_touched;
          if (existing != blocks_.end()) {
            // Does the scan extend this block's free space by more than the tolerance anywhere, or
            // see a surface where the block has a frontier?
            if (isFullCube(existing->second)) continue;
            const BlockIndex& index = indexOf(key);
            bool extends = false;
            if (in_block != samples.end()) {
              // A scan vertex is sampled at every face around it (~6): tested once per kind of
              // face (observed or not), by vertex. -1: not yet.
              vertex_news.assign(2 * scan.num_vertices(), -1);  // removed ones included
              double new_area = 0.0;
              for (const auto& sample : in_block->second) {
                checkDeadline();
                bool news;
                if (sample.vertex >= 0) {
                  int8_t& known = vertex_news[2 * sample.vertex + (sample.observed ? 1 : 0)];
                  if (known < 0) known = index.isNews(sample, config_.change_tolerance) ? 1 : 0;
                  news = known == 1;
                } else {
                  news = index.isNews(sample, config_.change_tolerance);
                }
                if (news) new_area += sample.area_m2;
                if (new_area >= config_.min_change_area) {
                  extends = true;
                  break;
                }
              }
            }
            for (int corner = 0; corner < 8 && !extends; ++corner) {
              const Kernel::Point_3 p(corner & 1 ? cube.xmax() : cube.xmin(),
                                      corner & 2 ? cube.ymax() : cube.ymin(),
                                      corner & 4 ? cube.zmax() : cube.zmin());
              extends = inside_scan(p) == CGAL::ON_BOUNDED_SIDE &&
                        index.outsideDistance(p) > config_.change_tolerance;
            }
            report.validate_ms += clock.lapMs();
            if (!extends && config_.change_tolerance > 0.0) continue;
          }
          // Union the scan's share of the block, retrying with a perturbed scan if it fails.
          SurfaceMesh merged;
          for (int attempt = 0;; ++attempt) {
            try {
              SurfaceMesh piece;
              StageTimes clip, merge;
              merge.measure = config_.measure_simplification;
              if (!crossed) {
                piece = cubeMesh(key, grid);
              } else {
                if (attempt == 0) {
                  piece = clipToBlock(scan, scan_faces, key, grid, tolerance, &clip);
                } else {
                  const SurfaceMesh perturbed = scanMesh(attempt, &clip);
                  piece =
                      clipToBlock(perturbed, toPolyhedron(perturbed), key, grid, tolerance, &clip);
                }
              }
              report.clip_ms += clip.boolean_ms + clip.simplify_ms;
              report.validate_ms += clip.validate_ms;
              if (piece.is_empty()) break;
              if (existing == blocks_.end()) {
                merged = std::move(piece);
              } else {
                merged = booleanWithTypes(existing->second, piece, BooleanOperation::kUnion, key,
                                          grid, tolerance, &merge);
              }
              report.simplifications_dropped +=
                  clip.simplifications_dropped + merge.simplifications_dropped;
              report.frozen_regions += clip.frozen_regions + merge.frozen_regions;
              report.exact_operations += clip.exact_operations + merge.exact_operations;
              report.rounding_repairs += clip.rounding_repairs + merge.rounding_repairs;
              report.clip_fallbacks += clip.clip_fallbacks;
              report.intersection_vertices += merge.intersection_vertices;
              report.unsimplified_faces += merge.unsimplified_faces;
              report.simplification_measured_m2 += merge.measured_m2;
              report.simplification_beyond_m2 += merge.beyond_m2;
              report.simplification_max_m = std::max(report.simplification_max_m, merge.max_m);
              report.union_ms += merge.boolean_ms;
              report.simplify_ms += merge.simplify_ms;
              report.validate_ms += merge.validate_ms;
              break;
            } catch (const Rejected&) {
              if (attempt >= config_.union_retries) throw;
              ++report.retries;
            }
          }
          clock.lapMs();
          if (merged.is_empty()) continue;
          merged = weldedBlock(std::move(merged), key, grid, &report);
          report.validate_ms += clock.lapMs();
          changed.emplace_back(key, std::move(merged));
        }
      }
    }
  } catch (const Rejected& rejection) {
    report.status = rejection.what();
    return report;
  } catch (const DeadlineExceeded& timeout) {
    report.status = timeout.what();
    report.timed_out = true;
    return report;
  } catch (const std::bad_alloc&) {
    report.status = "out of memory while integrating the scan";
    return report;
  } catch (const std::exception& error) {
    report.status = std::string("unexpected failure: ") + error.what();
    return report;
  }
  for (const auto& entry : changed) storeBlock(entry.first, entry.second);
  report.blocks_changed = static_cast<int>(changed.size());
  keyframes_.push_back(T_world_sensor);
  report.keyframe = true;
  report.ok = true;
  report.status = "ok";
  report.other_ms = std::max(0.0, wall.lapMs() - report.total_ms());
  return report;
}

void WorldMap::storeBlock(const BlockKey& key, const SurfaceMesh& block) {
  blocks_[key] = toSurfaceMesh(toPolyhedron(block));
  indices_.erase(key);
  revisions_[key] = ++revision_;
}

int WorldMap::weldBlocks() {
  IntegrationReport report;  // only its weld counts
  for (auto& entry : blocks_) {
    const int before = report.welded_clusters;
    const SurfaceMesh welded = weldedBlock(entry.second, entry.first, grid(), &report);
    if (report.welded_clusters != before) storeBlock(entry.first, welded);
  }
  return report.welded_clusters;
}

bool WorldMap::isNewView(const Eigen::Isometry3d& T_world_sensor, std::string* why) const {
  return !nearKeyframe(T_world_sensor, 1.0, why);
}

bool WorldMap::standsAtKeyframe(const Eigen::Isometry3d& T_world_sensor) const {
  return nearKeyframe(T_world_sensor, kStandingStillShare, nullptr);
}

bool WorldMap::nearKeyframe(const Eigen::Isometry3d& T_world_sensor, double share,
                            std::string* why) const {
  const Eigen::Vector3d sensor_world = T_world_sensor.translation();
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    const double distance = (keyframes_[k].translation() - sensor_world).norm();
    const double angle_deg =
        Eigen::AngleAxisd(keyframes_[k].linear().transpose() * T_world_sensor.linear()).angle() *
        180.0 / M_PI;
    if (distance < share * config_.keyframe_distance &&
        angle_deg < share * config_.keyframe_angle) {
      if (why) {
        char text[128];
        std::snprintf(text, sizeof(text), "no new view (%.0f mm and %.1f deg from keyframe %zu)",
                      1000 * distance, angle_deg, k);
        *why = text;
      }
      return true;
    }
  }
  return false;
}

double WorldMap::shareOutsideFreeSpace(const std::vector<Eigen::Vector3d>& points_world) const {
  if (points_world.empty()) return 0.0;
  const ScopedDeadline deadline(config_.integration_timeout, "integration_timeout");
  const BlockGrid grid = this->grid();
  size_t outside = 0;
  for (const Eigen::Vector3d& p : points_world) {
    checkDeadline();
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > config_.max_coordinate) {
      ++outside;  // nowhere in the map
      continue;
    }
    const BlockKey key = grid.keyOf(p.x(), p.y(), p.z());
    const auto block = blocks_.find(key);
    if (block == blocks_.end()) {
      ++outside;
    } else if (!isFullCube(block->second) && indexOf(key).outsideDistance(Kernel::Point_3(
                                                 p.x(), p.y(), p.z())) > config_.change_tolerance) {
      ++outside;
    }
  }
  return static_cast<double>(outside) / static_cast<double>(points_world.size());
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
