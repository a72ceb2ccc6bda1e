// Stage 2 of scan -> polyhedron: the triangulated pixel grid (thesis 3.4) and the local surgery the
// reduction performs on it (thesis 3.5-3.6).
//
// The mesh is a planar triangulation of the grid's pixel rectangle: vertices sit at pixel centres,
// every face is counter-clockwise in pixel coordinates (orient2d > 0 with column right and row
// down, which is outward-facing in 3D: away from the camera), and faces never overlap. Because
// every vertex lies on its pixel's ray, this planarity makes the 3D surface one-to-one as seen
// from the camera, which is what makes the scan polyhedron star-shaped and free of
// self-intersections.
//
// Storage is flat: vertex id = row * width + col (pixel coordinates are implicit), faces hold
// three vertex ids and three neighbour faces, freed face slots are reused.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/face_type.h"
#include "polyhedral_exploration/core/frame_memory.h"
#include "polyhedral_exploration/core/scan_grid.h"

namespace polyhedral_exploration {

// An integer point in pixel coordinates (column, row).
struct PixelPoint {
  int32_t x = 0;
  int32_t y = 0;
};

// Twice the signed area of triangle abc in pixel coordinates; > 0 when counter-clockwise in the
// sense of this mesh. Exact.
inline int64_t orient2d(PixelPoint a, PixelPoint b, PixelPoint c) {
  return static_cast<int64_t>(b.x - a.x) * (c.y - a.y) -
         static_cast<int64_t>(b.y - a.y) * (c.x - a.x);
}

struct GridTypingConfig {
  // Degrees. A face of measured points whose normal makes more than this angle with the viewing
  // ray spans a depth discontinuity and is typed frontier-occlusion: the space behind it was not
  // seen. At 89 degrees, neighbouring pixels differ in depth by more than ~11% (a silhouette, not
  // a surface); 90 turns the occlusion type off.
  double occlusion_angle = 89.0;
  // Grazing faces count as frontier-occlusion only in a connected group (faces sharing vertices)
  // of at least this many: real silhouettes are long, flying pixels and quantization steps make
  // specks that would only fragment the type regions.
  int occlusion_min_faces = 40;

  void validate() const;
};

// A list of at most N ints stored inline (no allocation; ring walks are the reduction's hot path).
template <int N>
class FixedIntList {
 public:
  void clear() { size_ = 0; }
  bool full() const { return size_ == N; }
  void push_back(int32_t x) { items_[size_++] = x; }  // caller checks full()
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  int32_t operator[](int i) const { return items_[i]; }
  int32_t front() const { return items_[0]; }
  int32_t back() const { return items_[size_ - 1]; }
  const int32_t* begin() const { return items_; }
  const int32_t* end() const { return items_ + size_; }

 private:
  int32_t items_[N];
  int size_ = 0;
};

// The ordered one-ring of a vertex, counter-clockwise around it. For an interior vertex the ring
// is closed: faces[j] = (v, vertices[j], vertices[j+1 mod k]). For a vertex on the grid border it
// is open: vertices has one more entry than faces and faces[j] = (v, vertices[j], vertices[j+1]);
// vertices.front() and vertices.back() are its neighbours along the border.
// Rings longer than kCapacity faces are not gathered (overflow = true); such a vertex is left in
// place until removals around it shrink its ring.
struct VertexRing {
  static constexpr int kCapacity = 128;
  bool closed = true;
  bool overflow = false;
  FixedIntList<kCapacity + 1> vertices;
  FixedIntList<kCapacity> faces;
};

// A face to create when a vertex is removed: three positions in the vertex's ring
// (VertexRing::vertices), counter-clockwise, and its type.
struct HoleFace {
  std::array<int32_t, 3> ring_positions;
  FaceType type;
};

// Calls visit(sample) for every full-resolution face sample (see GridMesh::originalFaceType) in
// the counter-clockwise pixel triangle abc of a grid `width` pixels wide. A sample on an edge
// belongs to exactly one of the two triangles sharing that edge (a top-left rule), so the faces
// of a mesh partition the samples.
template <class Visit>
void forEachFaceSample(PixelPoint a, PixelPoint b, PixelPoint c, int width, Visit visit);

class GridMesh {
 public:
  // Thesis 3.4.2-3.4.3: every pixel is joined to its right, down and down-right neighbours, two
  // faces per pixel cell. A face is frontier-far if any of its vertices is a missing-data point,
  // frontier-occlusion if it is seen at a grazing angle (config), else obstacle. Takes the grid's
  // points by move.
  static GridMesh triangulate(ScanGrid&& grid, const GridTypingConfig& config);

  int width() const { return width_; }
  int height() const { return height_; }
  // Grid pixel (col, row) is pixel (col + column_offset(), row + row_offset()) of the image.
  int column_offset() const { return column_offset_; }
  int row_offset() const { return row_offset_; }
  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }

  // Vertex slots are the grid pixels; removed vertices stay allocated.
  int vertexSlots() const { return width_ * height_; }
  int vertexCount() const { return live_vertices_; }
  bool vertexAlive(int v) const { return (vertices_[v].flags & kRemoved) == 0; }
  const Eigen::Vector3f& point(int v) const { return vertices_[v].point; }
  PixelPoint pixel(int v) const { return PixelPoint{v % width_, v / width_}; }
  bool isMissing(int v) const { return (vertices_[v].flags & kMissing) != 0; }
  // Neither missing nor filled by interpolation: the pixel's depth was measured.
  bool isMeasured(int v) const { return (vertices_[v].flags & (kMissing | kFilled)) == 0; }
  bool isBorder(int v) const { return (vertices_[v].flags & kBorder) != 0; }
  bool isCorner(int v) const { return (vertices_[v].flags & kCorner) != 0; }

  // Face slots; a slot is free after its face was removed.
  int faceSlots() const { return static_cast<int>(faces_.size()); }
  int faceCount() const { return live_faces_; }
  bool faceAlive(int f) const { return faces_[f].vertices[0] >= 0; }
  const std::array<int32_t, 3>& faceVertices(int f) const { return faces_[f].vertices; }
  // Neighbour across the edge opposite vertex i of face f; -1 on the grid border.
  const std::array<int32_t, 3>& faceNeighbors(int f) const { return faces_[f].neighbors; }
  FaceType faceType(int f) const { return faces_[f].type; }

  // Cache hints for a sweep that will visit vertex v soon, in three stages so that each stage's
  // address is already cached when it is read: the vertex record, then its face, then the faces
  // around that face.
  void prefetchVertex(int v) const { __builtin_prefetch(&vertices_[v]); }
  void prefetchVertexFace(int v) const {
    const int f = vertices_[v].face;
    if (f >= 0) __builtin_prefetch(&faces_[f]);
  }
  void prefetchFaceNeighbours(int v) const {
    const int f = vertices_[v].face;
    if (f < 0) return;
    for (int n : faces_[f].neighbors) {
      if (n >= 0) __builtin_prefetch(&faces_[n]);
    }
  }

  // Fills `ring` with the one-ring of live vertex v.
  void ring(int v, VertexRing* ring) const;

  // Moves vertex v along its pixel's ray to optical-axis depth depth_m (pixel-space geometry, and
  // so the mesh's planarity, is unchanged).
  void setVertexDepth(int v, double depth_m) {
    const PixelPoint p = pixel(v);
    vertices_[v].point = intrinsics_.pointAtDepth(p.x + column_offset_, p.y + row_offset_, depth_m);
  }

  // Removes vertex v and fills its hole with `faces` (which must triangulate the hole: the closed
  // ring polygon, or for a border vertex the open ring closed by the border chord). `ring` must be
  // the current ring of v.
  void removeVertex(int v, const VertexRing& ring, const std::vector<HoleFace>& faces);

  // The quadrilateral around the edge face f shares with its neighbour across the edge opposite
  // its vertex i: f = (a, b, c) and the neighbour g = (d, c, b), both counter-clockwise. `convex`:
  // strictly convex in pixel space, so that the edge can flip to a-d; false without a neighbour.
  struct EdgeQuad {
    int32_t a = -1, b = -1, c = -1, d = -1;
    int32_t neighbour = -1;       // g
    int32_t neighbour_edge = -1;  // the edge of g opposite d
    bool convex = false;
  };
  EdgeQuad edgeQuad(int f, int i) const;

  // Flips that edge: (a, b, c) becomes (a, b, d) in slot f and (d, c, b) becomes (a, d, c) in the
  // neighbour's slot, each keeping its slot's type. Returns false, changing nothing, unless the
  // quadrilateral is convex (a flip would fold the mesh).
  bool flipEdge(int f, int i);

  // Replaces every face by `faces` (counter-clockwise in pixel space, tiling the pixel rectangle)
  // of the given types, and rebuilds the neighbour links; vertices no face uses are removed. The
  // reference types of the full-resolution faces stay as they are. For bulk surgery such as
  // coarsenFlatBlocks; checkConsistency verifies the tiling.
  void retile(const std::vector<std::array<int32_t, 3>>& faces, const std::vector<FaceType>& types);

  // Full structural check for tests: adjacency symmetric, faces counter-clockwise, vertex faces
  // incident, and the faces tile the pixel rectangle. Empty when consistent, else the first defect.
  std::string checkConsistency() const;

  // The full-resolution faces, two per pixel cell, are the reference for type agreement: face
  // 2 * cell is the lower one (col, row)-(col+1, row+1)-(col, row+1), 2 * cell + 1 the upper one
  // (col, row)-(col+1, row)-(col+1, row+1), cell = row * (width - 1) + col. Each is sampled at its
  // centroid.
  int originalFaceCount() const { return static_cast<int>(original_face_types_.size()); }
  FaceType originalFaceType(int sample) const {
    return static_cast<FaceType>(original_face_types_[sample]);
  }

 private:
  enum VertexFlag : uint8_t { kMissing = 1, kBorder = 2, kCorner = 4, kRemoved = 8, kFilled = 16 };

  // Everything a ring walk reads about a face in one 32-byte record (two per cache line): the
  // reduction visits faces in data-dependent order, so it is memory-latency bound.
  struct alignas(32) Face {
    std::array<int32_t, 3> vertices;   // counter-clockwise in pixel space; vertices[0] < 0: free
    std::array<int32_t, 3> neighbors;  // across the edge opposite vertices[i]; -1 on the border
    FaceType type;
  };
  struct Vertex {
    Eigen::Vector3f point;  // camera optical frame, metres
    int32_t face;           // one live incident face
    uint8_t flags;
  };

  int allocateFace();
  void dropSmallOcclusionGroups(int min_faces);

  int width_ = 0;
  int height_ = 0;
  int column_offset_ = 0;
  int row_offset_ = 0;
  PinholeIntrinsics intrinsics_;
  FrameBuffer<Vertex> vertices_;
  FrameBuffer<Face> faces_;
  std::vector<uint8_t> original_face_types_;
  std::vector<int32_t> free_faces_;
  int live_vertices_ = 0;
  int live_faces_ = 0;

  // Scratch for removeVertex (no allocation once warm).
  std::vector<int32_t> outer_faces_;
  std::vector<int32_t> new_faces_;
  // (ring position i, j) -> new face slot holding directed edge i->j; entries are reset after use.
  std::vector<int32_t> edge_face_ =
      std::vector<int32_t>((VertexRing::kCapacity + 1) * (VertexRing::kCapacity + 1), -1);
};

// ---------------------------------------------------------------------------------------------
template <class Visit>
void forEachFaceSample(PixelPoint a, PixelPoint b, PixelPoint c, int width, Visit visit) {
  if (orient2d(a, b, c) <= 0) return;
  // Samples are face centroids; in coordinates scaled by 3 they are integers: the lower face of
  // cell (col, row) at (3 col + 1, 3 row + 2), the upper one at (3 col + 2, 3 row + 1).
  const PixelPoint a3{3 * a.x, 3 * a.y}, b3{3 * b.x, 3 * b.y}, c3{3 * c.x, 3 * c.y};
  // The edge a->b owns the samples on it when it runs down, or left along a row.
  auto owns = [](PixelPoint from, PixelPoint to) {
    return from.y < to.y || (from.y == to.y && from.x > to.x);
  };
  const bool own_ab = owns(a3, b3), own_bc = owns(b3, c3), own_ca = owns(c3, a3);
  auto inside = [&](PixelPoint p) {
    const int64_t w_ab = orient2d(a3, b3, p), w_bc = orient2d(b3, c3, p),
                  w_ca = orient2d(c3, a3, p);
    return (w_ab > 0 || (w_ab == 0 && own_ab)) && (w_bc > 0 || (w_bc == 0 && own_bc)) &&
           (w_ca > 0 || (w_ca == 0 && own_ca));
  };
  const int col_begin = std::min({a.x, b.x, c.x}), col_end = std::max({a.x, b.x, c.x});
  const int row_begin = std::min({a.y, b.y, c.y}), row_end = std::max({a.y, b.y, c.y});
  for (int row = row_begin; row < row_end; ++row) {
    for (int col = col_begin; col < col_end; ++col) {
      const int cell = row * (width - 1) + col;
      if (inside(PixelPoint{3 * col + 1, 3 * row + 2})) visit(2 * cell);
      if (inside(PixelPoint{3 * col + 2, 3 * row + 1})) visit(2 * cell + 1);
    }
  }
}

}  // namespace polyhedral_exploration
