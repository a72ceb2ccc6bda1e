// A scene for the simulator and the evaluation: triangles in metres, z up (the building meshes in
// ../shared/data/scenes, the procedural scenes of scripts/make_scene), read from PLY, OBJ or STL.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/rigid_pose.h"

namespace polyhedral_exploration {

struct SceneMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;

  Eigen::AlignedBox3d bounds() const;  // of the vertices the triangles use
  double area() const;                 // square metres
};

// Reads a scene by its extension: .ply (ascii or binary little-endian; polygons are fanned),
// .obj (`v` and `f` lines, polygons fanned, negative indices allowed) or .stl (ascii or binary).
// Degenerate triangles are dropped. Throws std::runtime_error naming the file and the reason
// (unreadable, unknown extension, malformed or truncated, no triangle, a coordinate that is not
// finite or lies beyond max_coordinate_m of the origin).
SceneMesh readSceneMesh(const std::string& path, double max_coordinate_m = kDefaultMaxCoordinateM);

// Adds a ground plane at z = 0 (two triangles) reaching margin_m beyond the scene's bounds in x
// and y: the floor Gazebo worlds stand on, which the building meshes leave out.
void addGroundPlane(SceneMesh* scene, double margin_m = 50.0);

}  // namespace polyhedral_exploration
