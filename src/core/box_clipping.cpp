#include "polyhedral_exploration/core/box_clipping.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace polyhedral_exploration {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using FaceBase =
    CGAL::Triangulation_face_base_with_info_2<int, K,
                                              CGAL::Constrained_triangulation_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
// Constraints that cross would need new points: the triangulation throws instead.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<
    K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

struct Fail {
  const char* why;
};

// Clips `mesh` (in place) to the half-space where sign * (x[axis] - plane) <= 0 and caps the cut.
class HalfSpaceClip {
 public:
  HalfSpaceClip(int axis, double plane, int sign, FaceType cap_type)
      : axis_(axis), plane_(plane), sign_(sign), cap_type_(cap_type) {}

  void apply(Polyhedron* mesh) {
    classify(mesh);
    if (!any_out_) return;  // nothing beyond the plane
    if (!any_in_) {         // nothing before it
      mesh->faces.clear();
      mesh->face_types.clear();
      return;
    }
    cutFaces(mesh);
    cap(mesh);
  }

 private:
  enum Side : uint8_t { kIn, kOn, kOut };

  // Which side of the plane vertex v is on: that of its signed distance (0 on the plane).
  Side side(int v) const { return distance_[v] < 0.0 ? kIn : (distance_[v] > 0.0 ? kOut : kOn); }

  // Signed distances of the vertices; vertices within a nanometre of the plane are put onto it
  // exactly (distance 0).
  void classify(Polyhedron* mesh) {
    const double tolerance = 1e-9 * std::max(1.0, std::abs(plane_));
    distance_.assign(mesh->vertices.size(), 0.0);
    std::vector<uint8_t> used(mesh->vertices.size(), 0);
    for (const auto& face : mesh->faces) {
      for (int v : face) used[v] = 1;
    }
    any_in_ = any_out_ = false;
    for (size_t i = 0; i < mesh->vertices.size(); ++i) {
      if (!used[i]) continue;
      const double d = sign_ * (mesh->vertices[i][axis_] - plane_);
      if (std::abs(d) <= tolerance) {
        mesh->vertices[i][axis_] = plane_;
        continue;
      }
      distance_[i] = d;
      any_in_ = any_in_ || d < 0.0;
      any_out_ = any_out_ || d > 0.0;
    }
    for (const auto& face : mesh->faces) {
      if (side(face[0]) == kOn && side(face[1]) == kOn && side(face[2]) == kOn)
        throw Fail{"a face lies in a wall plane"};
    }
  }

  // The vertex where edge (a, b) crosses the plane, made once per edge (from its lower-numbered
  // end, so both faces of the edge get the same point), exactly on the plane.
  int cutPoint(int a, int b, Polyhedron* mesh) {
    if (a > b) std::swap(a, b);
    const auto inserted = cut_points_.emplace(directedEdgeKey(a, b), -1);
    if (!inserted.second) return inserted.first->second;
    const double t = distance_[a] / (distance_[a] - distance_[b]);
    Eigen::Vector3d p = mesh->vertices[a] + t * (mesh->vertices[b] - mesh->vertices[a]);
    p[axis_] = plane_;
    inserted.first->second = static_cast<int>(mesh->vertices.size());
    mesh->vertices.push_back(p);
    distance_.push_back(0.0);
    return inserted.first->second;
  }

  // Keeps the faces before the plane, drops those beyond, and splits those it cuts (the part
  // before the plane is a triangle or a convex quadrilateral, split from its first corner).
  void cutFaces(Polyhedron* mesh) {
    std::vector<std::array<int, 3>> faces;
    std::vector<FaceType> types;
    faces.reserve(mesh->faces.size());
    types.reserve(mesh->faces.size());
    cut_points_.clear();
    for (size_t f = 0; f < mesh->faces.size(); ++f) {
      const auto& face = mesh->faces[f];
      bool in = false, out = false;
      for (int v : face) {
        in = in || side(v) == kIn;
        out = out || side(v) == kOut;
      }
      if (!out) {
        faces.push_back(face);
        types.push_back(mesh->face_types[f]);
        continue;
      }
      if (!in) continue;
      int polygon[4], corners = 0;
      for (int k = 0; k < 3; ++k) {
        const int a = face[k], b = face[(k + 1) % 3];
        if (side(a) != kOut) polygon[corners++] = a;
        if ((side(a) == kIn && side(b) == kOut) || (side(a) == kOut && side(b) == kIn))
          polygon[corners++] = cutPoint(a, b, mesh);
      }
      for (int k = 1; k + 1 < corners; ++k) {
        faces.push_back({polygon[0], polygon[k], polygon[k + 1]});
        types.push_back(mesh->face_types[f]);
      }
    }
    mesh->faces.swap(faces);
    mesh->face_types.swap(types);
  }

  // Closes the cut: the border edges the cut left (all in the plane) bound the solid's cross
  // section; its inside (odd nesting depth in a constrained triangulation of them) becomes the cap,
  // facing out of the half-space.
  void cap(Polyhedron* mesh) {
    // The open edges: those without their reverse. The solid was closed, so they run between
    // vertices on the plane; only the edges of faces with two corners on it are looked at.
    std::unordered_set<uint64_t> directed;
    auto onPlane = [this](const std::array<int, 3>& face, int k) {
      return side(face[k]) == kOn && side(face[(k + 1) % 3]) == kOn;
    };
    for (const auto& face : mesh->faces) {
      for (int k = 0; k < 3; ++k) {
        if (onPlane(face, k) &&
            !directed.insert(directedEdgeKey(face[k], face[(k + 1) % 3])).second)
          throw Fail{"the solid has a repeated edge"};
      }
    }
    std::vector<std::pair<int, int>> border;
    for (const auto& face : mesh->faces) {
      for (int k = 0; k < 3; ++k) {
        const int a = face[k], b = face[(k + 1) % 3];
        if (onPlane(face, k) && directed.count(directedEdgeKey(b, a)) == 0)
          border.emplace_back(a, b);
      }
    }
    if (border.empty()) return;
    const int u = (axis_ + 1) % 3, w = (axis_ + 2) % 3;  // (u, w, axis) is right-handed
    std::vector<int> ids;
    for (const auto& edge : border) {
      ids.push_back(edge.first);
      ids.push_back(edge.second);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    Cdt cdt;
    std::unordered_map<int, Cdt::Vertex_handle> handle;
    for (int v : ids) {
      const Eigen::Vector3d& p = mesh->vertices[v];
      const auto vh = cdt.insert(K::Point_2(p[u], p[w]));
      vh->info() = v;
      handle.emplace(v, vh);
    }
    if (cdt.number_of_vertices() != ids.size()) throw Fail{"two cut points coincide in the plane"};
    try {
      for (const auto& edge : border)
        cdt.insert_constraint(handle[edge.first], handle[edge.second]);
    } catch (const std::exception&) {
      throw Fail{"the cut curves cross"};
    }
    if (cdt.number_of_vertices() != ids.size()) throw Fail{"the cut curves cross"};
    for (const auto& edge : border) {
      Cdt::Face_handle f;
      int i;
      if (!cdt.is_edge(handle[edge.first], handle[edge.second], f, i))
        throw Fail{"a cut curve runs through a cut point"};
    }
    // Nesting depth: 0 outside, +1 across every cut edge (regions in order of depth).
    for (auto f : cdt.all_face_handles()) f->info() = -1;
    std::deque<std::pair<Cdt::Face_handle, int>> seeds{{cdt.infinite_face(), 0}};
    std::vector<Cdt::Face_handle> stack;
    while (!seeds.empty()) {
      const auto seed = seeds.front();
      seeds.pop_front();
      if (seed.first->info() >= 0) continue;
      seed.first->info() = seed.second;
      stack.assign(1, seed.first);
      while (!stack.empty()) {
        const Cdt::Face_handle f = stack.back();
        stack.pop_back();
        for (int i = 0; i < 3; ++i) {
          const Cdt::Face_handle g = f->neighbor(i);
          if (g->info() >= 0) continue;
          if (f->is_constrained(i)) {
            seeds.emplace_back(g, seed.second + 1);
          } else {
            g->info() = seed.second;
            stack.push_back(g);
          }
        }
      }
    }
    std::unordered_set<uint64_t> cap_edges;
    for (auto f : cdt.finite_face_handles()) {
      if (f->info() % 2 != 1) continue;
      int a = f->vertex(0)->info(), b = f->vertex(1)->info(), c = f->vertex(2)->info();
      if (sign_ < 0) std::swap(b, c);  // counter-clockwise in (u, w) faces +axis
      mesh->faces.push_back({a, b, c});
      mesh->face_types.push_back(cap_type_);
      for (const auto& e : {std::make_pair(a, b), std::make_pair(b, c), std::make_pair(c, a)})
        cap_edges.insert(directedEdgeKey(e.first, e.second));
    }
    // Closed: every border edge met by the cap, the other way round; the cap's own outline is
    // exactly that.
    size_t outline = 0;
    for (uint64_t e : cap_edges) {
      const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xffffffffu);
      if (cap_edges.count(directedEdgeKey(b, a)) == 0) ++outline;
    }
    for (const auto& edge : border) {
      if (cap_edges.count(directedEdgeKey(edge.second, edge.first)) == 0)
        throw Fail{"the cap does not close the cut"};
    }
    if (outline != border.size()) throw Fail{"the cap does not close the cut"};
  }

  int axis_;
  double plane_;
  int sign_;
  FaceType cap_type_;
  std::vector<double> distance_;  // signed, positive beyond the plane, 0 on it
  bool any_in_ = false, any_out_ = false;
  std::unordered_map<uint64_t, int> cut_points_;
};

}  // namespace

bool clipToBox(const Polyhedron& solid, const Eigen::AlignedBox3d& box, FaceType cap_type,
               Polyhedron* clipped, std::string* why) {
  Polyhedron mesh = solid;
  try {
    for (int axis = 0; axis < 3 && !mesh.faces.empty(); ++axis) {
      HalfSpaceClip(axis, box.min()[axis], -1, cap_type).apply(&mesh);
      if (mesh.faces.empty()) break;
      HalfSpaceClip(axis, box.max()[axis], +1, cap_type).apply(&mesh);
    }
  } catch (const Fail& failure) {
    if (why) *why = failure.why;
    return false;
  }
  // Only the vertices the faces use, in index order (a solid inside the box comes out as it was).
  std::vector<int> number(mesh.vertices.size(), -1);
  for (const auto& face : mesh.faces) {
    for (int v : face) number[v] = 0;
  }
  clipped->vertices.clear();
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (number[v] < 0) continue;
    number[v] = static_cast<int>(clipped->vertices.size());
    clipped->vertices.push_back(mesh.vertices[v]);
  }
  clipped->faces.clear();
  clipped->face_types = mesh.face_types;
  for (const auto& face : mesh.faces)
    clipped->faces.push_back({number[face[0]], number[face[1]], number[face[2]]});
  return true;
}

}  // namespace polyhedral_exploration
