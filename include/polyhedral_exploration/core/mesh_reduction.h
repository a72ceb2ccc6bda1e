// Stage 3 of scan -> polyhedron: polygon reduction of the grid mesh (thesis 3.5-3.7, 5.5).
//
// One indexed binary heap holds every removable vertex keyed by its contribution value in metres:
//  - interior vertices whose faces all have one type: the -m method (LSQ, centroid, plane, or the
//    quadric error of the vertex's history);
//  - vertices on the grid border: Latecki-Lakaemper relevance of the 3D border curve (Eq. 3.7);
//  - vertices on a curve between two type regions (say obstacle | frontier-far): the same
//    relevance along that curve; removing one moves the type boundary to the chord of its two
//    curve neighbours (optionally valued at least by the type change they make: type_change_cost).
// The lowest-valued vertex is removed and its hole re-triangulated in pixel space, so the mesh
// stays a planar triangulation of the image rectangle; new faces inherit the type of the region
// they fill, so type regions keep their pixels except where a type-boundary curve is simplified,
// and that change is counted against a budget, spent no faster than the reduction approaches a
// face target (pace_type_budget). The four grid corners and junctions of three or more type
// regions are never removed.
//
// The thesis reduces interior points first and boundary points afterwards with their own values;
// since both values are in metres we keep them in one queue, so that a single limit or face
// target governs the whole mesh.
//
// First step (flat_block_tolerance > 0): blocks of up to 16 x 16 pixels of one type that are flat
// within the tolerance are replaced by fans at once (coarsenFlatBlocks); on a Kinect frame that
// removes ~70% of the vertices in ~20 ms, which the queue below would remove one by one at the
// lowest values anyway. The queue then goes on from the coarse mesh.
//
// Order of removal. With value_band = 0 it is the thesis's: always the lowest-valued vertex, from
// an indexed binary heap with key updates (thesis 5.5.1). That order jumps around the image, so
// every removal misses the caches. With value_band = b > 0 (the default) all vertices within a
// factor (1 + b) of the lowest value are removed together, in passes over the grid in vertex-id
// order, each pass an independent set (no two removed vertices share a face); a vertex whose ring
// changed waits for the next pass. Every removed vertex is then within (1 + b) of the lowest value
// at its time, the limit and the face target hold exactly, and memory is swept sequentially.
// Values at or below a micrometre count as equal in both orders.
#pragma once

#include <limits>
#include <string>

#include "polyhedral_exploration/core/contribution.h"
#include "polyhedral_exploration/core/grid_mesh.h"

namespace polyhedral_exploration {

struct ReductionConfig {
  // thesis -m: 0 LSQ (Eq. 3.3-3.6), 1 centroid (Eq. 3.1-3.2); 2 plane distance, 3 quadric error
  // (see ContributionMethod). 3 by default: on real Kinect frames it has the lowest error at every
  // face count the benchmark measures and is the fastest (bench/reduction_bench.py).
  int method = 3;
  // Metres. Stop when the lowest contribution value exceeds this (thesis Scenario 5, line 4);
  // infinity: no limit.
  double limit = 0.01;
  // Stop when the grid mesh has at most this many faces (the polyhedron adds its closing faces
  // afterwards); 0: no target.
  int target_faces = 0;
  // Share of the full-resolution faces that may change between the frontier and the obstacle
  // region while type-boundary curves are simplified (a change between two kinds of frontier is
  // free); once used up, such type-boundary vertices stay.
  double max_type_change = 0.01;
  // Metres per full-resolution face a type-boundary removal moves between the frontier and the
  // obstacle region: such a vertex is valued at the larger of its geometric value and this cost,
  // so the type-change budget goes first to the removals that change fewest faces (and the limit
  // bounds both). 0 (default): geometric value only, until budget pacing raises it. A fixed cost
  // is a poor trade: over 20 shipped frames at 1,294 target faces (without pacing), 0.01 brings
  // the mean from 1,599 to 1,342 faces but the mean RMS error from 11.9 to 15.0 mm.
  double type_change_cost = 0.0;
  // With a face target: spend the type-change budget no faster than the reduction approaches the
  // target (in log face count, plus 5% of the budget at once). A type-boundary removal that would
  // run ahead is put off to a higher value, and type_change_cost rises just enough for that, so
  // from then on the budget goes first to the removals that change fewest faces for their
  // geometric value: a Lagrange multiplier for the budget, found on the way. Without it the
  // budget goes in geometric order, often early to removals that change many faces, and half the
  // shipped frames then stop well above the target. Over 20 shipped frames at 1,294 target faces:
  // mean 1,349 instead of 1,599 faces, 4 instead of 10 frames above 1,400, and where both reach
  // the target a lower RMS error in 8 of the 10 frames. At 20,518 faces it changes nothing.
  // Map scans keep it off (kMapScanPaceTypeBudget in tools/scan_options.h says why).
  bool pace_type_budget = true;
  // Quadric method: weight of frontier-far faces in the squared error, against 1 for observed
  // faces. The far frontier is not measured (missing data re-projected to the frontier distance,
  // Eq. 5.1), and wherever the reduction moves it, the free space it bounds stays within the
  // frontier distance along every ray (inverse depth is affine over a pixel-space face). 0.04 is
  // (1 cm / 5 cm)^2, the ratio of the map's obstacle and frontier simplification tolerances: a
  // 5 cm move of the far frontier counts like a 1 cm move of an observed surface. On the
  // benchmark's three TUM frames (with edge flips) the faces this frees go to the observed surface:
  // RMS error 13.17, 9.49, 8.93 -> 12.59, 7.70, 6.55 mm at 1294 faces and 1.99, 1.92, 1.14 ->
  // 1.75, 1.81, 1.12 mm at 20518; the polyhedron claims less free space (6-12% less volume at 20518
  // faces, 18-24% on two frames at 1294). Map scans keep 1 (kMapScanFarFrontierWeight in
  // tools/scan_options.h says why).
  double far_frontier_weight = 0.04;
  // Relative width of the value bands removed together (see above); 0: exact lowest-first order.
  double value_band = 0.3;
  // Metres. First, blocks of up to 16 x 16 pixels of one type whose points lie within this of one
  // plane are replaced by fans at once (coarsenFlatBlocks; capped at half the limit); 0: off,
  // every vertex is removed one at a time.
  double flat_block_tolerance = 0.005;

  void validate() const;
  ContributionMethod contributionMethod() const { return static_cast<ContributionMethod>(method); }
};

struct ReductionReport {
  int flat_blocks = 0;         // flat blocks replaced by fans before the vertex removals
  int removed_flat = 0;        // vertices removed with them
  double flat_block_ms = 0.0;  // wall time of that step (part of the reduction's time)
  int vertices_before = 0;
  int faces_before = 0;
  int vertices_after = 0;
  int faces_after = 0;
  int removed_interior = 0;       // vertices removed inside one type region
  int removed_border = 0;         // vertices removed along the grid border
  int removed_type_boundary = 0;  // vertices removed along a curve between two type regions
  int passes = 0;                 // sweeps over the grid (banded order and negligible values)
  int budget_refused = 0;         // type-boundary removals refused: type-change budget exhausted
  int type_deferred = 0;          // type-boundary removals put off by budget pacing
  double type_change_cost = 0.0;  // metres per sample at the end (budget pacing raises it)
  int triangulation_refused = 0;  // removals refused: the hole had no valid triangulation
  // Contribution value (m) of the vertex that stopped the reduction; infinity if none was left.
  double stop_value = std::numeric_limits<double>::infinity();
  // "limit", "target_faces", "type_budget" (only type-boundary vertices were left and the
  // type-change budget is used up) or "exhausted"
  std::string stop_reason;
  long type_changed_samples = 0;  // full-resolution faces moved between frontier and obstacle
  double type_agreement = 1.0;    // share of full-resolution faces still in their region
};

// Reduces `mesh` in place. Throws std::invalid_argument on a bad configuration.
ReductionReport reduceGridMesh(GridMesh* mesh, const ReductionConfig& config);

// Share of the full-resolution faces of `mesh` whose sample lies in a current face of the same
// region (frontier or obstacle), measured from scratch (for tests and evaluation; reduceGridMesh
// tracks it incrementally).
double measureTypeAgreement(const GridMesh& mesh);

}  // namespace polyhedral_exploration
