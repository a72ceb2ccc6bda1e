// The world map's block operations: see block_operations.h.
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

auto rankOf(BooleanOperation op) {
  return op == BooleanOperation::kUnion ? rankInUnion : rankInClip;
}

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

}  // namespace block_operations
}  // namespace polyhedral_exploration
