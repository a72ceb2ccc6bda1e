#include "polyhedral_exploration/core/mesh_reduction.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/flat_block_coarsening.h"
#include "polyhedral_exploration/core/frame_memory.h"
#include "polyhedral_exploration/core/hole_triangulation.h"
#include "polyhedral_exploration/core/indexed_min_heap.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/core/vertex_quadric.h"

namespace polyhedral_exploration {

void ReductionConfig::validate() const {
  if (method < 0 || method > 3) {
    throw std::invalid_argument("method is " + std::to_string(method) +
                                "; allowed: 0 (LSQ), 1 (centroid), 2 (plane) or 3 (quadric)");
  }
  if (std::isnan(limit) || limit < 0.0) {
    throw std::invalid_argument("limit must be >= 0 metres (infinity for none)");
  }
  requireInRange("target_faces", target_faces, closedRange(0, 1e8));
  requireInRange("type_change_cost", type_change_cost, closedRange(0.0, 1.0), "m");
  requireInRange("far_frontier_weight", far_frontier_weight, closedRange(0.0, 1.0));
  requireInRange("flat_block_tolerance", flat_block_tolerance, closedRange(0.0, 1.0), "m");
  requireInRange("max_type_change", max_type_change, closedRange(0.0, 1.0));
  // 0, or wide enough that the 4096 bands reach far beyond any contribution value.
  if (!(value_band == 0.0 || (value_band >= 0.01 && value_band <= 10.0))) {
    throw std::invalid_argument("value_band must be 0 (exact order) or in [0.01, 10]");
  }
}

namespace {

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

  ReductionReport run() {
    fileAll();
    while (!stopped()) {
      if (!buckets_[0].empty()) {
        removeBand(0);
      } else if (exact_) {
        removeLowestFromHeap();
      } else {
        removeNextBand();
      }
    }
    for (int v = 0; v < mesh_.vertexSlots(); ++v) settle(v);  // values left stale by a stop
    report_.vertices_after = mesh_.vertexCount();
    report_.faces_after = mesh_.faceCount();
    report_.type_changed_samples = type_changed_;
    report_.type_change_cost = type_change_cost_;
    report_.type_agreement =
        1.0 - static_cast<double>(type_changed_) / std::max(1, mesh_.originalFaceCount());
    report_.stop_value = lowestRemainingValue();
    if (report_.stop_reason == "exhausted" && report_.budget_refused > 0) {
      report_.stop_reason = "type_budget";
    }
    return report_;
  }

 private:
  // Every vertex starts with the planes of its faces, a third of each face's area; a frontier-far
  // face's squared distances count far_frontier_weight times (its area counts in full, so the RMS
  // distances of a vertex with far faces only scale by the weight's root).
  void initialiseQuadrics(double far_frontier_weight) {
    quadrics_.assign(mesh_.vertexSlots(), VertexQuadric());
    const float far_scale = static_cast<float>(std::sqrt(far_frontier_weight));
    for (int f = 0; f < mesh_.faceSlots(); ++f) {
      if (!mesh_.faceAlive(f)) continue;
      const auto& fv = mesh_.faceVertices(f);
      const Eigen::Vector3f normal =
          (mesh_.point(fv[1]) - mesh_.point(fv[0])).cross(mesh_.point(fv[2]) - mesh_.point(fv[0]));
      const float twice_area = normal.norm();
      if (!(twice_area > 0.0f)) continue;
      const float scale = mesh_.faceType(f) == FaceType::kFrontierFar ? far_scale : 1.0f;
      const Eigen::Vector3f weighted_normal = normal / twice_area * scale;
      for (int v : fv) quadrics_[v].addPlaneThroughCentre(weighted_normal, twice_area / 6.0f);
    }
  }

  // Quadric error (RMS distance, m) of collapsing v onto ring vertex w.
  float collapseError(int v, int w) const {
    return quadrics_[v].rmsDistance(mesh_.point(w) - mesh_.point(v));
  }

  // Lowest quadric error (RMS distance, m) of collapsing v onto one of the given ring vertices;
  // *best receives the ring position.
  float lowestCollapseError(int v, const FixedIntList<VertexRing::kCapacity + 1>& ring_vertices,
                            int* best) {
    const Eigen::Vector3f& p = mesh_.point(v);
    const int n = ring_vertices.size();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3f& q = mesh_.point(ring_vertices[i]);
      offset_x_[i] = q.x() - p.x();
      offset_y_[i] = q.y() - p.y();
      offset_z_[i] = q.z() - p.z();
    }
    const VertexQuadric& quadric = quadrics_[v];
    return quadric.rms(quadric.lowestError(offset_x_, offset_y_, offset_z_, n, best));
  }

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
  void file(int v, double contribution_value) {
    state_[v].value = static_cast<float>(contribution_value);
    int band = bandOf(contribution_value);
    if (band == kHeapBand) {
      heap_.set(v, state_[v].value);
      state_[v].band = kHeapBand;
      return;
    }
    if (state_[v].band == kHeapBand) heap_.erase(v);
    band = std::max(band, std::min(current_band_, kMaxBands - 1));  // overdue: this band
    if (state_[v].band != band) {
      state_[v].band = band;
      if (band == processing_band_ && tileOf(v) == current_tile_) {
        tile_next_.push_back(v);  // the tile being swept takes it in its next pass
      } else {
        buckets_[band].push_back(v);
      }
    }
  }

  void unfile(int v) {
    if (state_[v].band == kHeapBand) heap_.erase(v);
    state_[v].band = kNotFiled;
  }

  void fileAll() {
    std::vector<std::pair<int, float>> heap_items;
    for (int v = 0; v < mesh_.vertexSlots(); ++v) {
      if (!mesh_.vertexAlive(v)) continue;
      mesh_.ring(v, &ring_);
      const VertexClass cls = classify(v, ring_);
      if (cls.role == VertexRole::kLocked) continue;
      const double x = value(v, ring_, cls);
      state_[v].value = static_cast<float>(x);
      if (bandOf(x) == kHeapBand) {  // built at once in O(n) below
        state_[v].band = kHeapBand;
        heap_items.emplace_back(v, state_[v].value);
      } else {
        file(v, x);
      }
    }
    if (exact_) heap_.assign(heap_items);
  }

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
  void removeLowestFromHeap() {
    if (heap_.empty()) {
      report_.stop_reason = "exhausted";
      return;
    }
    if (heap_.topKey() > config_.limit) {
      report_.stop_reason = "limit";
      return;
    }
    const int v = heap_.top();
    heap_.pop();
    state_[v].band = kNotFiled;
    if (removeVertex(v)) {
      for (int w : removed_ring_.vertices) reevaluate(w);
    }
  }

  // Banded order: sweep the lowest non-empty band.
  void removeNextBand() {
    while (current_band_ < kMaxBands && buckets_[current_band_].empty()) ++current_band_;
    if (current_band_ >= kMaxBands) {
      report_.stop_reason = "exhausted";
      return;
    }
    if (bandLowerBound(current_band_) > config_.limit) {
      report_.stop_reason = "limit";
      return;
    }
    removeBand(current_band_);
  }

  int tileOf(int v) const {
    const PixelPoint p = mesh_.pixel(v);
    return (p.y >> kTileShift) * tiles_per_row_ + (p.x >> kTileShift);
  }

  // All vertices of one band, tile by tile: every pass of the band inside a tile runs while the
  // tile's part of the mesh is cached, then the next tile. Vertices filed into the band for a tile
  // already done wait in the bucket for another round.
  void removeBand(int band) {
    band_list_.swap(buckets_[band]);
    buckets_[band].clear();
    keys_.clear();
    for (int v : band_list_) keys_.push_back((static_cast<uint64_t>(tileOf(v)) << 32) | v);
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    processing_band_ = band;
    for (size_t begin = 0; begin < keys_.size() && !stopped();) {
      size_t end = begin;
      while (end < keys_.size() && (keys_[end] >> 32) == (keys_[begin] >> 32)) ++end;
      current_tile_ = static_cast<int>(keys_[begin] >> 32);
      pass_list_.clear();
      for (size_t i = begin; i < end; ++i)
        pass_list_.push_back(static_cast<int>(keys_[i] & 0xffffffffu));
      while (!pass_list_.empty() && !stopped()) removeTilePass(band);
      begin = end;
    }
    current_tile_ = -1;
    processing_band_ = -1;
  }

  // One pass over the band's vertices of the current tile in vertex-id order: an independent set.
  // A vertex whose ring changed in this pass waits for the next one. Touched vertices are
  // re-evaluated once, as soon as the sweep is two grid rows past them (later removals rarely
  // reach that far back, and their faces are still cached).
  void removeTilePass(int band) {
    ++report_.passes;
    ++pass_;
    std::sort(pass_list_.begin(), pass_list_.end());
    pass_list_.erase(std::unique(pass_list_.begin(), pass_list_.end()), pass_list_.end());
    const int lag = 2 * mesh_.width() + 2;
    size_t settled = 0;  // touched_list_[0, settled) is re-evaluated
    const size_t n = pass_list_.size();
    for (size_t i = 0; i < n; ++i) {
      if (i + 16 < n) {
        mesh_.prefetchVertex(pass_list_[i + 16]);
        __builtin_prefetch(&state_[pass_list_[i + 16]]);
      }
      if (i + 8 < n) mesh_.prefetchVertexFace(pass_list_[i + 8]);
      if (i + 4 < n) mesh_.prefetchFaceNeighbours(pass_list_[i + 4]);
      const int v = pass_list_[i];
      while (settled < touched_list_.size() && touched_list_[settled] < v - lag) {
        settle(touched_list_[settled++]);
      }
      if (state_[v].band != band || !mesh_.vertexAlive(v)) continue;  // re-filed elsewhere, or gone
      if (state_[v].touched_pass == pass_ || targetReached()) {
        tile_next_.push_back(v);
        continue;
      }
      if (state_[v].dirty) {  // touched in an earlier pass of this tile: evaluate now, once
        state_[v].dirty = 0;
        reevaluate(v);
        if (state_[v].band != band) continue;  // moved to another band
      }
      if (state_[v].value > config_.limit) {  // only in the band holding the limit
        state_[v].band = kOverLimit;
        continue;
      }
      state_[v].band = kNotFiled;
      if (removeVertex(v)) {
        for (int w : removed_ring_.vertices) touch(w);
      }
    }
    while (settled < touched_list_.size()) settle(touched_list_[settled++]);
    touched_list_.clear();
    pass_list_.swap(tile_next_);
    tile_next_.clear();
  }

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

  VertexClass classify(int v, const VertexRing& ring) const {
    VertexClass result;
    if (mesh_.isCorner(v) || ring.overflow) return result;
    const int k = static_cast<int>(ring.faces.size());
    const FaceType first = mesh_.faceType(ring.faces[0]);
    if (!ring.closed) {
      for (int j = 1; j < k; ++j) {
        if (mesh_.faceType(ring.faces[j]) != first) return result;  // a type curve meets the border
      }
      result.role = VertexRole::kBorder;
      return result;
    }
    int changes = 0;
    FaceType previous = mesh_.faceType(ring.faces[k - 1]);
    for (int j = 0; j < k; ++j) {
      // Faces j-1 and j share the edge (v, ring.vertices[j]).
      const FaceType type = mesh_.faceType(ring.faces[j]);
      if (type != previous) {
        if (changes == 0) result.curve_begin = j;
        if (changes == 1) result.curve_end = j;
        ++changes;
      }
      previous = type;
    }
    if (changes == 0) {
      result.role = VertexRole::kInterior;
    } else if (changes == 2) {
      result.role = VertexRole::kTypeBoundary;
    }
    return result;  // more changes: a junction of type regions, locked
  }

  double value(int v, const VertexRing& ring, const VertexClass& cls) {
    switch (cls.role) {
      case VertexRole::kInterior: {
        if (method_ == ContributionMethod::kQuadric) {
          int best;
          return lowestCollapseError(v, ring.vertices, &best);
        }
        // A ring wholly on the plane of re-projected missing data fits it exactly (LSQ, plane).
        bool all_missing = method_ != ContributionMethod::kCentroid && mesh_.isMissing(v);
        const int n = ring.vertices.size();
        for (int i = 0; i < n; ++i) {
          const int w = ring.vertices[i];
          neighbour_points_[i] = mesh_.point(w);
          all_missing = all_missing && mesh_.isMissing(w);
        }
        if (all_missing) return 0.0;
        return contribution(method_, mesh_.point(v), neighbour_points_, n);
      }
      case VertexRole::kBorder: {
        const double relevance = curveRelevance(mesh_.point(ring.vertices.front()), mesh_.point(v),
                                                mesh_.point(ring.vertices.back()));
        if (method_ != ContributionMethod::kQuadric) return relevance;
        // The collapse also moves the surface next to the curve.
        int best;
        return std::max<double>(relevance, lowestCollapseError(v, ring.vertices, &best));
      }
      case VertexRole::kTypeBoundary: {
        const int a = ring.vertices[cls.curve_begin], b = ring.vertices[cls.curve_end];
        double relevance = curveRelevance(mesh_.point(a), mesh_.point(v), mesh_.point(b));
        if (type_change_cost_ > 0.0) {  // samples the removal moves across the boundary
          const long delta = typeChangeDelta(mesh_.pixel(v), mesh_.pixel(a), mesh_.pixel(b),
                                             mesh_.faceType(ring.faces[cls.curve_begin]),
                                             mesh_.faceType(ring.faces[cls.curve_end]), false);
          relevance = std::max(relevance, type_change_cost_ * std::max(0L, delta));
        }
        if (method_ != ContributionMethod::kQuadric) return relevance;
        return std::max<double>(relevance, std::min(collapseError(v, a), collapseError(v, b)));
      }
      case VertexRole::kLocked:
        break;
    }
    return std::numeric_limits<double>::infinity();
  }

  // Appends the triangulation of ring positions `positions` (a counter-clockwise polygon) as
  // faces of `type`. Preferred: a fan from polygon vertex `apex` (a half-edge collapse of the
  // removed vertex onto it), else ear clipping. False if the polygon has no valid triangulation.
  bool triangulate(const std::vector<int>& positions, FaceType type, int apex) {
    const int n = static_cast<int>(positions.size());
    polygon_pixels_.clear();
    for (int p : positions) polygon_pixels_.push_back(mesh_.pixel(removed_ring_.vertices[p]));
    triangles_.clear();
    used_fan_ = fanTriangulate(polygon_pixels_.data(), n, apex, &triangles_);
    if (!used_fan_) {
      polygon_points_.clear();
      for (int p : positions) polygon_points_.push_back(mesh_.point(removed_ring_.vertices[p]));
      if (!clipper_.triangulate(polygon_pixels_.data(), polygon_points_.data(), n, &triangles_)) {
        return false;
      }
    }
    for (const auto& t : triangles_) {
      hole_faces_.push_back(HoleFace{{positions[t[0]], positions[t[1]], positions[t[2]]}, type});
    }
    return true;
  }

  // Ring position of the neighbour to collapse v onto. Quadric method: the valid fan of least
  // quadric error. Otherwise: among the valid fans, the one whose new surface passes closest to v's
  // point (along v's viewing ray, in its pixel's new face).
  int bestCollapseTarget(int v) {
    if (method_ == ContributionMethod::kQuadric) return leastQuadricErrorTarget(v);
    const int n = removed_ring_.vertices.size();
    polygon_pixels_.clear();
    for (int w : removed_ring_.vertices) polygon_pixels_.push_back(mesh_.pixel(w));
    const PixelPoint pv = mesh_.pixel(v);
    const Eigen::Vector3f& p = mesh_.point(v);
    int best = -1;
    float best_error = std::numeric_limits<float>::infinity();
    for (int apex = 0; apex < n; ++apex) {
      float error = std::numeric_limits<float>::infinity();
      bool valid = true;
      for (int step = 1; step + 1 < n && valid; ++step) {
        const int i = (apex + step) % n, j = (apex + step + 1) % n;
        const PixelPoint a = polygon_pixels_[apex], b = polygon_pixels_[i], c = polygon_pixels_[j];
        if (orient2d(a, b, c) <= 0) {
          valid = false;
          break;
        }
        if (orient2d(a, b, pv) >= 0 && orient2d(b, c, pv) >= 0 && orient2d(c, a, pv) >= 0) {
          // Distance from v's point to the plane of the fan face over v's pixel.
          const Eigen::Vector3f& pa = mesh_.point(removed_ring_.vertices[apex]);
          const Eigen::Vector3f normal = (mesh_.point(removed_ring_.vertices[i]) - pa)
                                             .cross(mesh_.point(removed_ring_.vertices[j]) - pa);
          const float norm = normal.norm();
          error = norm > 0 ? std::abs(normal.dot(p - pa)) / norm : 0.0f;
        }
      }
      if (valid && error < best_error) {
        best_error = error;
        best = apex;
      }
    }
    return best >= 0 ? best : nearestRingVertex(v);
  }

  int leastQuadricErrorTarget(int v) {
    const int n = removed_ring_.vertices.size();
    polygon_pixels_.clear();
    for (int w : removed_ring_.vertices) polygon_pixels_.push_back(mesh_.pixel(w));
    // The fan onto the lowest-error neighbour is almost always valid: try it first.
    int lowest;
    lowestCollapseError(v, removed_ring_.vertices, &lowest);
    if (fanIsValid(lowest, n)) return lowest;
    int best = -1;
    float best_error = std::numeric_limits<float>::infinity();
    for (int apex = 0; apex < n; ++apex) {
      const float error = collapseError(v, removed_ring_.vertices[apex]);
      if (error >= best_error) continue;
      bool valid = true;
      for (int step = 1; step + 1 < n && valid; ++step) {
        valid = orient2d(polygon_pixels_[apex], polygon_pixels_[(apex + step) % n],
                         polygon_pixels_[(apex + step + 1) % n]) > 0;
      }
      if (valid) {
        best = apex;
        best_error = error;
      }
    }
    return best >= 0 ? best : nearestRingVertex(v);
  }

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
  int nearestRingVertex(int v) const {
    const Eigen::Vector3f& p = mesh_.point(v);
    int best = 0;
    float best_distance = std::numeric_limits<float>::infinity();
    for (int i = 0; i < removed_ring_.vertices.size(); ++i) {
      const float d = (mesh_.point(removed_ring_.vertices[i]) - p).squaredNorm();
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<int>(i);
      }
    }
    return best;
  }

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
                       FaceType type_two, bool commit) {
    long delta = 0;
    auto visit = [&](int sample) {
      const FaceType now = static_cast<FaceType>(current_type_[sample]);
      const FaceType next = now == type_one ? type_two : type_one;
      // Agreement is between the frontier and the obstacle region; frontier kinds may trade.
      const bool original = isFrontier(mesh_.originalFaceType(sample));
      delta += (isFrontier(next) != original) - (isFrontier(now) != original);
      if (commit) current_type_[sample] = static_cast<uint8_t>(next);
    };
    if (orient2d(a, b, c) > 0) {
      forEachFaceSample(a, b, c, mesh_.width(), visit);
    } else {
      forEachFaceSample(a, c, b, mesh_.width(), visit);
    }
    return delta;
  }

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
  bool deferTypeChange(int v, long delta) {
    const double filed = state_[v].value;
    if (filed >= kMaxDeferredValue) return false;
    // Just above v's band (1% beyond its upper edge: the band boundaries are approximate
    // logarithms; in the exact order, value_band 0, up by about 2%), and above the ties.
    const double next_value = filed * (1.0 + std::max(config_.value_band, 0.01)) * 1.01 + 1e-9;
    double deferred = type_change_cost_ * delta;
    if (deferred <= next_value) {
      const double allowed = type_change_budget_ * std::min(1.0, progressToTarget() + kPaceSlack);
      if (type_changed_ + delta <= allowed) return false;
      type_change_cost_ = std::max(type_change_cost_, next_value / delta);
      deferred = type_change_cost_ * delta;
    }
    ++report_.type_deferred;
    file(v, std::min(deferred, kMaxDeferredValue));
    return true;
  }

  // Removes v and re-triangulates its hole; false (v stays) when the hole cannot be filled
  // validly or the type-change budget would be exceeded.
  bool removeVertex(int v) {
    mesh_.ring(v, &removed_ring_);
    const VertexClass cls = classify(v, removed_ring_);
    hole_faces_.clear();
    collapse_apex_ = -1;
    const int k = static_cast<int>(removed_ring_.faces.size());
    bool ok = false;
    switch (cls.role) {
      case VertexRole::kInterior:
      case VertexRole::kBorder: {
        positions_a_.resize(removed_ring_.vertices.size());
        for (size_t p = 0; p < positions_a_.size(); ++p) positions_a_[p] = static_cast<int>(p);
        const int apex = bestCollapseTarget(v);
        ok = triangulate(positions_a_, mesh_.faceType(removed_ring_.faces[0]), apex);
        if (used_fan_) collapse_apex_ = apex;
        break;
      }
      case VertexRole::kTypeBoundary: {
        const int a = cls.curve_begin, b = cls.curve_end;
        const bool chord_is_edge = (a + 1) % k == b || (b + 1) % k == a;
        if (!chord_is_edge) {
          ring_pixels_.clear();
          for (int w : removed_ring_.vertices) ring_pixels_.push_back(mesh_.pixel(w));
          if (!isPolygonDiagonal(ring_pixels_.data(), k, a, b)) break;
        }
        const FaceType type_a = mesh_.faceType(removed_ring_.faces[a]);
        const FaceType type_b = mesh_.faceType(removed_ring_.faces[b]);
        const PixelPoint pv = mesh_.pixel(v);
        const PixelPoint pa = mesh_.pixel(removed_ring_.vertices[a]);
        const PixelPoint pb = mesh_.pixel(removed_ring_.vertices[b]);
        const long delta = typeChangeDelta(pv, pa, pb, type_a, type_b, false);
        if (type_changed_ + delta > type_change_budget_) {
          ++report_.budget_refused;
          return false;  // filed again when its ring changes
        }
        if (pace_ && delta > 0 && deferTypeChange(v, delta)) return false;
        arc(a, b, k, &positions_a_);
        arc(b, a, k, &positions_b_);
        // Collapse along the curve: both sides fan from the nearer curve neighbour.
        const bool onto_a =
            (mesh_.point(removed_ring_.vertices[a]) - mesh_.point(v)).squaredNorm() <=
            (mesh_.point(removed_ring_.vertices[b]) - mesh_.point(v)).squaredNorm();
        ok = triangulate(positions_a_, type_a,
                         onto_a ? 0 : static_cast<int>(positions_a_.size()) - 1) &&
             triangulate(positions_b_, type_b,
                         onto_a ? static_cast<int>(positions_b_.size()) - 1 : 0);
        collapse_apex_ = onto_a ? a : b;
        if (ok) {
          typeChangeDelta(pv, pa, pb, type_a, type_b, true);
          type_changed_ += delta;
        }
        break;
      }
      case VertexRole::kLocked:
        return false;
    }
    if (!ok) {
      ++report_.triangulation_refused;
      return false;  // filed again when its ring changes
    }
    if (method_ == ContributionMethod::kQuadric) {
      // The collapse target inherits v's planes (with ear clipping: the nearest neighbour).
      const int target =
          removed_ring_.vertices[collapse_apex_ >= 0 ? collapse_apex_ : nearestRingVertex(v)];
      quadrics_[target].absorb(quadrics_[v], mesh_.point(v) - mesh_.point(target));
    }
    mesh_.removeVertex(v, removed_ring_, hole_faces_);
    if (cls.role == VertexRole::kInterior) {
      ++report_.removed_interior;
    } else if (cls.role == VertexRole::kBorder) {
      ++report_.removed_border;
    } else {
      ++report_.removed_type_boundary;
    }
    return true;
  }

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

}  // namespace

ReductionReport reduceGridMesh(GridMesh* mesh, const ReductionConfig& config) {
  config.validate();
  const int vertices_before = mesh->vertexCount(), faces_before = mesh->faceCount();
  StageClock clock;
  // A block's points and its fan lie within the tolerance of one plane, so a removed point is
  // at most about twice the tolerance from the new surface: half the limit keeps it.
  const FlatBlockReport flat =
      coarsenFlatBlocks(mesh, std::min(config.flat_block_tolerance, 0.5 * config.limit));
  const double flat_block_ms = clock.lapMs();
  Reducer reducer(mesh, config);
  ReductionReport report = reducer.run();
  report.vertices_before = vertices_before;
  report.faces_before = faces_before;
  report.flat_blocks = flat.blocks;
  report.removed_flat = flat.vertices_removed;
  report.flat_block_ms = flat_block_ms;
  return report;
}

double measureTypeAgreement(const GridMesh& mesh) {
  const int samples = mesh.originalFaceCount();
  std::vector<int> covering(samples, -1);
  long doubly_covered = 0;
  for (int f = 0; f < mesh.faceSlots(); ++f) {
    if (!mesh.faceAlive(f)) continue;
    const auto& fv = mesh.faceVertices(f);
    forEachFaceSample(mesh.pixel(fv[0]), mesh.pixel(fv[1]), mesh.pixel(fv[2]), mesh.width(),
                      [&](int sample) {
                        doubly_covered += covering[sample] >= 0 ? 1 : 0;
                        covering[sample] = f;
                      });
  }
  if (doubly_covered > 0) return -1.0;  // not a partition: the mesh overlaps itself
  long agree = 0;
  for (int s = 0; s < samples; ++s) {
    if (covering[s] >= 0 &&
        isFrontier(mesh.faceType(covering[s])) == isFrontier(mesh.originalFaceType(s))) {
      ++agree;
    }
  }
  return static_cast<double>(agree) / std::max(1, samples);
}

}  // namespace polyhedral_exploration
