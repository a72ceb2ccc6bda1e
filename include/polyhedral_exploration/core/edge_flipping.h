// Stage 3a of scan -> polyhedron (not in the thesis): data-dependent edge flips. The reduction
// re-triangulates each hole locally (a fan from one ring vertex, else ear clipping) and never
// revisits that choice; once the mesh is coarse, a diagonal chosen early can cut across a fold or
// a plane boundary that the other diagonal of its quadrilateral would follow. This pass flips the
// shared edge of two obstacle faces whenever the other diagonal fits the frame's measured points
// better (Dyn, Levin and Rippa's data-dependent triangulation), until no flip improves the fit.
//
// A flip keeps the mesh a planar triangulation of the pixel rectangle (the quadrilateral must be
// strictly convex in pixel space) and keeps both faces' type, so the type regions cover exactly
// the pixels they covered, the vertices stay where they were, and the scan polyhedron stays a
// valid star-shaped solid.
//
// A face's misfit is the sum of squared distances from the measured points inside it (pixel space,
// edges included) to the plane through its three vertices, summed row by row over the face's
// exact pixel spans. Each flip re-checks only the four outer edges of its quadrilateral.
#pragma once

#include "polyhedral_exploration/core/grid_mesh.h"

namespace polyhedral_exploration {

struct EdgeFlipConfig {
  bool flip_edges = true;
  // At most this many flips per obstacle face (a bound for pathological input; every flip strictly
  // lowers the total misfit, so the pass ends anyway).
  int max_flips_per_face = 8;

  void validate() const;
};

struct EdgeFlipReport {
  int flips = 0;          // edges flipped
  int edges_checked = 0;  // flip candidates evaluated
  // Squared point-to-plane distances summed over the obstacle faces, before and after (faces whose
  // vertices span no plane left out).
  double misfit_before_m2 = 0.0;
  double misfit_after_m2 = 0.0;
};

EdgeFlipReport flipEdgesToFitSurface(GridMesh* mesh, const EdgeFlipConfig& config);

}  // namespace polyhedral_exploration
