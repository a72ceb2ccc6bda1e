// The grid mesh's reducer (reduceGridMesh, mesh_reduction.cpp): vertices removed in the order of
// their contribution values, by bands or exactly, swept tile by tile (grid_reducer_order.cpp), each
// removal re-triangulating the vertex's hole under the type rules and the type-change budget
// (grid_reducer_removal.cpp).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

#include "polyhedral_exploration/core/frame_memory.h"
#include "polyhedral_exploration/core/hole_triangulation.h"
#include "polyhedral_exploration/core/indexed_min_heap.h"
#include "polyhedral_exploration/core/mesh_reduction.h"
#include "polyhedral_exploration/core/vertex_quadric.h"

namespace polyhedral_exploration {
namespace grid_reduction {

// Contribution values at or below this (metres; a micrometre, far below any depth sensor's
// resolution) are ties: about a third of a Kinect frame's vertices (the plane of re-projected
// missing data, flat runs of quantized depth) start exactly at zero. They form band 0 and are
// always swept in passes: popping them in heap order would jump around the image, and sweeping
// neighbour after neighbour would grow fans of hundreds of vertices.
constexpr double kNegligibleValue = 1e-6;
constexpr int kMaxBands = 4096;
// Sweeps work in tiles of 2^kTileShift pixels square: 32 x 32 pixels is about 100 KB of mesh,
// which stays in a core's L2 cache while all passes of a band run over the tile.
constexpr int kTileShift = 5;
constexpr int kNotFiled = -1;         // locked, refused until its ring changes, or removed
constexpr int kOverLimit = -2;        // above the limit: stays, unless its ring changes
constexpr int kHeapBand = kMaxBands;  // exact order: filed in the heap
// Budget pacing (ReductionConfig::pace_type_budget): share of the type-change budget allowed
// before any progress towards the face target, and the value (metres) beyond which a deferred
// removal is not deferred again (no geometric value comes near it: pacing then ends for it).
constexpr double kPaceSlack = 0.05;
constexpr double kMaxDeferredValue = 1.0;

enum class VertexRole { kLocked, kInterior, kBorder, kTypeBoundary };

// What removing a vertex involves, read off its ring.
struct VertexClass {
  VertexRole role = VertexRole::kLocked;
  int curve_begin = -1;  // kTypeBoundary: ring positions of the two curve neighbours; the faces
  int curve_end = -1;    // from curve_begin to curve_end (counter-clockwise) have one type
};

class Reducer {
 public:
  Reducer(GridMesh* mesh, const ReductionConfig& config)
      : mesh_(*mesh),
        config_(config),
        method_(config.contributionMethod()),
        exact_(config.value_band <= 0.0),
        tie_value_(std::min(kNegligibleValue, config.limit)),
        log_band_(std::log1p(std::max(config.value_band, 1e-9))),
        heap_(exact_ ? mesh->vertexSlots() : 0),
        buckets_(exact_ ? 1 : kMaxBands),
        state_(mesh->vertexSlots()),
        current_type_(mesh->originalFaceCount()) {
    for (int s = 0; s < mesh_.originalFaceCount(); ++s) {
      current_type_[s] = static_cast<uint8_t>(mesh_.originalFaceType(s));
    }
    if (method_ == ContributionMethod::kQuadric) initialiseQuadrics(config.far_frontier_weight);
    type_change_budget_ = static_cast<long>(config.max_type_change * mesh_.originalFaceCount());
    pace_ = config.pace_type_budget && config.target_faces > 0 && type_change_budget_ > 0 &&
            mesh_.faceCount() > config.target_faces;
    faces_at_start_ = mesh_.faceCount();
  }

  ReductionReport run();

 private:
  // Every vertex starts with the planes of its faces, a third of each face's area; a frontier-far
  // face's squared distances count far_frontier_weight times (its area counts in full, so the RMS
  // distances of a vertex with far faces only scale by the weight's root).
  void initialiseQuadrics(double far_frontier_weight);

  // Quadric error (RMS distance, m) of collapsing v onto ring vertex w.
  float collapseError(int v, int w) const {
    return quadrics_[v].rmsDistance(mesh_.point(w) - mesh_.point(v));
  }

  // Lowest quadric error (RMS distance, m) of collapsing v onto one of the given ring vertices;
  // *best receives the ring position.
  float lowestCollapseError(int v, const FixedIntList<VertexRing::kCapacity + 1>& ring_vertices,
                            int* best);

  bool targetReached() const {
    return config_.target_faces > 0 && mesh_.faceCount() <= config_.target_faces;
  }

  bool stopped() {
    if (!report_.stop_reason.empty()) return true;
    if (targetReached()) report_.stop_reason = "target_faces";
    return !report_.stop_reason.empty();
  }

  // Band 0: ties (at most a micrometre, and not above the limit); band b >= 1: values from
  // kNegligibleValue * (1 + value_band)^(b - 1) up (band 1 also holds the values just above ties).
  int bandOf(double value) const {
    if (value <= tie_value_) return 0;
    if (exact_) return kHeapBand;
    if (value <= kNegligibleValue) return 1;
    const double band =
        1.0 + std::floor(fastLog(static_cast<float>(value / kNegligibleValue)) / log_band_);
    return static_cast<int>(std::min<double>(band, kMaxBands - 1));
  }
  // Natural logarithm of x >= 1 to within 0.0053, monotone (bands only need monotone and about
  // geometric): the exponent bits plus a quadratic in the mantissa bits.
  static float fastLog(float x) {
    uint32_t bits;
    std::memcpy(&bits, &x, sizeof(bits));
    const float exponent = static_cast<float>(static_cast<int>(bits >> 23) - 127);
    const float m = static_cast<float>(bits & 0x7fffff) / 8388608.0f;  // x = 2^e (1 + m)
    return 0.69314718f * (exponent + m * (1.3465557f - 0.3465557f * m));
  }
  double bandLowerBound(int band) const {
    if (band == 0) return 0.0;
    if (band == 1) return tie_value_;
    return kNegligibleValue * std::exp((band - 1) * log_band_);
  }

  // Files vertex v under its current contribution value: in a band's bucket or in the heap.
  void file(int v, double contribution_value);

  void unfile(int v) {
    if (state_[v].band == kHeapBand) heap_.erase(v);
    state_[v].band = kNotFiled;
  }

  void fileAll();

  void reevaluate(int w) {
    if (!mesh_.vertexAlive(w)) return;
    mesh_.ring(w, &ring_);
    const VertexClass cls = classify(w, ring_);
    if (cls.role == VertexRole::kLocked) {
      unfile(w);
      return;
    }
    file(w, value(w, ring_, cls));
  }

  // Exact order: the lowest vertex of the heap; its ring is re-evaluated at once.
  void removeLowestFromHeap();

  // Banded order: sweep the lowest non-empty band.
  void removeNextBand();

  int tileOf(int v) const {
    const PixelPoint p = mesh_.pixel(v);
    return (p.y >> kTileShift) * tiles_per_row_ + (p.x >> kTileShift);
  }

  // All vertices of one band, tile by tile: every pass of the band inside a tile runs while the
  // tile's part of the mesh is cached, then the next tile. Vertices filed into the band for a tile
  // already done wait in the bucket for another round.
  void removeBand(int band);

  // One pass over the band's vertices of the current tile in vertex-id order: an independent set.
  // A vertex whose ring changed in this pass waits for the next one. Touched vertices are
  // re-evaluated once, as soon as the sweep is two grid rows past them (later removals rarely
  // reach that far back, and their faces are still cached).
  void removeTilePass(int band);

  // Marks w's ring as changed. A vertex of the band and tile being swept is re-evaluated lazily,
  // when the next pass reaches it (it is on that pass's list); any other is re-evaluated soon after
  // the sweep has passed it.
  void touch(int w) {
    state_[w].touched_pass = pass_;
    if (state_[w].dirty) return;
    state_[w].dirty = 1;
    if (state_[w].band != processing_band_ || tileOf(w) != current_tile_)
      touched_list_.push_back(w);
  }

  void settle(int w) {
    if (!state_[w].dirty) return;
    state_[w].dirty = 0;
    reevaluate(w);
  }

  double lowestRemainingValue() const {
    double lowest = std::numeric_limits<double>::infinity();
    for (int v = 0; v < mesh_.vertexSlots(); ++v) {
      if (state_[v].band != kNotFiled && mesh_.vertexAlive(v))
        lowest = std::min<double>(lowest, state_[v].value);
    }
    return lowest;
  }

  VertexClass classify(int v, const VertexRing& ring) const;

  double value(int v, const VertexRing& ring, const VertexClass& cls);

  // Appends the triangulation of ring positions `positions` (a counter-clockwise polygon) as
  // faces of `type`. Preferred: a fan from polygon vertex `apex` (a half-edge collapse of the
  // removed vertex onto it), else ear clipping. False if the polygon has no valid triangulation.
  bool triangulate(const std::vector<int>& positions, FaceType type, int apex);

  // Ring position of the neighbour to collapse v onto. Quadric method: the valid fan of least
  // quadric error. Otherwise: among the valid fans, the one whose new surface passes closest to v's
  // point (along v's viewing ray, in its pixel's new face).
  int bestCollapseTarget(int v);

  int leastQuadricErrorTarget(int v);

  bool fanIsValid(int apex, int n) const {
    for (int step = 1; step + 1 < n; ++step) {
      if (orient2d(polygon_pixels_[apex], polygon_pixels_[(apex + step) % n],
                   polygon_pixels_[(apex + step + 1) % n]) <= 0) {
        return false;
      }
    }
    return true;
  }

  // Ring position of the neighbour nearest to v in 3D: collapsing onto it moves the surface least.
  int nearestRingVertex(int v) const;

  // Ring positions from `begin` to `end` inclusive, counter-clockwise around a closed ring of k.
  static void arc(int begin, int end, int k, std::vector<int>* positions) {
    positions->clear();
    for (int p = begin;; p = (p + 1) % k) {
      positions->push_back(p);
      if (p == end) break;
    }
  }

  // How the number of full-resolution faces with a changed type moves when the samples in the
  // swept triangle abc switch between the two region types; applied when `commit`.
  long typeChangeDelta(PixelPoint a, PixelPoint b, PixelPoint c, FaceType type_one,
                       FaceType type_two, bool commit);

  // Share of the way from the mesh the queue started with to the face target, in [0, 1], in
  // logarithms of the face count.
  double progressToTarget() const {
    const double span = std::log(static_cast<double>(faces_at_start_) / config_.target_faces);
    const double done = std::log(static_cast<double>(faces_at_start_) / mesh_.faceCount());
    return std::clamp(done / std::max(span, 1e-9), 0.0, 1.0);
  }

  // Budget pacing: a type-boundary removal that would change `delta` > 0 samples is put off
  // (re-filed at a higher value; true) if the type-change cost has risen since v was filed, or if
  // it would spend the budget ahead of the progress towards the face target. In the second case
  // the cost per sample rises just enough to put this removal into the next band, so that from
  // now on removals that change many samples wait for higher values and the budget goes to those
  // that change few. A removal valued beyond kMaxDeferredValue is not put off again.
  bool deferTypeChange(int v, long delta);

  // Removes v and re-triangulates its hole; false (v stays) when the hole cannot be filled
  // validly or the type-change budget would be exceeded.
  bool removeVertex(int v);

  GridMesh& mesh_;
  const ReductionConfig config_;
  const ContributionMethod method_;
  const bool exact_;
  const double tie_value_;
  const double log_band_;
  IndexedMinHeap heap_;                    // exact order, values above negligible
  std::vector<std::vector<int>> buckets_;  // band -> vertices (band 0: negligible values)
  // Per-vertex scheduling state in one record: the sweeps visit vertices in data-dependent order,
  // and separate arrays would cost a cache miss each.
  struct VertexState {
    float value = 0.0f;         // contribution value when filed, metres
    int32_t band = kNotFiled;   // band the vertex is filed in, kHeapBand or kNotFiled
    uint32_t touched_pass = 0;  // pass in which its ring last changed
    uint32_t dirty = 0;         // 1 while a touched vertex awaits re-evaluation
  };
  FrameBuffer<VertexState> state_;
  std::vector<int> band_list_, pass_list_, tile_next_, touched_list_;
  std::vector<uint64_t> keys_;  // (tile, vertex) of a band, sorted
  uint32_t pass_ = 0;
  int current_band_ = 0;      // lowest band not yet exhausted (banded order)
  int processing_band_ = -1;  // band being swept, and its tile
  int current_tile_ = -1;
  const int tiles_per_row_ = (mesh_.width() + (1 << kTileShift) - 1) >> kTileShift;
  std::vector<uint8_t> current_type_;    // type of the face now covering each full-res sample
  FrameBuffer<VertexQuadric> quadrics_;  // quadric method only
  float offset_x_[VertexQuadric::kMaxOffsets], offset_y_[VertexQuadric::kMaxOffsets],
      offset_z_[VertexQuadric::kMaxOffsets];
  int collapse_apex_ = -1;  // ring position v collapsed onto, -1: ear clipped
  bool used_fan_ = false;
  long type_change_budget_ = 0;
  long type_changed_ = 0;
  double type_change_cost_ = config_.type_change_cost;  // metres per sample; pacing raises it
  bool pace_ = false;
  int faces_at_start_ = 0;
  ReductionReport report_;

  // Scratch, reused for every vertex.
  VertexRing ring_, removed_ring_;
  Eigen::Vector3f neighbour_points_[VertexRing::kCapacity + 1];
  std::vector<Eigen::Vector3f> polygon_points_;
  std::vector<PixelPoint> polygon_pixels_, ring_pixels_;
  std::vector<int> positions_a_, positions_b_;
  std::vector<std::array<int, 3>> triangles_;
  std::vector<HoleFace> hole_faces_;
  EarClipper clipper_;
};

}  // namespace grid_reduction
}  // namespace polyhedral_exploration
