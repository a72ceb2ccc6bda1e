// The part of a closed polyhedron inside an axis-aligned box (the world map cuts each scan into its
// blocks with it): the solid is clipped against the box's six planes in turn. Faces that a plane
// cuts are split along it, with one new vertex per cut edge, and the hole each plane leaves is
// closed with cap faces triangulated in the plane (a 2D constrained triangulation of the cut
// curves, holes and nested curves included, exact predicates). New vertices lie exactly on their
// planes. A cap is triangulated before the later planes cut it, so the box's edges also get a
// vertex wherever a cap edge crosses them (the world map's simplification takes most away again).
//
// A Boolean intersection with the box's mesh (PMP::corefine_and_compute_intersection) gives the
// same solid, but it splits the box's twelve faces at every cut point in exact arithmetic: on the
// shipped frames it took 303 ms for the ~90 block pieces (a third of the map's clipping time, the
// rest being simplification), this 38 ms (separate runs; the clip, building its mesh and its
// topology check). It is the fast path: where it cannot decide a case (a face lying in a plane, cut
// curves that touch or cross), it says so, and the caller falls back to the corefinement. It does
// not check that the result is free of self-intersections (a valid solid gives one, up to the
// rounding of the cut points): the world map checks every block anyway.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "polyhedral_exploration/core/face_type.h"
#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

// `solid` (closed, outward-oriented, triangles) clipped to `box`; the cap faces get `cap_type`, the
// rest keep their types. Returns false, with the reason in `why` (if given), for a case the clip
// leaves to the corefinement; `clipped` is then unspecified. An empty result (the solid misses the
// box) is a success.
bool clipToBox(const Polyhedron& solid, const Eigen::AlignedBox3d& box, FaceType cap_type,
               Polyhedron* clipped, std::string* why = nullptr);

}  // namespace polyhedral_exploration
