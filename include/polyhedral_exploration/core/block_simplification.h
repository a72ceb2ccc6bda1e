// Re-simplification of a world-map block after a union (corefinement over-triangulates: slivers
// along every intersection curve, on the block walls too).
//
// Edge collapses by CGAL's edge_collapse with our own policies: every collapse moves one vertex
// onto a neighbour (a half-edge collapse), costed by the quadric error of the planes both have
// absorbed, and stops when the cheapest one would put a vertex farther than `tolerance` (RMS) from
// the faces it stands for; no collapse may move the surface around it by more than a few times the
// tolerance at any point (SimplifyTolerance::collapse_deviation_factor). A vertex may only collapse
// onto a neighbour that lies on every block wall plane it lies on (walls stay exactly on their
// planes and simplify within them), and a vertex on a boundary between regions (obstacle | frontier
// | block wall; the kinds of frontier may trade) only onto the next vertex along its boundary curve
// (where the curve runs straight within the boundary tolerance) or onto a neighbour within the
// tolerance, so the regions keep their boundaries to within the boundary tolerance.
//
// First, small regions take the type of the region around them (absorbSmallRegions): where views
// disagree by their noise, the union leaves specks of one view's frontier on another's observed
// surface and specks of surface in a frontier; each keeps its boundary curve, which no collapse may
// cross, so the specks would hold most of a block's vertices.
#pragma once

#include <algorithm>
#include <vector>

#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {

// Returns the number of collapses. `mesh` ends garbage-collected. Mesh: SurfaceMesh. No edge with
// an end inside one of the `frozen` boxes collapses (the caller freezes where an earlier attempt
// broke the mesh).
//
// `settled` (sorted, optional): points of meshes simplified before, say the two operands of the
// union that made `mesh`. Then only what is new is simplified: vertices not at one of these points
// (the intersection curves), vertices of faces absorbSmallRegions retyped, and their neighbours two
// edges around; the rest stays as it was.
//
// Tolerances (metres) by what the vertex a collapse removes touches (only the faces around it
// change): a vertex of an obstacle face moves the observed surface, which must stay within
// `obstacle_m`; a vertex of frontier and block-wall faces only (the boundary of the unknown, mostly
// metres away where missing data was re-projected) moves within `frontier_m`, even onto a
// neighbour on an obstacle's border.
struct SimplifyTolerance {
  double obstacle_m = 0.01;
  double frontier_m = 0.05;
  // Metres: how far a collapse along a type-boundary curve may move the curve (the larger of this
  // and the tolerance above applies). The surface itself stays within obstacle_m.
  double boundary_m = 0.0;
  // Square metres: a region (obstacle, or frontier of any kind) smaller than this that borders only
  // one other region, and no block wall, takes that region's type first; 0: off.
  double min_region_m2 = 0.0;
  // The tolerances above bound an RMS distance (the quadric's area-weighted mean), which a small
  // face beside large ones can exceed many times over. No single collapse may also move any point
  // of the surface around it farther than this many times its tolerance (sampled; 0: no such
  // bound; see WorldMapConfig::collapse_deviation_factor).
  double collapse_deviation_factor = 3.0;
  bool off() const { return obstacle_m <= 0.0 && frontier_m <= 0.0; }
  double largest() const { return std::max(obstacle_m, frontier_m); }
};

// Gives every region (edge-connected faces of one class: obstacle; frontier, its kinds together)
// of less than `min_area_m2` that borders faces of only one other class, none of them a block wall,
// the type of its neighbours (a frontier island: the kind it shares the longest border with). Only
// types change, never geometry. Repeats (up to four rounds) so that nested islands resolve from the
// inside out. Returns the number of regions retyped.
int absorbSmallRegions(double min_area_m2, SurfaceMesh* mesh);

template <class Mesh>
int simplifyBlockMesh(const Kernel::Iso_cuboid_3& cube, const SimplifyTolerance& tolerance,
                      const std::vector<CGAL::Bbox_3>& frozen, Mesh* mesh,
                      const std::vector<Kernel::Point_3>* settled = nullptr);

}  // namespace polyhedral_exploration
