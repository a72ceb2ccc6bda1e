// The world map's block grid: cubes of edge `size_m`, whose walls lie at (k + shift) * size_m on
// every axis (k an integer; metres, world frame). Blocks that share a wall compute it the same way,
// so their wall faces match exactly.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "polyhedral_exploration/core/typed_surface_mesh.h"

namespace polyhedral_exploration {

struct BlockKey {
  int32_t x = 0, y = 0, z = 0;
  bool operator<(const BlockKey& o) const {
    return x != o.x ? x < o.x : (y != o.y ? y < o.y : z < o.z);
  }
  bool operator==(const BlockKey& o) const { return x == o.x && y == o.y && z == o.z; }
  // "(x, y, z)", for messages.
  std::string text() const {
    return "(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + ")";
  }
};

struct BlockGrid {
  double size_m = 4.0;
  double shift = 0.5;  // in block edges, [0, 1)

  // The index along one axis of the blocks holding coordinate c (metres).
  int32_t index(double c) const { return static_cast<int32_t>(std::floor(c / size_m - shift)); }
  // The lower wall of the blocks of index i along one axis (metres); the upper one is wall(i + 1).
  double wall(int32_t i) const { return (i + shift) * size_m; }
  BlockKey keyOf(double x, double y, double z) const { return {index(x), index(y), index(z)}; }
  Kernel::Iso_cuboid_3 cubeOf(const BlockKey& key) const {
    return Kernel::Iso_cuboid_3(wall(key.x), wall(key.y), wall(key.z), wall(key.x + 1),
                                wall(key.y + 1), wall(key.z + 1));
  }
};

}  // namespace polyhedral_exploration
