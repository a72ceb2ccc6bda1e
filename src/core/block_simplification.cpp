#include "polyhedral_exploration/core/block_simplification.h"

#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <CGAL/Polygon_mesh_processing/measure.h>

#include "polyhedral_exploration/core/deadline.h"
#include "polyhedral_exploration/core/triangle_crossing.h"
#include "polyhedral_exploration/core/vertex_quadric.h"

namespace polyhedral_exploration {
namespace {

namespace SMS = CGAL::Surface_mesh_simplification;
namespace PMP = CGAL::Polygon_mesh_processing;
template <class Point>
Eigen::Vector3f toVector(const Point& p) {
  return Eigen::Vector3f(static_cast<float>(CGAL::to_double(p.x())),
                         static_cast<float>(CGAL::to_double(p.y())),
                         static_cast<float>(CGAL::to_double(p.z())));
}

// What the simplification must keep, read off the mesh as it is now.
template <class Mesh>
struct Constraints {
  using Vertex = typename Mesh::Vertex_index;
  using Halfedge = typename Mesh::Halfedge_index;
  const Mesh* mesh;
  typename Mesh::template Property_map<typename Mesh::Face_index, uint8_t> types;
  double planes[6];  // xmin, xmax, ymin, ymax, zmin, zmax

  // Bit k set: the vertex lies exactly on wall plane k of the cube (exact comparison).
  int findWallMask(Vertex v) const {
    const auto& p = mesh->point(v);
    int mask = 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (p[axis] == planes[2 * axis]) mask |= 1 << (2 * axis);
      if (p[axis] == planes[2 * axis + 1]) mask |= 1 << (2 * axis + 1);
    }
    return mask;
  }
  // Region class: obstacle, frontier (its kinds may trade), block wall.
  static int regionOf(uint8_t type) {
    const FaceType t = static_cast<FaceType>(type);
    return t == FaceType::kObstacle ? 0 : (t == FaceType::kBlockBoundary ? 2 : 1);
  }
  bool typeBoundary(Halfedge h) const {
    return regionOf(types[mesh->face(h)]) != regionOf(types[mesh->face(mesh->opposite(h))]);
  }
  int countTypeBoundaryEdges(Vertex v) const {
    int count = 0;
    for (Halfedge h : CGAL::halfedges_around_target(v, *mesh)) count += typeBoundary(h) ? 1 : 0;
    return count;
  }
  SimplifyTolerance tolerance;
  const std::vector<CGAL::Bbox_3>* frozen;

  // What the policies ask of a vertex for every collapse they cost, by vertex index (kept up to
  // date by MergeVertexData: a collapse changes them only at the kept vertex and at the two across
  // the edge).
  struct VertexFacts {
    bool removable = true;            // may collapse away (see markRemovable)
    uint8_t wall_mask = 0;            // findWallMask
    uint8_t type_boundary_edges = 0;  // countTypeBoundaryEdges, capped at 255
    bool obstacle_contact = false;    // findsObstacle
  };
  std::vector<VertexFacts>* facts;

  bool findsObstacle(Vertex v) const {
    for (Halfedge h : CGAL::halfedges_around_target(v, *mesh)) {
      if (!mesh->is_border(h) && static_cast<FaceType>(types[mesh->face(h)]) == FaceType::kObstacle)
        return true;
    }
    return false;
  }
  // Recomputes all but `removable`, which belongs to the vertex's position.
  void updateFacts(Vertex v) const {
    VertexFacts& f = (*facts)[v.idx()];
    f.wall_mask = static_cast<uint8_t>(findWallMask(v));
    f.type_boundary_edges = static_cast<uint8_t>(std::min(255, countTypeBoundaryEdges(v)));
    f.obstacle_contact = findsObstacle(v);
  }
  int wallMask(Vertex v) const { return (*facts)[v.idx()].wall_mask; }
  int typeBoundaryEdges(Vertex v) const { return (*facts)[v.idx()].type_boundary_edges; }
  bool touchesObstacle(Vertex v) const { return (*facts)[v.idx()].obstacle_contact; }
  // The tolerance of a collapse that moves `removed` onto a neighbour. The faces it changes are
  // those around `removed` (moved, or gone with the edge): obstacles only if it touches one.
  double toleranceOfRemoving(Vertex removed) const {
    return touchesObstacle(removed) ? tolerance.obstacle_m : tolerance.frontier_m;
  }

  bool isFrozen(Vertex v) const {
    const auto& p = mesh->point(v);
    const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y()), z = CGAL::to_double(p.z());
    for (const auto& box : *frozen) {
      if (x >= box.xmin() && x <= box.xmax() && y >= box.ymin() && y <= box.ymax() &&
          z >= box.zmin() && z <= box.zmax()) {
        return true;
      }
    }
    return false;
  }

  // May `removed` move onto `kept` along edge h (from kept to removed or back)? Walls: only within
  // its planes. Region boundaries: by at most the tolerance, or along their own curve where it runs
  // straight (within the tolerance, or the boundary tolerance if larger, of the line from `kept` to
  // the curve's next vertex: a corner of the curve stays, or the region it bounds would shrink).
  bool mayCollapse(Vertex removed, Vertex kept, Halfedge h) const {
    if (!(*facts)[removed.idx()].removable) return false;
    if ((wallMask(removed) & ~wallMask(kept)) != 0) return false;
    const int boundary_edges = typeBoundaryEdges(removed);
    if (boundary_edges == 0) return true;
    const double limit = toleranceOfRemoving(removed);
    if (CGAL::to_double(CGAL::squared_distance(mesh->point(removed), mesh->point(kept))) <=
        limit * limit) {
      return true;
    }
    if (boundary_edges != 2 || !typeBoundary(h)) return false;
    Vertex next = kept;
    for (Halfedge g : CGAL::halfedges_around_target(removed, *mesh)) {
      if (typeBoundary(g) && mesh->source(g) != kept) next = mesh->source(g);
    }
    if (next == kept) return false;
    const auto line = typename CGAL::Kernel_traits<typename Mesh::Point>::Kernel::Line_3(
        mesh->point(kept), mesh->point(next));
    const double curve_limit = std::max(limit, tolerance.boundary_m);
    return CGAL::to_double(CGAL::squared_distance(mesh->point(removed), line)) <=
           curve_limit * curve_limit;
  }
};

// Placement: the kept vertex's position (the allowed direction with the lower quadric error).
template <class Mesh, class QuadricMap>
struct HalfedgePlacement {
  const Constraints<Mesh>* constraints;
  const QuadricMap* quadrics;
  template <class Profile>
  boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
    const auto v0 = profile.v0(), v1 = profile.v1();
    const auto h = profile.v0_v1();
    if (constraints->isFrozen(v0) || constraints->isFrozen(v1)) return boost::none;
    const bool onto_v0 = constraints->mayCollapse(v1, v0, h);
    const bool onto_v1 = constraints->mayCollapse(v0, v1, h);
    if (!onto_v0 && !onto_v1) return boost::none;
    const Eigen::Vector3f p0 = toVector(profile.p0()), p1 = toVector(profile.p1());
    const float error_onto_v0 = onto_v0 ? (*quadrics)[v1].error(p0 - p1) : INFINITY;
    const float error_onto_v1 = onto_v1 ? (*quadrics)[v0].error(p1 - p0) : INFINITY;
    return error_onto_v0 <= error_onto_v1 ? profile.p0() : profile.p1();
  }
};

// Cost: RMS distance of the merged vertex to the planes both have absorbed, in units of the
// collapse's tolerance (the simplification stops above 1).
template <class Mesh, class QuadricMap>
struct QuadricCost {
  const Constraints<Mesh>* constraints;
  const QuadricMap* quadrics;
  template <class Profile>
  boost::optional<typename Profile::FT> operator()(
      const Profile& profile, const boost::optional<typename Profile::Point>& placement) const {
    using FT = typename Profile::FT;
    if (!placement) return boost::none;
    const Eigen::Vector3f x = toVector(*placement);
    const VertexQuadric& q0 = (*quadrics)[profile.v0()];
    const VertexQuadric& q1 = (*quadrics)[profile.v1()];
    const float error = q0.error(x - toVector(profile.p0())) + q1.error(x - toVector(profile.p1()));
    const float weight = q0.weight + q1.weight;
    const double rms = weight > 0.0f ? std::sqrt(std::max(0.0f, error) / weight) : 0.0;
    const double tolerance =
        constraints->toleranceOfRemoving(*placement == profile.p0() ? profile.v1() : profile.v0());
    if (!(tolerance > 0.0)) return boost::none;
    return FT(rms / tolerance);
  }
};

struct CostAboveTolerance {
  template <class F, class Profile>
  bool operator()(const F& cost, const Profile&, std::size_t, std::size_t) const {
    return CGAL::to_double(cost) > 1.0;
  }
};

// Does the surface around edge (v0, v1) stay within `limit` of itself when the edge collapses to
// `placed`, both ways (every sample of the faces before within `limit` of the faces after, and the
// other way round)? Sampled where the two differ: the vertex that moves, the midpoints of its edges
// and the face centroids. The quadric bounds an area-weighted mean; this bounds each collapse's
// worst point, which the mean lets a small face beside large ones exceed many times over.
template <class Mesh>
bool collapseStaysNear(const Mesh& mesh, typename Mesh::Vertex_index v0,
                       typename Mesh::Vertex_index v1, const Eigen::Vector3d& placed,
                       double limit) {
  using Triangle = std::array<Eigen::Vector3d, 3>;  // [1]: the vertex that moves (or stays)
  // Reused between calls (the filter runs for every collapse considered).
  thread_local std::vector<Triangle> before, after;
  thread_local std::vector<int> after_of, before_of;  // the same face after / before, -1: none
  thread_local std::vector<char> changes;  // by `before` index: moves or vanishes (else: as is)
  before.clear();
  after.clear();
  after_of.clear();
  changes.clear();
  auto at = [&](typename Mesh::Vertex_index v) {
    const auto& p = mesh.point(v);
    return Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  };
  for (const auto end : {v0, v1}) {
    for (const auto h : CGAL::halfedges_around_target(end, mesh)) {
      if (mesh.is_border(h)) continue;
      const auto a = mesh.source(h), b = mesh.target(mesh.next(h));
      const bool on_edge = a == v0 || a == v1 || b == v0 || b == v1;
      if (end == v1 && on_edge) continue;  // met around v0
      Triangle face{at(a), at(end), at(b)};
      before.push_back(face);
      after_of.push_back(on_edge ? -1 : static_cast<int>(after.size()));
      changes.push_back(on_edge || face[1] != placed);
      if (on_edge) continue;  // vanishes with the edge
      face[1] = placed;
      after.push_back(face);
    }
  }
  if (after.empty()) return true;
  before_of.assign(after.size(), -1);
  for (size_t i = 0; i < before.size(); ++i) {
    if (after_of[i] >= 0) before_of[after_of[i]] = static_cast<int>(i);
  }
  const double limit_squared = limit * limit;
  auto within = [&](const Triangle& f, const Eigen::Vector3d& q) {
    const Kernel::Triangle_3 t(Kernel::Point_3(f[0].x(), f[0].y(), f[0].z()),
                               Kernel::Point_3(f[1].x(), f[1].y(), f[1].z()),
                               Kernel::Point_3(f[2].x(), f[2].y(), f[2].z()));
    return CGAL::squared_distance(Kernel::Point_3(q.x(), q.y(), q.z()), t) <= limit_squared;
  };
  // Is q within the limit of `faces`? The sample's own face first (usually the nearest).
  auto near = [&](const std::vector<Triangle>& faces, int own, const Eigen::Vector3d& q) {
    if (own >= 0 && within(faces[own], q)) return true;
    for (size_t i = 0; i < faces.size(); ++i) {
      if (static_cast<int>(i) != own && within(faces[i], q)) return true;
    }
    return false;
  };
  auto samplesNear = [&](const Triangle& f, const std::vector<Triangle>& faces, int own) {
    return near(faces, own, f[1]) && near(faces, own, 0.5 * (f[0] + f[1])) &&
           near(faces, own, 0.5 * (f[1] + f[2])) && near(faces, own, (f[0] + f[1] + f[2]) / 3.0);
  };
  // A face that stays as it is lies on both surfaces: its samples need no test.
  for (size_t i = 0; i < before.size(); ++i) {
    if (changes[i] && !samplesNear(before[i], after, after_of[i])) return false;
  }
  for (size_t j = 0; j < after.size(); ++j) {
    if (changes[before_of[j]] && !samplesNear(after[j], before, before_of[j])) return false;
  }
  return true;
}

// Refuses collapses that would make a face almost degenerate (one that already is may stay so),
// turn a face with a normal by more than 60 degrees, or make a face cross one nearby (touching the
// collapse's 1-ring): the simplified block must stay a valid polyhedron, and edge collapse knows
// nothing of self-intersections. Faces farther away are left to the caller's global check. Also
// refuses a collapse that moves the surface around it farther than
// SimplifyTolerance::collapse_deviation_factor times its tolerance (collapseStaysNear).
template <class Mesh>
struct KeepFacesSound {
  double min_area_squared;  // m^4
  const Constraints<Mesh>* constraints;
  template <class Profile>
  boost::optional<typename Profile::Point> operator()(
      const Profile& profile, boost::optional<typename Profile::Point> placement) const {
    checkDeadline();  // runs for every collapse considered
    // The checks run on double coordinates (exact predicates of Kernel): with exact constructions
    // they judge the rounded mesh, which is the one that must stay valid.
    using K = Kernel;
    using Triangle = K::Triangle_3;
    auto approx = [](const typename Profile::Point& p) {
      return K::Point_3(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
    };
    if (!placement) return placement;
    const K::Point_3 placed = approx(*placement);
    const auto& mesh = profile.surface_mesh();
    const auto v0 = profile.v0(), v1 = profile.v1();
    const Eigen::Vector3d x(CGAL::to_double(placement->x()), CGAL::to_double(placement->y()),
                            CGAL::to_double(placement->z()));
    // The merged vertex gets v0's id; the faces that change, as they will be.
    const int merged_id = static_cast<int>(v0.idx());
    // Reused between calls (the filter runs for every collapse considered).
    using FaceIndex = typename Profile::Triangle_mesh::Face_index;
    thread_local std::vector<Triangle> changed;
    thread_local std::vector<CGAL::Bbox_3> changed_boxes;
    thread_local std::vector<std::array<int, 3>> changed_ids;
    thread_local std::vector<FaceIndex> nearby;
    // Faces already met in this call (the moved ends' own faces, then the nearby ones): marked
    // with the call's number, by face index.
    thread_local std::vector<uint32_t> met;
    thread_local uint32_t call = 0;
    const size_t face_indices = mesh.number_of_faces() + mesh.number_of_removed_faces();
    if (met.size() < face_indices) met.resize(face_indices, 0);
    if (++call == 0) {
      std::fill(met.begin(), met.end(), 0);
      call = 1;
    }
    changed.clear();
    changed_boxes.clear();
    changed_ids.clear();
    nearby.clear();
    // Only the faces of an end that moves change shape: a half-edge collapse leaves the other end
    // where it is, and its faces as they are (but for the two that vanish with the edge).
    for (const auto moved : {v0, v1}) {
      if (mesh.point(moved) == *placement) continue;
      for (const auto h : CGAL::halfedges_around_target(moved, mesh)) {
        if (mesh.is_border(h)) continue;
        met[mesh.face(h).idx()] = call;
        const auto a = mesh.source(h), b = mesh.target(mesh.next(h));  // face (a, moved, b)
        if (a == v0 || a == v1 || b == v0 || b == v1) continue;        // vanishes with the edge
        const auto pa = mesh.point(a), pm = mesh.point(moved), pb = mesh.point(b);
        const Eigen::Vector3d ea(CGAL::to_double(pa.x()), CGAL::to_double(pa.y()),
                                 CGAL::to_double(pa.z()));
        const Eigen::Vector3d em(CGAL::to_double(pm.x()), CGAL::to_double(pm.y()),
                                 CGAL::to_double(pm.z()));
        const Eigen::Vector3d eb(CGAL::to_double(pb.x()), CGAL::to_double(pb.y()),
                                 CGAL::to_double(pb.z()));
        const Eigen::Vector3d before = (em - ea).cross(eb - ea), after = (x - ea).cross(eb - ea);
        // No face may become (nearly) degenerate; one that already is (a sliver of the
        // corefinement) may stay so and turn, or the slivers around it could never collapse.
        const double floor = 4.0 * min_area_squared;  // (twice the area)^2
        const double before_squared = before.squaredNorm(), after_squared = after.squaredNorm();
        if (!(after_squared > 0.0)) return boost::none;
        if (after_squared < floor && after_squared < before_squared) return boost::none;
        if (before_squared >= floor && before.dot(after) < 0.5 * before.norm() * after.norm())
          return boost::none;
        changed.emplace_back(approx(pa), placed, approx(pb));
        changed_boxes.push_back(changed.back().bbox());
        changed_ids.push_back({static_cast<int>(a.idx()), merged_id, static_cast<int>(b.idx())});
      }
    }
    // The faces around the ring that stay as they are.
    for (const auto moved : {v0, v1}) {
      for (const auto ring : CGAL::vertices_around_target(mesh.halfedge(moved), mesh)) {
        for (const auto f : CGAL::faces_around_target(mesh.halfedge(ring), mesh)) {
          if (f == Profile::Triangle_mesh::null_face() || met[f.idx()] == call) continue;
          met[f.idx()] = call;
          nearby.push_back(f);
        }
      }
    }
    // Pairs whose boxes are apart cannot cross (the exact tests are the filter's cost).
    for (size_t i = 0; i < changed.size(); ++i) {
      for (size_t j = i + 1; j < changed.size(); ++j) {
        if (CGAL::do_overlap(changed_boxes[i], changed_boxes[j]) &&
            trianglesCross<K>(changed[i], changed_ids[i].data(), changed[j],
                              changed_ids[j].data())) {
          return boost::none;
        }
      }
    }
    for (const auto f : nearby) {
      int ids[3], k = 0;
      K::Point_3 corners[3];
      for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
        ids[k] = (v == v1) ? merged_id : static_cast<int>(v.idx());
        corners[k++] = approx(mesh.point(v));
      }
      const Triangle face(corners[0], corners[1], corners[2]);
      const CGAL::Bbox_3 box = face.bbox();
      for (size_t i = 0; i < changed.size(); ++i) {
        if (CGAL::do_overlap(changed_boxes[i], box) &&
            trianglesCross<K>(changed[i], changed_ids[i].data(), face, ids)) {
          return boost::none;
        }
      }
    }
    const double local_limit =
        constraints->tolerance.collapse_deviation_factor *
        constraints->toleranceOfRemoving(*placement == profile.p0() ? v1 : v0);
    if (local_limit > 0.0 && !collapseStaysNear(mesh, v0, v1, x, local_limit)) return boost::none;
    return placement;
  }
};

// Merges the two quadrics into the surviving vertex. It keeps the removability of the end whose
// position it takes (edge collapse may keep either end's index).
template <class Mesh, class QuadricMap>
struct MergeVertexData : SMS::Edge_collapse_visitor_base<Mesh> {
  QuadricMap* quadrics;
  const Constraints<Mesh>* constraints;
  VertexQuadric merged;
  bool merged_removable = true;
  MergeVertexData(QuadricMap* q, const Constraints<Mesh>* c) : quadrics(q), constraints(c) {}
  template <class Profile, class Point>
  void OnCollapsing(const Profile& profile, const boost::optional<Point>& placement) {
    if (!placement) return;
    const Eigen::Vector3f x = toVector(*placement);
    merged = VertexQuadric();
    merged.absorb((*quadrics)[profile.v0()], toVector(profile.p0()) - x);
    merged.absorb((*quadrics)[profile.v1()], toVector(profile.p1()) - x);
    const auto stays = *placement == profile.p0() ? profile.v0() : profile.v1();
    merged_removable = (*constraints->facts)[stays.idx()].removable;
  }
  template <class Profile, class Vertex>
  void OnCollapsed(const Profile& profile, const Vertex& kept) {
    (*quadrics)[kept] = merged;
    (*constraints->facts)[kept.idx()].removable = merged_removable;
    // The faces around these changed: the kept vertex has both stars, the two across the edge lost
    // a face each.
    constraints->updateFacts(kept);
    if (profile.left_face_exists()) constraints->updateFacts(profile.vL());
    if (profile.right_face_exists()) constraints->updateFacts(profile.vR());
  }
};

// Faces of one region class (obstacle, frontier, block wall) connected through edges.
struct TypeRegion {
  std::vector<SurfaceMesh::Face_index> faces;
  double area_m2 = 0.0;
  int neighbour_classes = 0;  // bit k: borders a face of region class k
  // Per face type: the length of the region's border it shares with faces of that type.
  std::array<double, kFaceTypeCount> border_by_type{};
};

}  // namespace

int absorbSmallRegions(double min_area_m2, SurfaceMesh* mesh) {
  if (!(min_area_m2 > 0.0)) return 0;
  using Face = SurfaceMesh::Face_index;
  FaceTypeMap types = faceTypeMap(*mesh);
  auto classOf = [&](Face f) { return Constraints<SurfaceMesh>::regionOf(types[f]); };
  int absorbed = 0;
  for (int round = 0; round < 4; ++round) {
    std::vector<int> region_of(mesh->number_of_faces() + mesh->number_of_removed_faces(), -1);
    std::vector<TypeRegion> regions;
    std::vector<Face> stack;
    for (Face seed : mesh->faces()) {
      if (region_of[seed.idx()] >= 0) continue;
      const int id = static_cast<int>(regions.size());
      regions.emplace_back();
      TypeRegion& region = regions.back();
      region_of[seed.idx()] = id;
      stack.assign(1, seed);
      while (!stack.empty()) {
        const Face f = stack.back();
        stack.pop_back();
        region.faces.push_back(f);
        region.area_m2 += PMP::face_area(f, *mesh);
        for (auto h : CGAL::halfedges_around_face(mesh->halfedge(f), *mesh)) {
          const Face g = mesh->face(mesh->opposite(h));
          if (g == SurfaceMesh::null_face()) continue;
          if (classOf(g) != classOf(f)) {
            region.neighbour_classes |= 1 << classOf(g);
            region.border_by_type[types[g]] += std::sqrt(CGAL::to_double(CGAL::squared_distance(
                mesh->point(mesh->source(h)), mesh->point(mesh->target(h)))));
          } else if (region_of[g.idx()] < 0) {
            region_of[g.idx()] = id;
            stack.push_back(g);
          }
        }
      }
    }
    std::vector<int> order(regions.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return regions[a].area_m2 < regions[b].area_m2; });
    std::vector<char> changed(regions.size(), 0);
    int absorbed_now = 0;
    for (int id : order) {
      TypeRegion& region = regions[id];
      if (region.area_m2 >= min_area_m2) break;
      // Walls stay, and so does a region next to one (with three classes, the only way to border
      // two).
      const int wall = 1 << 2;
      if (classOf(region.faces.front()) == 2 || region.neighbour_classes == 0 ||
          (region.neighbour_classes & wall) != 0)
        continue;
      bool next_to_changed = false;
      for (Face f : region.faces) {
        for (auto h : CGAL::halfedges_around_face(mesh->halfedge(f), *mesh)) {
          const Face g = mesh->face(mesh->opposite(h));
          if (g != SurfaceMesh::null_face() && changed[region_of[g.idx()]]) next_to_changed = true;
        }
      }
      if (next_to_changed) continue;  // its neighbour changed this round: decide next round
      int new_type = 0;
      for (int t = 1; t < kFaceTypeCount; ++t) {
        if (region.border_by_type[t] > region.border_by_type[new_type]) new_type = t;
      }
      for (Face f : region.faces) types[f] = static_cast<uint8_t>(new_type);
      changed[id] = 1;
      ++absorbed_now;
    }
    absorbed += absorbed_now;
    if (absorbed_now == 0) break;
  }
  return absorbed;
}

namespace {

template <class Point>
Eigen::Vector3d toVector3d(const Point& p) {
  return Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}

// How far around what an operation changed (in edges) the simplification revisits a block. The
// rest was simplified when it was made; revisited, its collapses were refused again at every union.
constexpr int kChangedRings = 2;

// Marks which vertices may collapse away (VertexFacts::removable): all, or (given `settled`) those
// within kChangedRings edges of a vertex not at a settled point or of a face absorbSmallRegions
// retyped.
template <class Mesh>
void markRemovable(const Mesh& mesh, const std::vector<Kernel::Point_3>* settled,
                   const std::vector<uint8_t>& types_before,
                   std::vector<typename Constraints<Mesh>::VertexFacts>* facts) {
  for (auto& f : *facts) f.removable = settled == nullptr;
  if (settled == nullptr) return;
  const auto types =
      mesh.template property_map<typename Mesh::Face_index, uint8_t>(kFaceTypePropertyName).first;
  std::vector<typename Mesh::Vertex_index> ring, next;
  auto mark = [&](typename Mesh::Vertex_index v, std::vector<typename Mesh::Vertex_index>* to) {
    if ((*facts)[v.idx()].removable) return;
    (*facts)[v.idx()].removable = true;
    to->push_back(v);
  };
  for (auto v : mesh.vertices()) {
    if (!std::binary_search(settled->begin(), settled->end(), mesh.point(v))) mark(v, &ring);
  }
  for (auto f : mesh.faces()) {
    if (types[f] == types_before[f.idx()]) continue;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) mark(v, &ring);
  }
  for (int k = 0; k < kChangedRings; ++k) {
    next.clear();
    for (auto v : ring) {
      for (auto u : CGAL::vertices_around_target(mesh.halfedge(v), mesh)) mark(u, &next);
    }
    ring.swap(next);
  }
}

}  // namespace

template <class Mesh>
int simplifyBlockMesh(const Kernel::Iso_cuboid_3& cube, const SimplifyTolerance& tolerance,
                      const std::vector<CGAL::Bbox_3>& frozen, Mesh* mesh,
                      const std::vector<Kernel::Point_3>* settled) {
  if (tolerance.off()) return 0;
  mesh->collect_garbage();
  auto types =
      mesh->template add_property_map<typename Mesh::Face_index, uint8_t>(kFaceTypePropertyName, 0)
          .first;
  std::vector<uint8_t> types_before;
  types_before.reserve(mesh->number_of_faces());
  for (auto f : mesh->faces()) types_before.push_back(types[f]);  // faces are numbered 0..n-1
  absorbSmallRegions(tolerance.min_region_m2, mesh);
  std::vector<typename Constraints<Mesh>::VertexFacts> facts(mesh->number_of_vertices());
  markRemovable(*mesh, settled, types_before, &facts);
  using Vertex = typename Mesh::Vertex_index;
  using QuadricMap = typename Mesh::template Property_map<Vertex, VertexQuadric>;
  QuadricMap quadrics = mesh->template add_property_map<Vertex, VertexQuadric>("v:quadric").first;
  for (auto f : mesh->faces()) {
    const auto h = mesh->halfedge(f);
    const Vertex a = mesh->source(h), b = mesh->target(h), c = mesh->target(mesh->next(h));
    const Eigen::Vector3d pa = toVector3d(mesh->point(a)), pb = toVector3d(mesh->point(b)),
                          pc = toVector3d(mesh->point(c));
    const Eigen::Vector3d normal = (pb - pa).cross(pc - pa);
    const double twice_area = normal.norm();
    if (!(twice_area > 0.0)) continue;  // degenerate: no plane; its neighbours carry the shape
    const Eigen::Vector3f n = (normal / twice_area).cast<float>();
    for (Vertex v : {a, b, c})
      quadrics[v].addPlaneThroughCentre(n, static_cast<float>(twice_area / 6.0));
  }
  const Constraints<Mesh> constraints{
      mesh,
      types,
      {cube.xmin(), cube.xmax(), cube.ymin(), cube.ymax(), cube.zmin(), cube.zmax()},
      tolerance,
      &frozen,
      &facts};
  for (auto v : mesh->vertices()) constraints.updateFacts(v);
  const int collapses = SMS::edge_collapse(
      *mesh, CostAboveTolerance(),
      CGAL::parameters::get_cost(QuadricCost<Mesh, QuadricMap>{&constraints, &quadrics})
          .get_placement(HalfedgePlacement<Mesh, QuadricMap>{&constraints, &quadrics})
          .filter(KeepFacesSound<Mesh>{1e-14, &constraints})
          .visitor(MergeVertexData<Mesh, QuadricMap>(&quadrics, &constraints)));
  mesh->remove_property_map(quadrics);
  mesh->collect_garbage();
  return collapses;
}

template int simplifyBlockMesh<SurfaceMesh>(const Kernel::Iso_cuboid_3&, const SimplifyTolerance&,
                                            const std::vector<CGAL::Bbox_3>&, SurfaceMesh*,
                                            const std::vector<Kernel::Point_3>*);

}  // namespace polyhedral_exploration
