// Re-triangulation of the hole a removed vertex leaves (thesis 3.6), in exact integer pixel
// coordinates, so that the mesh stays a planar triangulation of the image domain.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "polyhedral_exploration/core/grid_mesh.h"

namespace polyhedral_exploration {

// Ear clipping of simple counter-clockwise polygons. The thesis partitions holes into monotone
// polygons (PolyPartition); holes have a handful of vertices, where ear clipping is as fast and
// lets us choose among the valid ears: we clip the ear whose new diagonal is shortest in 3D, which
// keeps edges on surfaces instead of across depth discontinuities. Validity is decided in pixel
// space with exact integer predicates, so no output triangle is flipped or overlaps another.
class EarClipper {
 public:
  // Triangulates polygon `pixels[0..n)` (counter-clockwise, simple; consecutive collinear vertices
  // allowed) whose vertices have 3D points `points[0..n)`. Appends triangles as local indices,
  // counter-clockwise. Returns false when no valid ear exists (the polygon is not simple).
  bool triangulate(const PixelPoint* pixels, const Eigen::Vector3f* points, int n,
                   std::vector<std::array<int, 3>>* triangles);

 private:
  bool isEar(const PixelPoint* pixels, int i) const;

  std::vector<int> previous_, next_;
  std::vector<int> reflex_;  // vertices not strictly convex in the input polygon
  std::vector<uint8_t> ear_, removed_;
  std::vector<float> score_;
};

// Fan triangulation of polygon pixels[0..n) from its vertex `apex`: appends (apex, i, i+1) for the
// other edges and returns true if every triangle is strictly counter-clockwise, which for a simple
// polygon means the fan tiles it; otherwise appends nothing and returns false. Filling a removed
// vertex's hole this way is a half-edge collapse of the vertex onto `apex`.
bool fanTriangulate(const PixelPoint* pixels, int n, int apex,
                    std::vector<std::array<int, 3>>* triangles);

// True when segment (pixels[i], pixels[j]) is a diagonal of the simple counter-clockwise polygon
// pixels[0..n): it runs inside the polygon and touches its boundary only at its end points.
bool isPolygonDiagonal(const PixelPoint* pixels, int n, int i, int j);

}  // namespace polyhedral_exploration
