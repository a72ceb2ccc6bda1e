#include "polyhedral_exploration/core/grid_mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

// Position of v in a face that holds it (branch-free: ring walks are latency bound).
inline int indexIn(const std::array<int32_t, 3>& face, int v) {
  return (face[1] == v) + 2 * (face[2] == v);
}

constexpr int kNext[3] = {1, 2, 0};
constexpr int kPrevious[3] = {2, 0, 1};

}  // namespace

void GridTypingConfig::validate() const {
  requireInRange("occlusion_angle", occlusion_angle, aboveRange(0.0, 90.0), "deg");
  requireInRange("occlusion_min_faces", occlusion_min_faces, closedRange(1, 1 << 24));
}

GridMesh GridMesh::triangulate(ScanGrid&& grid, const GridTypingConfig& config) {
  config.validate();
  GridMesh mesh;
  const int W = grid.width, H = grid.height;
  if (W < 2 || H < 2 || grid.points_camera.size() != static_cast<size_t>(W) * H) {
    throw std::invalid_argument("scan grid must be at least 2x2 pixels");
  }
  mesh.width_ = W;
  mesh.height_ = H;
  mesh.column_offset_ = grid.column_offset;
  mesh.row_offset_ = grid.row_offset;
  mesh.intrinsics_ = grid.intrinsics;
  const int n = W * H;
  mesh.vertices_.resize(n);
  for (int row = 0; row < H; ++row) {
    for (int col = 0; col < W; ++col) {
      const int v = row * W + col;
      uint8_t flags = grid.missing[v] ? kMissing : 0;
      if (!grid.filled.empty() && grid.filled[v]) flags |= kFilled;
      const bool on_column_border = col == 0 || col == W - 1;
      const bool on_row_border = row == 0 || row == H - 1;
      if (on_column_border || on_row_border) flags |= kBorder;
      if (on_column_border && on_row_border) flags |= kCorner;
      mesh.vertices_[v] = Vertex{grid.points_camera[v], -1, flags};
    }
  }

  const int cells_per_row = W - 1;
  const int face_count = 2 * cells_per_row * (H - 1);
  mesh.faces_.resize(face_count);
  auto lower = [&](int col, int row) { return 2 * (row * cells_per_row + col); };
  auto upper = [&](int col, int row) { return 2 * (row * cells_per_row + col) + 1; };
  // A face is grazing when |cos(angle between normal and viewing ray)| < cos(occlusion_angle).
  const double cos_limit = std::cos(config.occlusion_angle * M_PI / 180.0);
  const float cos_limit_squared = static_cast<float>(cos_limit * cos_limit);
  auto typeOf = [&](int a, int b, int c) {
    if ((mesh.vertices_[a].flags | mesh.vertices_[b].flags | mesh.vertices_[c].flags) & kMissing) {
      return FaceType::kFrontierFar;
    }
    const Eigen::Vector3f& pa = mesh.vertices_[a].point;
    const Eigen::Vector3f& pb = mesh.vertices_[b].point;
    const Eigen::Vector3f& pc = mesh.vertices_[c].point;
    const Eigen::Vector3f normal = (pb - pa).cross(pc - pa);
    const Eigen::Vector3f ray = pa + pb + pc;
    const float dot = normal.dot(ray);
    return dot * dot < cos_limit_squared * normal.squaredNorm() * ray.squaredNorm()
               ? FaceType::kFrontierOcclusion
               : FaceType::kObstacle;
  };
  for (int row = 0; row + 1 < H; ++row) {
    for (int col = 0; col + 1 < W; ++col) {
      const int p00 = row * W + col, p10 = p00 + 1, p01 = p00 + W, p11 = p01 + 1;
      const int l = lower(col, row), u = upper(col, row);
      mesh.faces_[l] =
          Face{{p00, p11, p01},
               {row + 2 < H ? upper(col, row + 1) : -1, col > 0 ? upper(col - 1, row) : -1, u},
               typeOf(p00, p11, p01)};
      mesh.faces_[u] =
          Face{{p00, p10, p11},
               {col + 2 < W ? lower(col + 1, row) : -1, l, row > 0 ? lower(col, row - 1) : -1},
               typeOf(p00, p10, p11)};
    }
  }
  for (int row = 0; row < H; ++row) {
    for (int col = 0; col < W; ++col) {
      const int v = row * W + col;
      const int cell_col = std::min(col, W - 2), cell_row = std::min(row, H - 2);
      // Both faces of a cell hold its (col, row) and (col+1, row+1) corners; only the upper one
      // holds (col+1, row), only the lower one (col, row+1).
      const bool only_upper = col == cell_col + 1 && row == cell_row;
      mesh.vertices_[v].face = only_upper ? upper(cell_col, cell_row) : lower(cell_col, cell_row);
    }
  }
  mesh.dropSmallOcclusionGroups(config.occlusion_min_faces);
  mesh.original_face_types_.resize(face_count);
  for (int f = 0; f < face_count; ++f) {
    mesh.original_face_types_[f] = static_cast<uint8_t>(mesh.faces_[f].type);
  }
  mesh.live_vertices_ = n;
  mesh.live_faces_ = face_count;
  return mesh;
}

void GridMesh::dropSmallOcclusionGroups(int min_faces) {
  std::vector<int32_t> group(faces_.size(), -1), members, stack;
  VertexRing around;
  int next_group = 0;
  for (int seed = 0; seed < faceSlots(); ++seed) {
    if (faces_[seed].type != FaceType::kFrontierOcclusion || group[seed] >= 0) continue;
    members.clear();
    stack.assign(1, seed);
    group[seed] = next_group;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      members.push_back(f);
      for (int v : faces_[f].vertices) {
        ring(v, &around);
        for (int g : around.faces) {
          if (faces_[g].type == FaceType::kFrontierOcclusion && group[g] < 0) {
            group[g] = next_group;
            stack.push_back(g);
          }
        }
      }
    }
    ++next_group;
    if (static_cast<int>(members.size()) < min_faces) {
      for (int f : members) faces_[f].type = FaceType::kObstacle;
    }
  }
}

void GridMesh::ring(int v, VertexRing* ring) const {
  ring->vertices.clear();
  ring->faces.clear();
  ring->overflow = false;
  int f = vertices_[v].face;
  int i = indexIn(faces_[f].vertices, v);
  const bool border = isBorder(v);
  ring->closed = !border;
  if (border) {  // rotate clockwise to the first face after the border
    for (int previous = faces_[f].neighbors[kPrevious[i]]; previous >= 0;
         previous = faces_[f].neighbors[kPrevious[i]]) {
      f = previous;
      i = indexIn(faces_[f].vertices, v);
    }
  }
  const int first = f;
  while (true) {
    if (ring->faces.full()) {
      ring->overflow = true;
      return;
    }
    const Face& face = faces_[f];
    ring->vertices.push_back(face.vertices[kNext[i]]);
    ring->faces.push_back(f);
    const int next = face.neighbors[kNext[i]];
    if (next < 0) {
      ring->vertices.push_back(face.vertices[kPrevious[i]]);
      return;
    }
    if (next == first) return;
    f = next;
    i = indexIn(faces_[f].vertices, v);
  }
}

int GridMesh::allocateFace() {
  if (!free_faces_.empty()) {
    const int f = free_faces_.back();
    free_faces_.pop_back();
    return f;
  }
  faces_.push_back(Face{{-1, -1, -1}, {-1, -1, -1}, FaceType::kObstacle});
  return static_cast<int>(faces_.size()) - 1;
}

void GridMesh::removeVertex(int v, const VertexRing& ring, const std::vector<HoleFace>& faces) {
  const int k = static_cast<int>(ring.faces.size());
  const int ring_size = static_cast<int>(ring.vertices.size());
  outer_faces_.resize(k);
  for (int j = 0; j < k; ++j) {
    const Face& face = faces_[ring.faces[j]];
    outer_faces_[j] = face.neighbors[indexIn(face.vertices, v)];
  }
  // Reuse the hole's face slots for the new faces, free the rest.
  const int m = static_cast<int>(faces.size());
  new_faces_.resize(m);
  for (int q = 0; q < m; ++q) new_faces_[q] = q < k ? ring.faces[q] : allocateFace();
  for (int j = m; j < k; ++j) {
    faces_[ring.faces[j]].vertices = {-1, -1, -1};
    free_faces_.push_back(ring.faces[j]);
  }
  // Directed edge (i, j) of ring positions -> new face slot holding it.
  for (int q = 0; q < m; ++q) {
    const int s = new_faces_[q];
    const auto& p = faces[q].ring_positions;
    Face& face = faces_[s];
    for (int e = 0; e < 3; ++e) {
      face.vertices[e] = ring.vertices[p[e]];
      edge_face_[p[e] * ring_size + p[(e + 1) % 3]] = s;
      vertices_[face.vertices[e]].face = s;
    }
    face.type = faces[q].type;
  }
  for (int q = 0; q < m; ++q) {
    const int s = new_faces_[q];
    const auto& p = faces[q].ring_positions;
    for (int e = 0; e < 3; ++e) {
      const int pa = p[e], pb = p[(e + 1) % 3];
      int neighbour = -1;
      if (ring.closed ? pb == (pa + 1) % ring_size : pb == pa + 1) {  // a ring edge
        neighbour = outer_faces_[pa];
        if (neighbour >= 0) {
          Face& outer = faces_[neighbour];
          const int a = ring.vertices[pa], b = ring.vertices[pb];
          const auto& ov = outer.vertices;
          const int third = (ov[0] != a && ov[0] != b) ? 0 : (ov[1] != a && ov[1] != b ? 1 : 2);
          outer.neighbors[third] = s;
        }
      } else if (!ring.closed && pa == ring_size - 1 && pb == 0) {
        neighbour = -1;  // the new border edge
      } else {
        neighbour = edge_face_[pb * ring_size + pa];  // the twin inside the hole
      }
      faces_[s].neighbors[(e + 2) % 3] = neighbour;
    }
  }
  for (int q = 0; q < m; ++q) {
    const auto& p = faces[q].ring_positions;
    for (int e = 0; e < 3; ++e) edge_face_[p[e] * ring_size + p[(e + 1) % 3]] = -1;
  }
  vertices_[v].flags |= kRemoved;
  vertices_[v].face = -1;
  --live_vertices_;
  live_faces_ += m - k;
}

GridMesh::EdgeQuad GridMesh::edgeQuad(int f, int i) const {
  EdgeQuad quad;
  const int g = faces_[f].neighbors[i];
  if (g < 0) return quad;
  int j = 0;
  while (faces_[g].neighbors[j] != f) ++j;
  quad.a = faces_[f].vertices[i];
  quad.b = faces_[f].vertices[kNext[i]];
  quad.c = faces_[f].vertices[kPrevious[i]];
  quad.d = faces_[g].vertices[j];
  quad.neighbour = g;
  quad.neighbour_edge = j;
  quad.convex = orient2d(pixel(quad.a), pixel(quad.b), pixel(quad.d)) > 0 &&
                orient2d(pixel(quad.a), pixel(quad.d), pixel(quad.c)) > 0;
  return quad;
}

bool GridMesh::flipEdge(int f, int i) {
  const EdgeQuad quad = edgeQuad(f, i);
  if (!quad.convex) return false;
  const int g = quad.neighbour, j = quad.neighbour_edge;
  const int a = quad.a, b = quad.b, c = quad.c, d = quad.d;
  const int across_ca = faces_[f].neighbors[kNext[i]],
            across_ab = faces_[f].neighbors[kPrevious[i]];
  const int across_bd = faces_[g].neighbors[kNext[j]],
            across_dc = faces_[g].neighbors[kPrevious[j]];
  faces_[f].vertices = {a, b, d};
  faces_[f].neighbors = {across_bd, g, across_ab};
  faces_[g].vertices = {a, d, c};
  faces_[g].neighbors = {across_dc, across_ca, f};
  auto redirect = [this](int face, int from, int to) {
    if (face < 0) return;
    for (int32_t& n : faces_[face].neighbors) {
      if (n == from) n = to;
    }
  };
  redirect(across_bd, g, f);
  redirect(across_ca, f, g);
  vertices_[b].face = f;  // b and c each lost one face
  vertices_[c].face = g;
  return true;
}

void GridMesh::retile(const std::vector<std::array<int32_t, 3>>& faces,
                      const std::vector<FaceType>& types) {
  if (faces.size() != types.size()) throw std::invalid_argument("retile: one type per face");
  const int n = vertexSlots();
  const int m = static_cast<int>(faces.size());
  // Outgoing half-edges grouped by their first vertex (counting sort), to find each edge's twin.
  std::vector<int32_t> offsets(n + 1, 0);
  for (const auto& fv : faces) {
    for (int v : fv) ++offsets[v + 1];
  }
  for (int v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
  struct HalfEdge {
    int32_t to;
    int32_t face;
  };
  std::vector<HalfEdge> outgoing(offsets[n]);
  std::vector<int32_t> fill(offsets.begin(), offsets.end() - 1);
  for (int f = 0; f < m; ++f) {
    for (int e = 0; e < 3; ++e) outgoing[fill[faces[f][e]]++] = {faces[f][kNext[e]], f};
  }
  faces_.assign(m, Face{{-1, -1, -1}, {-1, -1, -1}, FaceType::kObstacle});
  free_faces_.clear();
  for (int v = 0; v < n; ++v) vertices_[v].face = -1;
  for (int f = 0; f < m; ++f) {
    Face& face = faces_[f];
    face.vertices = faces[f];
    face.type = types[f];
    for (int e = 0; e < 3; ++e) {
      const int a = faces[f][e], b = faces[f][kNext[e]];
      vertices_[a].face = f;
      int twin = -1;
      for (int i = offsets[b]; i < offsets[b + 1]; ++i) {
        if (outgoing[i].to == a) {
          twin = outgoing[i].face;
          break;
        }
      }
      face.neighbors[kPrevious[e]] = twin;  // the edge a->b is opposite vertex e + 2
    }
  }
  live_vertices_ = 0;
  for (int v = 0; v < n; ++v) {
    if (vertices_[v].face >= 0) {
      vertices_[v].flags &= ~kRemoved;
      ++live_vertices_;
    } else {
      vertices_[v].flags |= kRemoved;
    }
  }
  live_faces_ = m;
}

std::string GridMesh::checkConsistency() const {
  std::ostringstream defect;
  int64_t twice_area = 0;
  int live = 0;
  auto onSameBorderSide = [&](int a, int b) {
    const PixelPoint pa = pixel(a), pb = pixel(b);
    return (pa.x == pb.x && (pa.x == 0 || pa.x == width_ - 1)) ||
           (pa.y == pb.y && (pa.y == 0 || pa.y == height_ - 1));
  };
  for (int f = 0; f < faceSlots(); ++f) {
    if (!faceAlive(f)) continue;
    ++live;
    const auto& fv = faces_[f].vertices;
    for (int i = 0; i < 3; ++i) {
      if (fv[i] < 0 || fv[i] >= vertexSlots() || !vertexAlive(fv[i])) {
        defect << "face " << f << " uses a dead vertex";
        return defect.str();
      }
    }
    const int64_t o = orient2d(pixel(fv[0]), pixel(fv[1]), pixel(fv[2]));
    if (o <= 0) {
      defect << "face " << f << " is not counter-clockwise in pixel space (" << o << ")";
      return defect.str();
    }
    twice_area += o;
    for (int i = 0; i < 3; ++i) {
      const int a = fv[(i + 1) % 3], b = fv[(i + 2) % 3];
      const int n = faces_[f].neighbors[i];
      if (n < 0) {
        if (!onSameBorderSide(a, b)) {
          defect << "face " << f << " has an open edge inside the grid";
          return defect.str();
        }
        continue;
      }
      if (!faceAlive(n)) {
        defect << "face " << f << " neighbours a dead face";
        return defect.str();
      }
      const auto& nv = faces_[n].vertices;
      bool twin = false;
      for (int g = 0; g < 3; ++g) {
        if (nv[g] == b && nv[(g + 1) % 3] == a && faces_[n].neighbors[(g + 2) % 3] == f)
          twin = true;
      }
      if (!twin) {
        defect << "faces " << f << " and " << n << " disagree about their shared edge";
        return defect.str();
      }
    }
  }
  if (live != live_faces_) return "live face count is stale";
  if (twice_area != 2LL * (width_ - 1) * (height_ - 1)) {
    defect << "faces cover " << twice_area / 2.0 << " px^2 of a " << (width_ - 1) * (height_ - 1)
           << " px^2 rectangle (overlap or gap)";
    return defect.str();
  }
  int live_vertices = 0;
  for (int v = 0; v < vertexSlots(); ++v) {
    if (!vertexAlive(v)) continue;
    ++live_vertices;
    const int f = vertices_[v].face;
    if (f < 0 || !faceAlive(f) || faces_[f].vertices[indexIn(faces_[f].vertices, v)] != v) {
      defect << "vertex " << v << " has no valid incident face";
      return defect.str();
    }
  }
  if (live_vertices != live_vertices_) return "live vertex count is stale";
  return "";
}

}  // namespace polyhedral_exploration
