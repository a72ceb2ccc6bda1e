// Checks that a triangle mesh bounds a solid: closed, manifold, consistently and outward oriented,
// of positive volume, free of self-intersections (CGAL), of Euler characteristic 2.
#pragma once

#include <string>

#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

struct MeshValidity {
  int vertices_used = 0;
  int edges = 0;
  int faces = 0;
  int boundary_edges = 0;          // edges used by one face only
  int nonmanifold_edges = 0;       // edges used twice in one direction, or more than twice
  int nonmanifold_vertices = 0;    // vertices whose faces do not form one fan
  int degenerate_faces = 0;        // repeated vertex or zero area
  bool self_intersecting = false;  // CGAL PMP::does_self_intersect (only checked when manifold)
  bool self_intersection_checked = false;
  // CGAL PMP::does_bound_a_volume (checked with self-intersections, when the mesh is free of
  // them): every connected component outward-oriented, or an inward-oriented void inside another.
  // Closed, manifold and intersection-free is not enough: an inside-out component outside the rest
  // breaks the inside/outside classification of CGAL's corefinement.
  bool bounds_volume = false;
  double volume_m3 = 0.0;        // signed; positive when oriented outward
  int euler_characteristic = 0;  // V - E + F

  bool closed() const { return boundary_edges == 0; }
  bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices == 0; }
  // A closed, manifold, outward-oriented, intersection-free sphere-like solid.
  bool isValidSolid() const {
    return closed() && manifold() && degenerate_faces == 0 && self_intersection_checked &&
           !self_intersecting && bounds_volume && volume_m3 > 0.0 && euler_characteristic == 2;
  }
  // One line naming every defect, or "valid solid".
  std::string describe() const;
};

// check_self_intersections = false skips the (slowest) CGAL test.
MeshValidity validateMesh(const Polyhedron& mesh, bool check_self_intersections = true);

}  // namespace polyhedral_exploration
