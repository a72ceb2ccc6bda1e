// Welding of vertex clusters that rounding leaves in a world-map block.
//
// A corefinement's intersection points are exact and then rounded to doubles; where several lie
// within nanometres of each other (views of the same surface crossing along nearly the same line),
// the block gets a cluster of vertices an ulp to a few nanometres apart, joined by edges of that
// length, with sliver faces between them. Such a block is valid (closed, manifold, no face
// degenerate in double precision, no crossing), so it is kept; but later corefinements that cut
// near the cluster compute points that round across its slivers. (Five real views unioned four
// rounds over left such clusters in two blocks, and then every union of new views in one of them
// failed: WorldMapTum.SameViewsUnionedAgainAndAgainConverge without the welding.)
// The edge collapse of the re-simplification cannot take such clusters apart: CGAL refuses any
// collapse that leaves a sliver beside a face 1e8 times its area.
//
// A cluster is a set of vertices joined by a chain of edges shorter than the weld length. Welding
// merges it into one of its vertices and drops the faces that had two corners in it. The kept
// vertex lies on every wall plane of the block that any vertex of the cluster lies on, so walls
// stay exactly in their planes (a cluster with no such vertex is not welded). Geometry moves by
// less than the cluster's size; whether the welded mesh is still a valid block is for the caller
// to check (merging can pinch it: two vertices with a third neighbour in common).
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

// Metres: edges shorter than this are welded. Far below the sensor's resolution (millimetres) and
// far above the rounding of coordinates (1e-16 m at a few metres).
constexpr double kWeldEdgeM = 1e-6;

// Length (metres) of the shortest edge of `mesh` (infinity for no face).
double shortestEdge(const Polyhedron& mesh);

// A cluster to weld: `keep` and the vertices merged into it.
struct WeldCluster {
  int keep = -1;
  std::vector<int> merged;
};

// The clusters of `mesh` joined by edges shorter than `min_edge_m` that can be welded, in the order
// of their lowest vertex. `walls`: the block's cube (its six planes are compared exactly).
// `unweldable` (optional): how many clusters have no vertex on all of their wall planes.
std::vector<WeldCluster> findWeldClusters(const Eigen::AlignedBox3d& walls, double min_edge_m,
                                          const Polyhedron& mesh, int* unweldable = nullptr);

// `mesh` with `clusters` welded: faces with two corners in one cluster dropped, vertices renumbered
// (those left, in the order the faces first use them). Returns the number of faces dropped.
int weldClusters(const std::vector<WeldCluster>& clusters, Polyhedron* mesh);

}  // namespace polyhedral_exploration
