// Frontier faces of the map that a later scan observes as surface take the obstacle type.
//
// The union leaves a block alone where the scan lies inside its free space (the news test, the
// settling of scan vertices into the map), so a frontier face mapped at a surface would stay a
// frontier however often that surface is seen again: missing data closed at the depth beside it,
// or a surface seen edge-on and then head-on. Such faces are retyped, not re-unioned: only their
// type changes, the geometry stays as it is.
#pragma once

#include <memory>
#include <vector>

#include "polyhedral_exploration/core/polyhedron.h"
#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {

class ObservedSurface {
 public:
  // The obstacle faces of `scan` (world frame).
  explicit ObservedSurface(const Polyhedron& scan);
  ~ObservedSurface();
  ObservedSurface(const ObservedSurface&) = delete;
  ObservedSurface& operator=(const ObservedSurface&) = delete;

  // The frontier faces of `block` whose corners, edge midpoints and centroid all lie within
  // `tolerance` (metres) of the observed surface.
  std::vector<SurfaceMesh::Face_index> observedFrontiers(const SurfaceMesh& block,
                                                         double tolerance) const;

 private:
  struct Tree;
  std::vector<Kernel::Triangle_3> triangles_;
  std::unique_ptr<Tree> tree_;
};

// Gives `faces` of `block` the obstacle type.
void markObserved(const std::vector<SurfaceMesh::Face_index>& faces, SurfaceMesh* block);

}  // namespace polyhedral_exploration
