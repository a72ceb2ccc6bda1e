// Re-simplification of a world-map block after a union (corefinement over-triangulates: slivers
// along every intersection curve, on the block walls too).
//
// Edge collapses by CGAL's edge_collapse with our own policies: every collapse moves one vertex
// onto a neighbour (a half-edge collapse), costed by the quadric error of the planes both have
// absorbed, and stops when the cheapest one would put a vertex farther than `tolerance` (RMS) from
// the faces it stands for. A vertex may only collapse onto a neighbour that lies on every block
// wall plane it lies on (walls stay exactly on their planes and simplify within them), and a vertex
// on a boundary between regions (obstacle | frontier | block wall; the kinds of frontier may trade)
// only onto the next vertex along its boundary curve or onto a neighbour within the tolerance, so
// the regions keep their boundaries to within the tolerance.
#pragma once

#include <algorithm>
#include <vector>

#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {

// Returns the number of collapses. `mesh` ends garbage-collected. Mesh: SurfaceMesh. No edge with
// an end inside one of the `frozen` boxes collapses (the caller freezes where an earlier attempt
// broke the mesh).
//
// Tolerances (metres) by what a vertex touches: near an obstacle face the observed surface must
// stay within `obstacle_m`; vertices of frontier and block-wall faces only (the boundary of the
// unknown, mostly metres away where missing data was re-projected) within `frontier_m`.
struct SimplifyTolerance {
  double obstacle_m = 0.01;
  double frontier_m = 0.05;
  bool off() const { return obstacle_m <= 0.0 && frontier_m <= 0.0; }
  double largest() const { return std::max(obstacle_m, frontier_m); }
};

template <class Mesh>
int simplifyBlockMesh(const Kernel::Iso_cuboid_3& cube, const SimplifyTolerance& tolerance,
                      const std::vector<CGAL::Bbox_3>& frozen, Mesh* mesh);

}  // namespace polyhedral_exploration
