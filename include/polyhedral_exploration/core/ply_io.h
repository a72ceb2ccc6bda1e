// PLY files of typed polyhedra: vertex `float x, y, z`; face `list uchar int vertex_indices` and
// `uchar type` with the FaceType codes (0 obstacle, 1 frontier-far, 2 frontier-side,
// 3 frontier-occlusion). Readable by MeshLab and Open3D.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

enum class PlyEncoding { kBinaryLittleEndian, kAscii };

// What a PLY file may carry beside a typed polyhedron (the world map uses it).
struct PlyExtras {
  bool double_precision = false;  // vertex coordinates as double (written); read either way
  std::vector<std::string> comments;
  // Integer properties, one value per vertex / per face, in element order.
  std::vector<std::pair<std::string, std::vector<int32_t>>> vertex_ints, face_ints;

  const std::vector<int32_t>* faceInts(const std::string& name) const;
  const std::vector<int32_t>* vertexInts(const std::string& name) const;
};

// Writes atomically: to a temporary file beside `path`, then renamed over it, so a reader (or a
// crash) never sees a half-written file. Throws std::runtime_error with the path and reason.
void writePolyhedronPly(const std::string& path, const Polyhedron& polyhedron,
                        PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian,
                        const PlyExtras* extras = nullptr);

// What the reader does with a face of more than three corners.
enum class PlyPolygons {
  kRefuse,          // an error: typed polyhedra and maps are triangle meshes
  kFanTriangulate,  // a fan from its first corner (scene meshes)
};

// Reads ascii or binary_little_endian PLY with triangle faces (x, y, z as float or double).
// Faces without a `type` property are read as obstacles and *has_types is set false. Other
// scalar vertex and face properties go to *extras (as integers) when given, with the comments.
// Throws std::runtime_error with the path and reason.
Polyhedron readPolyhedronPly(const std::string& path, bool* has_types = nullptr,
                             PlyExtras* extras = nullptr,
                             PlyPolygons polygons = PlyPolygons::kRefuse);

}  // namespace polyhedral_exploration
