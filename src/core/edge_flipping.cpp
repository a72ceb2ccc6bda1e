#include "polyhedral_exploration/core/edge_flipping.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

// floor(n / d) for d > 0, exactly.
int32_t floorDiv(int32_t n, int32_t d) {
  const int32_t q = n / d;
  return (n % d != 0 && n < 0) ? q - 1 : q;
}

// Sum of squared distances from the measured points at pixels inside or on triangle abc
// (counter-clockwise in pixel space) to the plane through its 3D vertices; infinite when the
// vertices span no plane.
double planeMisfit(const GridMesh& mesh, int a, int b, int c) {
  const Eigen::Vector3f& pa = mesh.point(a);
  Eigen::Vector3f normal = (mesh.point(b) - pa).cross(mesh.point(c) - pa);
  const float length = normal.norm();
  if (!(length > 0.0f)) return std::numeric_limits<double>::infinity();
  normal /= length;
  const float offset = normal.dot(pa);
  const std::array<PixelPoint, 3> corners{mesh.pixel(a), mesh.pixel(b), mesh.pixel(c)};
  const int row_begin = std::min({corners[0].y, corners[1].y, corners[2].y});
  const int row_end = std::max({corners[0].y, corners[1].y, corners[2].y});
  const int width = mesh.width();
  // Edge e from p to q: orient2d(p, q, (x, row)) = slope * x + intercept(row) >= 0 inside.
  std::array<int32_t, 3> slope, intercept, intercept_step;
  for (int e = 0; e < 3; ++e) {
    const PixelPoint p = corners[e], q = corners[(e + 1) % 3];
    slope[e] = -(q.y - p.y);
    intercept_step[e] = q.x - p.x;
    intercept[e] = intercept_step[e] * (row_begin - p.y) - slope[e] * p.x;
  }
  double misfit = 0.0;
  for (int row = row_begin; row <= row_end; ++row) {
    int32_t col_min = 0, col_max = width - 1;
    for (int e = 0; e < 3; ++e) {
      if (slope[e] > 0) {  // x >= ceil(-intercept / slope)
        col_min = std::max(col_min, -floorDiv(intercept[e], slope[e]));
      } else if (slope[e] < 0) {  // x <= floor(intercept / -slope)
        col_max = std::min(col_max, floorDiv(intercept[e], -slope[e]));
      } else if (intercept[e] < 0) {
        col_max = -1;
      }
      intercept[e] += intercept_step[e];
    }
    float line = 0.0f;
    for (int pixel = row * width + col_min, end = row * width + col_max; pixel <= end; ++pixel) {
      if (!mesh.isMeasured(pixel)) continue;
      const float distance = normal.dot(mesh.point(pixel)) - offset;
      line += distance * distance;
    }
    misfit += line;
  }
  return misfit;
}

}  // namespace

void EdgeFlipConfig::validate() const {
  requireInRange("max_flips_per_face", max_flips_per_face, closedRange(0, 1000));
}

EdgeFlipReport flipEdgesToFitSurface(GridMesh* mesh, const EdgeFlipConfig& config) {
  config.validate();
  EdgeFlipReport report;
  if (!config.flip_edges) return report;
  auto misfitOf = [&](int a, int b, int c) { return planeMisfit(*mesh, a, b, c); };
  auto isObstacle = [&](int f) {
    return f >= 0 && mesh->faceAlive(f) && mesh->faceType(f) == FaceType::kObstacle;
  };
  int obstacle_faces = 0;
  // Candidate edges as (face, edge opposite vertex i). An edge is checked again only when one of
  // its faces changed: a flip re-queues the four outer edges of its quadrilateral.
  struct Candidate {
    int face;
    int edge;
  };
  // By face slot: as many slots as the full-resolution mesh had faces.
  FrameBuffer<double> misfit(mesh->faceSlots(), 0.0);
  std::vector<Candidate> stack;
  for (int f = 0; f < mesh->faceSlots(); ++f) {
    if (!isObstacle(f)) continue;
    const auto& fv = mesh->faceVertices(f);
    misfit[f] = misfitOf(fv[0], fv[1], fv[2]);
    if (std::isfinite(misfit[f])) report.misfit_before_m2 += misfit[f];
    ++obstacle_faces;
    for (int i = 0; i < 3; ++i) {
      const int g = mesh->faceNeighbors(f)[i];
      if (g > f && isObstacle(g)) stack.push_back({f, i});
    }
  }
  const int64_t max_flips = static_cast<int64_t>(config.max_flips_per_face) * obstacle_faces;
  while (!stack.empty() && report.flips < max_flips) {
    const auto [f, i] = stack.back();
    stack.pop_back();
    const GridMesh::EdgeQuad quad = mesh->edgeQuad(f, i);
    const int g = quad.neighbour;
    if (!isObstacle(g) || !quad.convex) continue;
    const int a = quad.a, b = quad.b, c = quad.c, d = quad.d;
    ++report.edges_checked;
    const double flipped_abd = misfitOf(a, b, d), flipped_adc = misfitOf(a, d, c);
    // Strictly better beyond rounding, so that the pass cannot cycle.
    const double before = misfit[f] + misfit[g];
    if (!(flipped_abd + flipped_adc < before * (1.0 - 1e-9) - 1e-15)) continue;
    if (!mesh->flipEdge(f, i)) continue;  // cannot happen: convexity was checked
    misfit[f] = flipped_abd;              // slot f is now (a, b, d), slot g (a, d, c)
    misfit[g] = flipped_adc;
    ++report.flips;
    for (int e = 0; e < 3; ++e) {  // the outer edges, to other obstacle faces
      const int across_f = mesh->faceNeighbors(f)[e], across_g = mesh->faceNeighbors(g)[e];
      if (across_f != g && isObstacle(across_f)) stack.push_back({f, e});
      if (across_g != f && isObstacle(across_g)) stack.push_back({g, e});
    }
  }
  for (int f = 0; f < mesh->faceSlots(); ++f) {
    if (isObstacle(f) && std::isfinite(misfit[f])) report.misfit_after_m2 += misfit[f];
  }
  return report;
}

}  // namespace polyhedral_exploration
