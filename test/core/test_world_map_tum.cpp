// World map on the shipped real frames: all integrate, the same views converge, a bad block grid
// is refused, the same scans give the same map under any malloc settings.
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

// keyframe rule picks the new views (scans are computed only for those), every one of them
// integrates without a failed union, and every block is valid at the end.
TEST(WorldMapTum, AllShippedFramesIntegrateWithoutFailure) {
  const TumSequence sequence = readTumSequence(PE_TUM_DIR);
  ASSERT_EQ(sequence.frames.size(), 200u);
  ScanOptions build_map_defaults;  // the scan configuration of build_map and the mapper nodelet
  build_map_defaults.finishForMap();
  MappingPipeline pipeline(build_map_defaults.config, WorldMap());
  int keyframes = 0, repairs = 0, pieces = 0, clip_fallbacks = 0, welds_refused = 0;
  for (size_t i = 0; i < sequence.frames.size(); ++i) {
    const TumFrame& frame = sequence.frames[i];
    DepthImage depth;
    const FrameReport report = pipeline.process(
        [&]() -> const DepthImage& { return depth = readTumDepthPng(frame.depth_path); },
        PinholeIntrinsics(), frame.T_world_camera);
    if (!report.scanned) {  // a view the map has (tested for news, not scanned)
      EXPECT_EQ(report.status.rfind("ok: no new view", 0), 0u)
          << "frame " << i << ": " << report.status;
      continue;
    }
    EXPECT_TRUE(report.ok) << "frame " << i << ": " << report.status;
    EXPECT_TRUE(report.integration.keyframe || !report.ok)
        << "frame " << i << ": a new view is unioned";
    EXPECT_FALSE(pipeline.map().isNewView(frame.T_world_camera))
        << "frame " << i << ": now a known view";
    keyframes += report.integration.keyframe ? 1 : 0;
    repairs += report.integration.rounding_repairs;
    pieces += report.integration.blocks_changed;
    clip_fallbacks += report.integration.clip_fallbacks;
    welds_refused += report.integration.welds_refused;
  }
  std::printf(
      "%d keyframes, %d rounded unions repaired, %d of %d block pieces cut by the "
      "corefinement\n",
      keyframes, repairs, clip_fallbacks, pieces);
  EXPECT_GE(keyframes, 12);
  // The scans are cut into their block pieces by clipToBox, not by the corefinement it falls back
  // to (0 of ~90 pieces today; a clipper that always gave up would leave the map as it is, only
  // slower).
  EXPECT_LE(clip_fallbacks * 20, pieces);
  // No block keeps a cluster of vertices an ulp apart silently (see vertex_welding.h).
  EXPECT_LE(blocksWithShortEdges(pipeline.map()), welds_refused);
  expectValidBlocks(pipeline.map());
  EXPECT_GT(pipeline.map().stats().obstacle_area_m2, 1.0);
}

// A static scene observed again and again converges instead of growing: five real views, unioned
// four rounds over (keyframe rule off, so every one is unioned every time), and the map takes new
// views afterwards. Each half of the fix fails it alone:
//  - observed surface near a frontier of the map counted as news also inside its free space, so
//    every round re-unioned the same views: 3,140 faces after the fourth round against 2,626 after
//    the first;
//  - without welding (vertex_welding.h), clusters of vertices an ulp apart piled up in two blocks,
//    and the unions of the new views in one of them all failed. (Before both, every union of one
//    block failed from the third round on.)
TEST(WorldMapTum, SameViewsUnionedAgainAndAgainConverge) {
  const TumSequence sequence = readTumSequence(PE_TUM_DIR);
  ASSERT_EQ(sequence.frames.size(), 200u);
  ScanOptions build_map_defaults;
  build_map_defaults.finishForMap();
  std::vector<Polyhedron> scans;
  std::vector<Eigen::Isometry3d> poses;
  for (int index : {0, 5, 10, 15, 19}) {
    const TumFrame& frame = sequence.frames[index];
    scans.push_back(scanToPolyhedron(readTumDepthPng(frame.depth_path), PinholeIntrinsics(),
                                     frame.T_world_camera, build_map_defaults.config)
                        .polyhedron);
    poses.push_back(frame.T_world_camera);
  }
  WorldMapConfig every_scan;
  every_scan.keyframe_distance = 0.0;
  every_scan.keyframe_angle = 0.0;
  WorldMap map(every_scan);
  std::vector<int> faces_after_round;
  double volume_after_first_round = 0.0;
  int failed = 0, welds_refused = 0;
  for (int round = 0; round < 4; ++round) {
    for (size_t k = 0; k < scans.size(); ++k) {
      const IntegrationReport report = map.integrate(scans[k], poses[k]);
      if (!report.ok) {
        ++failed;
        std::printf("round %d, view %zu rejected: %s\n", round, k, report.status.c_str());
      }
      welds_refused += report.welds_refused;
    }
    faces_after_round.push_back(map.stats().faces);
    if (round == 0) volume_after_first_round = map.stats().volume_m3;
    std::printf("round %d: %d faces, %.3f m^3\n", round, faces_after_round.back(),
                map.stats().volume_m3);
  }
  EXPECT_LE(failed, 1);
  EXPECT_LE(faces_after_round.back(), 1.15 * faces_after_round.front());
  EXPECT_LE(map.stats().volume_m3, 1.05 * volume_after_first_round);
  expectValidBlocks(map);
  // A block keeps an edge shorter than the weld length only where a weld was refused (and
  // reported).
  EXPECT_LE(blocksWithShortEdges(map), welds_refused);
  // New views still integrate.
  map.setConfig(WorldMapConfig());
  MappingPipeline pipeline(build_map_defaults.config, std::move(map));
  int new_views = 0;
  for (size_t i = 20; i < 60; ++i) {
    const TumFrame& frame = sequence.frames[i];
    DepthImage depth;
    const FrameReport report = pipeline.process(
        [&]() -> const DepthImage& { return depth = readTumDepthPng(frame.depth_path); },
        PinholeIntrinsics(), frame.T_world_camera);
    if (!report.scanned) continue;
    EXPECT_TRUE(report.ok) << "frame " << i << ": " << report.status;
    ++new_views;
  }
  EXPECT_GE(new_views, 2);
}

// A bad block grid stops build_map before any frame, with one line naming the switch (a usage
// mistake: exit status 2).
TEST(WorldMapTum, BuildMapRefusesABadBlockGrid) {
  const std::string path = tempPath("bad_grid.ply");
  const std::pair<const char*, int> cases[] = {
      {"--block-grid-shift 1.5", 2}, {"--block-grid-shift x", 2}, {"--block-size 0.001", 2}};
  for (const auto& c : cases) {
    const testing::CliRun run = testing::runCli(
        PE_BUILD_MAP, std::string(PE_TUM_DIR) + " --max-frames 1 --output " + path + " " + c.first);
    EXPECT_EQ(run.status, c.second) << c.first << ": " << run.output;
    EXPECT_NE(run.output.find("block"), std::string::npos) << run.output;
    std::ifstream written(path);
    EXPECT_FALSE(written.good()) << c.first << " wrote a map";
  }
}

// --save-scans makes its folder before the first frame; a folder it cannot make stops build_map
// with one line (bad input: exit status 1) instead of a failure in every frame.
TEST(WorldMapTum, BuildMapMakesTheScansFolderOrRefusesIt) {
  const std::string map = tempPath("scans_map.ply");
  const std::string folder = tempPath("scans_made") + "/inner";
  const testing::CliRun made =
      testing::runCli(PE_BUILD_MAP, std::string(PE_TUM_DIR) + " --max-frames 1 --output " + map +
                                        " --save-scans " + folder);
  ASSERT_EQ(made.status, 0) << made.output;
  EXPECT_TRUE(std::ifstream(folder + "/scan_0000.ply").good()) << made.output;
  const testing::CliRun refused =
      testing::runCli(PE_BUILD_MAP, std::string(PE_TUM_DIR) + " --max-frames 1 --output " + map +
                                        " --save-scans " + map + "/inside_a_file");
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("--save-scans"), std::string::npos) << refused.output;
  EXPECT_EQ(testing::lineCount(refused.output), 1) << refused.output;
}

// build_map on the first 60 shipped frames gives the same map under four malloc settings. The
// corefinement numbers its output by heap addresses, and the re-simplification breaks ties by
// index: without renumbering each union's result by its geometry (canonicalMesh) the four maps
// came out with 3,600, 3,488, 3,600 and 3,516 faces (this test fails then). With it they have the
// same faces and are most often the same file, but not always: CGAL's corefinement orders some of
// its work by box addresses, and on some memory layouts triangulates a union differently (with
// GLIBC_TUNABLES=glibc.malloc.arena_max=1:glibc.malloc.top_pad=1048576 the same 3,528 faces are
// triangulated otherwise; in one run of .ci/run two of the four files differed). So the maps must
// agree in faces, obstacle area and volume to 0.5%, not byte for byte.
TEST(WorldMapTum, SameScansGiveTheSameMapUnderMallocSettings) {
  const char* settings[] = {"", "glibc.malloc.mmap_threshold=4096", "glibc.malloc.perturb=85",
                            "glibc.malloc.tcache_count=0"};
  MapStats reference;
  for (const char* setting : settings) {
    const std::string path = tempPath("malloc_map.ply");
    const testing::CliRun run =
        testing::runCli(std::string("GLIBC_TUNABLES=") + setting + " " + PE_BUILD_MAP,
                        std::string(PE_TUM_DIR) + " --max-frames 60 --output " + path);
    ASSERT_EQ(run.status, 0) << run.output;
    const MapStats stats = loadMap(path).stats();
    std::remove(path.c_str());
    ASSERT_GT(stats.faces, 0);
    if (reference.faces == 0) {
      reference = stats;
      continue;
    }
    EXPECT_NEAR(stats.faces, reference.faces, 0.005 * reference.faces)
        << "GLIBC_TUNABLES=" << setting;
    EXPECT_NEAR(stats.obstacle_area_m2, reference.obstacle_area_m2,
                0.005 * reference.obstacle_area_m2)
        << "GLIBC_TUNABLES=" << setting;
    EXPECT_NEAR(stats.volume_m3, reference.volume_m3, 0.005 * reference.volume_m3)
        << "GLIBC_TUNABLES=" << setting;
  }
}

}  // namespace
}  // namespace polyhedral_exploration
