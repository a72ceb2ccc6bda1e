// PLY files of typed polyhedra: vertex `float x, y, z`; face `list uchar int vertex_indices` and
// `uchar type` with the FaceType codes (0 obstacle, 1 frontier-far, 2 frontier-side,
// 3 frontier-occlusion). Readable by MeshLab and Open3D.
#pragma once

#include <string>

#include "polyhedral_exploration/core/polyhedron.h"

namespace polyhedral_exploration {

enum class PlyEncoding { kBinaryLittleEndian, kAscii };

// Writes atomically: to a temporary file beside `path`, then renamed over it, so a reader (or a
// crash) never sees a half-written file. Throws std::runtime_error with the path and reason.
void writePolyhedronPly(const std::string& path, const Polyhedron& polyhedron,
                        PlyEncoding encoding = PlyEncoding::kBinaryLittleEndian);

// Reads ascii or binary_little_endian PLY with triangle faces (x, y, z as float or double; any
// other properties are skipped). Faces without a `type` property are read as obstacles and
// *has_types is set false. Throws std::runtime_error with the path and reason.
Polyhedron readPolyhedronPly(const std::string& path, bool* has_types = nullptr);

}  // namespace polyhedral_exploration
