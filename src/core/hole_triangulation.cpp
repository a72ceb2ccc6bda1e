#include "polyhedral_exploration/core/hole_triangulation.h"

#include <algorithm>
#include <limits>

namespace polyhedral_exploration {
namespace {

// Point p lies in the closed triangle abc (a, b, c counter-clockwise).
inline bool inClosedTriangle(PixelPoint a, PixelPoint b, PixelPoint c, PixelPoint p) {
  return orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0;
}

inline int sign(int64_t x) { return (x > 0) - (x < 0); }

inline bool onSegment(PixelPoint a, PixelPoint b, PixelPoint p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}

// Closed segments ab and cd share at least one point.
bool segmentsIntersect(PixelPoint a, PixelPoint b, PixelPoint c, PixelPoint d) {
  const int o1 = sign(orient2d(a, b, c)), o2 = sign(orient2d(a, b, d));
  const int o3 = sign(orient2d(c, d, a)), o4 = sign(orient2d(c, d, b));
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

// Direction a->b points into the polygon's interior angle at a (a0 before a, a1 after a).
bool inCone(PixelPoint a0, PixelPoint a, PixelPoint a1, PixelPoint b) {
  if (orient2d(a, a1, a0) >= 0) {  // convex vertex
    return orient2d(a, b, a0) > 0 && orient2d(b, a, a1) > 0;
  }
  return !(orient2d(a, b, a1) >= 0 && orient2d(b, a, a0) >= 0);
}

}  // namespace

bool EarClipper::isEar(const PixelPoint* pixels, int i) const {
  const int p = previous_[i], q = next_[i];
  const PixelPoint a = pixels[p], b = pixels[i], c = pixels[q];
  if (orient2d(a, b, c) <= 0) return false;
  // Only a vertex that is not strictly convex can lie inside an ear of a simple polygon.
  for (int r : reflex_) {
    if (r == p || r == i || r == q || removed_[r]) continue;
    if (inClosedTriangle(a, b, c, pixels[r])) return false;
  }
  return true;
}

bool EarClipper::triangulate(const PixelPoint* pixels, const Eigen::Vector3f* points, int n,
                             std::vector<std::array<int, 3>>* triangles) {
  if (n < 3) return true;  // a degenerate (two-vertex) polygon has no area to fill
  if (n == 3) {
    if (orient2d(pixels[0], pixels[1], pixels[2]) <= 0) return false;
    triangles->push_back({0, 1, 2});
    return true;
  }
  if (n == 4) {  // two candidate diagonals: take the valid one, the shorter in 3D if both are
    const bool d02 = orient2d(pixels[0], pixels[1], pixels[2]) > 0 &&
                     orient2d(pixels[2], pixels[3], pixels[0]) > 0;
    const bool d13 = orient2d(pixels[1], pixels[2], pixels[3]) > 0 &&
                     orient2d(pixels[3], pixels[0], pixels[1]) > 0;
    if (!d02 && !d13) return false;
    const bool use02 = d02 && (!d13 || (points[0] - points[2]).squaredNorm() <=
                                           (points[1] - points[3]).squaredNorm());
    if (use02) {
      triangles->push_back({0, 1, 2});
      triangles->push_back({2, 3, 0});
    } else {
      triangles->push_back({1, 2, 3});
      triangles->push_back({3, 0, 1});
    }
    return true;
  }
  previous_.resize(n);
  next_.resize(n);
  ear_.resize(n);
  score_.resize(n);
  removed_.assign(n, 0);
  reflex_.clear();
  for (int i = 0; i < n; ++i) {
    previous_[i] = i == 0 ? n - 1 : i - 1;
    next_[i] = i == n - 1 ? 0 : i + 1;
    // Clipping only makes vertices more convex, so the initial non-convex set is a superset.
    if (orient2d(pixels[previous_[i]], pixels[i], pixels[next_[i]]) <= 0) reflex_.push_back(i);
  }
  auto refresh = [&](int i) {
    ear_[i] = isEar(pixels, i);
    score_[i] = (points[previous_[i]] - points[next_[i]]).squaredNorm();
  };
  for (int i = 0; i < n; ++i) refresh(i);
  int start = 0;
  for (int remaining = n; remaining > 3; --remaining) {
    int best = -1;
    float best_score = std::numeric_limits<float>::infinity();
    int i = start;
    do {
      if (ear_[i] && score_[i] < best_score) {
        best = i;
        best_score = score_[i];
      }
      i = next_[i];
    } while (i != start);
    if (best < 0) return false;
    const int p = previous_[best], q = next_[best];
    triangles->push_back({p, best, q});
    removed_[best] = 1;
    next_[p] = q;
    previous_[q] = p;
    start = q;
    refresh(p);
    refresh(q);
  }
  const int a = start, b = next_[a], c = next_[b];
  if (orient2d(pixels[a], pixels[b], pixels[c]) <= 0) return false;
  triangles->push_back({a, b, c});
  return true;
}

bool fanTriangulate(const PixelPoint* pixels, int n, int apex,
                    std::vector<std::array<int, 3>>* triangles) {
  if (n < 3) return true;
  for (int step = 1; step + 1 < n; ++step) {
    const int i = (apex + step) % n, j = (apex + step + 1) % n;
    if (orient2d(pixels[apex], pixels[i], pixels[j]) <= 0) return false;
  }
  for (int step = 1; step + 1 < n; ++step) {
    triangles->push_back({apex, (apex + step) % n, (apex + step + 1) % n});
  }
  return true;
}

bool isPolygonDiagonal(const PixelPoint* pixels, int n, int i, int j) {
  if (i == j || (i + 1) % n == j || (j + 1) % n == i) return false;
  const PixelPoint a = pixels[i], b = pixels[j];
  for (int e = 0; e < n; ++e) {
    const int f = (e + 1) % n;
    if (e == i || e == j || f == i || f == j) continue;
    if (segmentsIntersect(a, b, pixels[e], pixels[f])) return false;
  }
  return inCone(pixels[(i + n - 1) % n], a, pixels[(i + 1) % n], b) &&
         inCone(pixels[(j + n - 1) % n], b, pixels[(j + 1) % n], a);
}

}  // namespace polyhedral_exploration
