// Stage 3b of scan -> polyhedron (not in the thesis): after the reduction, every kept vertex of the
// observed surface moves along its own pixel ray to the depth that best fits the frame's measured
// points. The reduction keeps measured points as vertices, noise included; the fit averages the
// noise out, as the optimal placement of edge-collapse simplifiers does, while the pixel-space
// triangulation, and so the polyhedron's validity, stays exactly as it was.
//
// Over a planar triangle, inverse depth is affine in pixel coordinates, so the surface's inverse
// depth at a pixel inside face (a, b, c) is la / d_a + lb / d_b + lc / d_c with (la, lb, lc) the
// pixel's barycentric coordinates. Fitting w = 1 / d to the measured 1 / z of every pixel inside an
// obstacle face, each residual weighted by z^4 (so that it counts as a depth error) and by the
// squared cosine between the face's normal and its viewing ray (a depth error on a face seen
// obliquely is that much farther along the ray than from the surface, so the fit minimises
// distances to the surface), is one sparse linear least-squares problem.
#pragma once

#include "polyhedral_exploration/core/grid_mesh.h"

namespace polyhedral_exploration {

struct DepthRefitConfig {
  bool refit_depths = true;
  // Weight of a vertex's own measured depth as an extra observation, against drifting where few
  // pixels constrain it (in pixels' worth of observations).
  double anchor_weight = 1.0;
  // A vertex whose fitted depth differs from its measured depth by more than this fraction keeps
  // the measured depth (a badly constrained fit).
  double max_relative_change = 0.2;
  // Floor of that cosine (faces seen almost edge-on still count a little); 1: plain depth
  // residuals, every face alike. On the benchmark's three TUM frames at 20518 faces, 0.1 lowers the
  // RMS point-to-mesh error by 3-5% against 1 (2.25 -> 2.18, 2.23 -> 2.13, 1.27 -> 1.23 mm).
  double min_incidence_cos = 0.1;

  void validate() const;
};

struct DepthRefitReport {
  int vertices_fitted = 0;    // vertices moved along their rays
  int observations = 0;       // measured pixels used
  double rms_change_m = 0.0;  // RMS of the depth changes
};

DepthRefitReport refitDepths(GridMesh* mesh, const DepthRefitConfig& config);

}  // namespace polyhedral_exploration
