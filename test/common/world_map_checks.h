// Helpers shared by the world map's tests: block validity, scratch files, synthetic room scans.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "../common/box_polyhedron.h"
#include "../common/cli_run.h"
#include "../common/synthetic_depth.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/mapping_pipeline.h"
#include "polyhedral_exploration/core/mesh_validation.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/core/vertex_welding.h"
#include "polyhedral_exploration/core/world_map.h"
#include "polyhedral_exploration/tools/scan_options.h"

namespace polyhedral_exploration {
namespace testing {

inline void expectValidBlocks(const WorldMap& map) {
  for (const auto& entry : map.blocks()) {
    const MeshValidity validity = validateMesh(toPolyhedron(entry.second));
    EXPECT_TRUE(validity.closed() && validity.manifold() && validity.degenerate_faces == 0 &&
                !validity.self_intersecting && validity.bounds_volume && validity.volume_m3 > 0.0)
        << "block (" << entry.first.x << ", " << entry.first.y << ", " << entry.first.z
        << "): " << validity.describe();
  }
}

inline std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/pe_world_map_" + name;
}

// Scans of the synthetic room with a box in it, the camera walking a circle and turning.
struct RoomScans {
  testing::BoxScene scene;
  PinholeIntrinsics intrinsics{525.0 / 4, 525.0 / 4, 79.5, 59.5};  // a 160 x 120 camera
  ScanToPolyhedronConfig config;
  RoomScans() {
    scene.obstacles.push_back({{0.6, -0.4, -2.0}, {1.2, 0.3, -0.8}});
    scene.obstacles.push_back({{-1.4, 0.5, -2.0}, {-0.9, 1.1, 0.4}});
    scene.max_range = 3.0;  // the far wall is out of range from some views: missing data, frontier
    config.reduction.target_faces = 400;
    config.reduction.limit =
        std::numeric_limits<double>::infinity();  // stop at the face target only
    config.preparation.frontier_distance = 4.0;
  }
  Eigen::Isometry3d pose(int k) const {
    const double angle = 0.21 * k;
    return testing::lookAlongX(
        Eigen::Vector3d(0.4 * std::cos(0.5 * angle), 0.3 * std::sin(0.5 * angle), 0.1), angle);
  }
  Polyhedron scan(int k) const {
    const Eigen::Isometry3d T = pose(k);
    return scanToPolyhedron(testing::renderDepth(scene, T, intrinsics, 160, 120), intrinsics, T,
                            config)
        .polyhedron;
  }
};

// A view 3 cm from a keyframe is still unioned when its frame sees past the map: a wall in front
// of the camera, then the same wall with a window in it through which the room's far wall shows
// (a third of the frame, 0.6 m beyond the map's free space), then the wall again, 3 cm on. The
// pose rule alone takes the first view only; and the window seen from the first keyframe's very

// Blocks with an edge shorter than the weld length (see vertex_welding.h).
inline int blocksWithShortEdges(const WorldMap& map) {
  int count = 0;
  for (const auto& entry : map.blocks()) {
    count += shortestEdge(toPolyhedron(entry.second)) < kWeldEdgeM ? 1 : 0;
  }
  return count;
}

}  // namespace testing
}  // namespace polyhedral_exploration
