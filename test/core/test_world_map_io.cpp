// World map: save and load (a continued run equals an uninterrupted one, broken files refused,
// clusters welded, the block grid kept), and config validation.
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
#include "../common/world_map_checks.h"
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
namespace {

using testing::allOf;
using testing::blocksWithShortEdges;
using testing::boxPolyhedron;
using testing::expectValidBlocks;
using testing::fileBytes;
using testing::RoomScans;
using testing::tempPath;

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

// The same map to within `relative`: volume and areas.
// Same blocks; volume within `relative`, and the obstacle and frontier areas within
// `area_relative`.
void expectSameMap(const WorldMap& a, const WorldMap& b, double relative, double area_relative) {
  const MapStats x = a.stats(), y = b.stats();
  EXPECT_EQ(x.blocks, y.blocks);
  EXPECT_NEAR(x.volume_m3, y.volume_m3, relative * x.volume_m3);
  EXPECT_NEAR(x.obstacle_area_m2, y.obstacle_area_m2, area_relative * x.obstacle_area_m2);
  EXPECT_NEAR(x.frontier_area_m2, y.frontier_area_m2, area_relative * x.frontier_area_m2);
}

TEST(WorldMap, SaveLoadContinueEqualsUninterruptedRun) {
  const RoomScans room;
  WorldMapConfig config;
  config.keyframe_distance = 0.05;
  config.keyframe_angle = 5.0;
  std::vector<Polyhedron> scans;
  for (int k = 0; k < 6; ++k) scans.push_back(room.scan(k));

  WorldMap uninterrupted(config);
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(uninterrupted.integrate(scans[k], room.pose(k)).ok);

  const std::string half = tempPath("half.ply"), again = tempPath("again.ply");
  WorldMap first_half(config);
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(first_half.integrate(scans[k], room.pose(k)).ok);
  saveMap(half, first_half);
  WorldMap loaded = loadMap(half, config);
  saveMap(again, loaded);
  ASSERT_EQ(loaded.blocks().size(), first_half.blocks().size());
  for (const auto& entry : first_half.blocks()) {
    const Polyhedron saved = toPolyhedron(entry.second),
                     restored = toPolyhedron(loaded.blocks().at(entry.first));
    EXPECT_TRUE(saved.vertices == restored.vertices && saved.faces == restored.faces &&
                saved.face_types == restored.face_types)
        << "block (" << entry.first.x << ", " << entry.first.y << ", " << entry.first.z
        << ") changed on reload";
  }
  EXPECT_EQ(loaded.keyframes().size(), first_half.keyframes().size());
  for (int k = 3; k < 6; ++k) ASSERT_TRUE(loaded.integrate(scans[k], room.pose(k)).ok);
  // The bar is the same bytes. A loaded map is block for block what was saved (above), but two
  // runs over the same scans in one process do not yet give identical unions: CGAL's corefinement
  // orders its work partly by memory address, so the result depends on the heap's history (alone
  // this test differs by ~0.1% of the volume; after the other tests in one process, up to 1.4% of
  // the frontier area). So this checks 1% of the volume and 3% of the areas.
  expectSameMap(uninterrupted, loaded, 0.01, 0.03);
  for (const auto& path : {half, again}) std::remove(path.c_str());
}

TEST(WorldMap, LoadRejectsBrokenFiles) {
  const std::string path = tempPath("broken.ply");
  {
    std::ofstream out(path);
    out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nend_header\n1\n";
  }
  EXPECT_THROW(loadMap(path), std::runtime_error);
  EXPECT_THROW(loadMap(tempPath("missing.ply")), std::runtime_error);
  // A block that is closed, manifold and intersection-free but has an inside-out piece outside the
  // rest (no union of it would succeed): refused with the block and the reason.
  Polyhedron block = boxPolyhedron({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, allOf(FaceType::kObstacle));
  const Polyhedron piece =
      boxPolyhedron({1.2, 0.0, 0.0}, {1.7, 0.5, 0.5}, allOf(FaceType::kFrontierFar));
  const int offset = block.vertexCount();
  block.vertices.insert(block.vertices.end(), piece.vertices.begin(), piece.vertices.end());
  for (int f = 0; f < piece.faceCount(); ++f) {
    block.faces.push_back({piece.faces[f][0] + offset, piece.faces[f][2] + offset,
                           piece.faces[f][1] + offset});  // reversed: inside out
    block.face_types.push_back(piece.face_types[f]);
  }
  WorldMap inside_out;
  inside_out.restore({{inside_out.grid().keyOf(0.5, 0.5, 0.5), toSurfaceMesh(block)}}, {});
  saveMap(path, inside_out);
  try {
    loadMap(path);
    FAIL() << "a block with an inside-out piece was loaded";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("block (-1, -1, -1)"), std::string::npos) << what;
    EXPECT_NE(what.find("does not bound a volume"), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

// A map saved with a cluster of vertices an ulp apart in a block (as maps were before blocks were
// welded) is healed on load: the block comes back welded, the solid the same.
TEST(WorldMap, LoadWeldsClustersOfVerticesAnUlpApart) {
  const std::string path = tempPath("cluster.ply");
  Polyhedron block = boxPolyhedron({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}, allOf(FaceType::kObstacle));
  testing::insertVertexOnEdge(0, 4, 1e-15, &block);
  WorldMap saved;
  const BlockKey key = saved.grid().keyOf(1.0, 1.0, 1.0);
  saved.restore({{key, toSurfaceMesh(block)}}, {});
  ASSERT_LT(shortestEdge(toPolyhedron(saved.blocks().at(key))), kWeldEdgeM);
  saveMap(path, saved);
  const WorldMap loaded = loadMap(path);
  std::remove(path.c_str());
  const Polyhedron welded = toPolyhedron(loaded.blocks().at(key));
  EXPECT_EQ(welded.faceCount(), 12);
  EXPECT_DOUBLE_EQ(shortestEdge(welded), 1.0);
  EXPECT_NEAR(loaded.stats().volume_m3, 1.0, 1e-12);
  expectValidBlocks(loaded);
}

// Writes `text` to `path`.
void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A map of the unit cube [0, 1]^3 on 2 m blocks shifted by `shift` block edges.
WorldMap unitCubeMap(double shift) {
  WorldMapConfig config = testing::unionEverythingConfig(2.0);
  config.block_grid_shift = shift;
  WorldMap map(config);
  EXPECT_TRUE(
      map.integrate(boxPolyhedron({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, allOf(FaceType::kObstacle)),
                    Eigen::Isometry3d::Identity())
          .ok);
  return map;
}

TEST(WorldMap, ASavedMapKeepsItsBlockGrid) {
  const std::string path = tempPath("grid.ply"), edited = tempPath("grid_edited.ply");
  const WorldMap map = unitCubeMap(0.25);
  ASSERT_EQ(map.blocks().size(), 2u * 2u * 2u);  // walls at x, y, z = 0.5
  saveMap(path, map);
  const WorldMap loaded = loadMap(path);  // default config: the grid comes from the file
  EXPECT_EQ(loaded.config().block_size, 2.0);
  EXPECT_EQ(loaded.config().block_grid_shift, 0.25);
  EXPECT_THROW(
      {
        WorldMapConfig other = loaded.config();
        other.block_grid_shift = 0.5;
        WorldMap copy = loaded;
        copy.setConfig(other);
      },
      std::invalid_argument);

  // Maps saved before the grid could shift have no such comment: their walls are at multiples of
  // the block size.
  saveMap(path, unitCubeMap(0.0));
  std::string without = fileBytes(path);
  const std::string unshifted = "comment block_grid_shift 0\n";
  ASSERT_NE(without.find(unshifted), std::string::npos);
  without.erase(without.find(unshifted), unshifted.size());
  writeText(edited, without);
  const WorldMap old = loadMap(edited);
  EXPECT_EQ(old.config().block_grid_shift, 0.0);
  EXPECT_EQ(old.blocks().size(), 1u);

  saveMap(path, map);
  const std::string text = fileBytes(path);
  const std::string comment = "comment block_grid_shift 0.25\n";
  const size_t at = text.find(comment);
  ASSERT_NE(at, std::string::npos);
  // A bad value is refused with the file and the reason; so is a grid the blocks do not fit.
  for (const char* bad : {"comment block_grid_shift x\n", "comment block_grid_shift 1.5\n",
                          "comment block_grid_shift 0.75\n"}) {
    std::string broken = text;
    broken.replace(at, comment.size(), bad);
    writeText(edited, broken);
    try {
      loadMap(edited);
      ADD_FAILURE() << "loaded with " << bad;
    } catch (const std::runtime_error& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(edited), std::string::npos) << what;
      EXPECT_NE(what.find("block_grid_shift"), std::string::npos) << what;
    }
  }
  for (const auto& p : {path, edited}) std::remove(p.c_str());
}

TEST(WorldMap, ConfigValidationNamesTheField) {
  struct Bad {
    const char* field;
    double WorldMapConfig::*member;
    double value;
  };
  const Bad bad[] = {
      {"block_size", &WorldMapConfig::block_size, -1.0},
      {"block_grid_shift", &WorldMapConfig::block_grid_shift, 1.0},
      {"block_grid_shift", &WorldMapConfig::block_grid_shift, -0.5},
      {"boundary_simplify_tolerance", &WorldMapConfig::boundary_simplify_tolerance, -0.01},
      {"collapse_deviation_factor", &WorldMapConfig::collapse_deviation_factor, -1.0},
      {"min_region_area", &WorldMapConfig::min_region_area,
       std::numeric_limits<double>::quiet_NaN()},
      {"keyframe_news_fraction", &WorldMapConfig::keyframe_news_fraction, 1.5},
      {"keyframe_news_fraction", &WorldMapConfig::keyframe_news_fraction, -0.1},
      {"block_size", &WorldMapConfig::block_size, 0.001},  // minutes and gigabytes a scan
      {"max_coordinate", &WorldMapConfig::max_coordinate, 0.0},
      {"integration_timeout", &WorldMapConfig::integration_timeout, -1.0},
      {"change_tolerance", &WorldMapConfig::change_tolerance, 1e300},
  };
  for (const Bad& entry : bad) {
    WorldMapConfig config;
    config.*entry.member = entry.value;
    try {
      WorldMap map(config);
      ADD_FAILURE() << entry.field << " = " << entry.value << " was accepted";
    } catch (const std::invalid_argument& error) {
      // One line: the field, its value and the allowed range.
      EXPECT_NE(std::string(error.what()).find(entry.field), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("allowed"), std::string::npos) << error.what();
    }
  }
}

}  // namespace
}  // namespace polyhedral_exploration
