// What a map holds within a box (the exploration bounds): the volume of its free space and the
// areas of its obstacle and frontier faces there.
#pragma once

#include <Eigen/Geometry>

#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

struct MeasuresWithin {
  double volume_m3 = 0.0;         // of the known free space inside the box
  double obstacle_area_m2 = 0.0;  // of the obstacle faces' parts inside the box
  double frontier_area_m2 = 0.0;  // of the frontier faces' parts inside the box
  int approximated_blocks = 0;    // blocks whose clipped volume fell back to a sampled estimate

  MeasuresWithin& operator+=(const MeasuresWithin& other) {
    volume_m3 += other.volume_m3;
    obstacle_area_m2 += other.obstacle_area_m2;
    frontier_area_m2 += other.frontier_area_m2;
    approximated_blocks += other.approximated_blocks;
    return *this;
  }
};

// Per-block measures kept between calls, by block revision (WorldMap::blockRevision): a map
// measured again and again (an exploration's progress) recomputes only the blocks that changed.
struct MeasureCache {
  Eigen::AlignedBox3d box;
  std::map<BlockKey, std::pair<uint64_t, MeasuresWithin>> blocks;
};

// Clips every block to `box` (box_clipping.h; a block the clip leaves to the corefinement is
// clipped by CGAL's PMP::clip, or failing that estimated by sampling every 5 cm, and counted)
// and every face to it. An empty box measures the whole map. `cache` (optional) is used and
// updated.
MeasuresWithin measureWithin(const WorldMap& map, const Eigen::AlignedBox3d& box,
                             MeasureCache* cache = nullptr);

}  // namespace polyhedral_exploration
