// Stage 3a of scan -> polyhedron, the first step of the reduction: flat square blocks of the
// full-resolution grid mesh are replaced by one fan each, at once.
//
// A Kinect frame has ~300,000 grid vertices, and most lie on surfaces that are flat within the
// sensor's noise (walls, table tops, the plane of re-projected missing data). Removing them one at
// a time costs a ring walk, a re-triangulation and a re-evaluation of every neighbour each. Here a
// quadtree over the pixel grid finds the aligned blocks of 2^l x 2^l pixel cells
// (l = 1 .. kMaxFlatBlockLevel) whose (2^l + 1)^2 points all lie within a tolerance of one plane
// and whose full-resolution faces all have one type. Each maximal such block becomes a fan from its
// centre pixel to the live vertices on its boundary (its corners and those of smaller neighbouring
// blocks and cells), so
//  - the mesh stays a planar triangulation of the pixel rectangle (no hanging vertices: a fan takes
//    every vertex on its boundary),
//  - type regions keep every pixel (blocks are of one type), and
//  - each removed point and the new surface over it both lie within the tolerance of one plane.
// The vertex-by-vertex reduction then goes on from the coarse mesh.
#pragma once

#include "polyhedral_exploration/core/grid_mesh.h"

namespace polyhedral_exploration {

// Largest block: 2^4 = 16 pixel cells square (a fan of at most 64 faces).
constexpr int kMaxFlatBlockLevel = 4;

struct FlatBlockReport {
  int blocks = 0;            // blocks replaced by fans
  int vertices_removed = 0;  // grid vertices inside them (and on their boundaries) removed
};

// Coarsens `mesh`, which must be at full resolution (as GridMesh::triangulate made it; otherwise
// nothing is done). tolerance_m: largest distance (metres) of a block's points from the plane
// through its corners; <= 0 does nothing.
FlatBlockReport coarsenFlatBlocks(GridMesh* mesh, double tolerance_m);

}  // namespace polyhedral_exploration
