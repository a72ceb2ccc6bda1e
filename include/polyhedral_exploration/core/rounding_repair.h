// Repair of an exact boolean result rounded to double precision.
//
// Corefining two noisy views of the same surface leaves nearly coplanar sheets whose vertices lie
// within an ulp of faces they are not joined to. The exact result is valid; rounding its
// coordinates to doubles can put such a vertex on the wrong side of the face, and the rounded mesh
// then crosses itself. Each such vertex (within 1e-7 m of the plane of a face it crosses, and on
// no block wall) is pushed back to the side its exact position is on, 1e-8 m from the plane; a few
// rounds, as moving one vertex can expose the next.
#pragma once

#include <vector>

#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {

// `exact[i]` is the exact position of vertex i of `rounded` (no removed elements). Returns whether
// `rounded` is free of self-intersections afterwards; it is modified either way.
bool pushApartRoundedCrossings(const std::vector<ExactKernel::Point_3>& exact,
                               SurfaceMesh* rounded);

}  // namespace polyhedral_exploration
