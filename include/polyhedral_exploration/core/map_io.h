// Saving and loading the world map: one PLY file (typed polyhedron format, double coordinates),
// the blocks' meshes one after another, each face and vertex tagged with its block; written
// atomically. Loading rebuilds every block exactly as it was in memory, so a loaded map continues
// as if it had never stopped.
#pragma once

#include <string>

#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

void saveMap(const std::string& path, const WorldMap& map);

// Throws std::runtime_error with the path and reason for an unreadable file or one whose blocks
// are not closed polyhedra; the block grid (size and shift) comes from the file.
WorldMap loadMap(const std::string& path, WorldMapConfig config = WorldMapConfig());

}  // namespace polyhedral_exploration
