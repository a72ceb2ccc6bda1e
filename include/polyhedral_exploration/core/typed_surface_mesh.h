// CGAL Surface_mesh with a face type per face: the representation of the world map's blocks, and
// conversions from and to the plain Polyhedron.
#pragma once

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>

#include "polyhedral_exploration/core/face_type.h"
#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using FaceTypeMap = SurfaceMesh::Property_map<SurfaceMesh::Face_index, uint8_t>;
// Exact constructions, for unions that double precision cannot round safely.
using ExactKernel = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactMesh = CGAL::Surface_mesh<ExactKernel::Point_3>;

// Name of the face type property (uint8_t, FaceType codes) on either kind of mesh.
constexpr const char* kFaceTypePropertyName = "f:type";

// The face type property of `mesh` (created, as obstacle, if missing).
FaceTypeMap faceTypeMap(SurfaceMesh& mesh);
FaceType faceTypeOf(const SurfaceMesh& mesh, SurfaceMesh::Face_index f);

// Throws std::invalid_argument when the faces do not form a polygon mesh (non-manifold edges or
// vertices, inconsistent orientation).
SurfaceMesh toSurfaceMesh(const Polyhedron& polyhedron);

// Vertices and faces in index order (the mesh must have no removed elements: collect garbage).
Polyhedron toPolyhedron(const SurfaceMesh& mesh);

// Memory of a Surface_mesh in bytes: points, connectivity and the face types.
size_t memoryBytes(const SurfaceMesh& mesh);

}  // namespace polyhedral_exploration
