// The reducer's removal of one vertex: its class, its value (the quadric method's quadrics too),
// the re-triangulation of its hole under the type rules and the type-change budget (see
// grid_reducer.h).
#include "polyhedral_exploration/core/grid_reducer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace polyhedral_exploration {
namespace grid_reduction {

void Reducer::initialiseQuadrics(double far_frontier_weight) {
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

float Reducer::lowestCollapseError(int v,
                                   const FixedIntList<VertexRing::kCapacity + 1>& ring_vertices,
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

VertexClass Reducer::classify(int v, const VertexRing& ring) const {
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

double Reducer::value(int v, const VertexRing& ring, const VertexClass& cls) {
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

bool Reducer::triangulate(const std::vector<int>& positions, FaceType type, int apex) {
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

int Reducer::bestCollapseTarget(int v) {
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

int Reducer::leastQuadricErrorTarget(int v) {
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

int Reducer::nearestRingVertex(int v) const {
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

long Reducer::typeChangeDelta(PixelPoint a, PixelPoint b, PixelPoint c, FaceType type_one,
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

bool Reducer::deferTypeChange(int v, long delta) {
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

bool Reducer::removeVertex(int v) {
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
      const bool onto_a = (mesh_.point(removed_ring_.vertices[a]) - mesh_.point(v)).squaredNorm() <=
                          (mesh_.point(removed_ring_.vertices[b]) - mesh_.point(v)).squaredNorm();
      ok =
          triangulate(positions_a_, type_a,
                      onto_a ? 0 : static_cast<int>(positions_a_.size()) - 1) &&
          triangulate(positions_b_, type_b, onto_a ? static_cast<int>(positions_b_.size()) - 1 : 0);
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

}  // namespace grid_reduction
}  // namespace polyhedral_exploration
