// World map: unions with face types, frontier semantics, the news and change rules, transactional
// failure, many synthetic scans (save and load: test_world_map_io.cpp; real frames:
// test_world_map_tum.cpp).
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
using testing::boxPolyhedron;
using testing::expectValidBlocks;
using testing::fileBytes;
using testing::RoomScans;
using testing::tempPath;

const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

// Area of the surface faces of `type` whose centroid satisfies `where`.
template <class Predicate>
double areaOf(const Polyhedron& surface, FaceType type, Predicate where) {
  double area = 0.0;
  for (int f = 0; f < surface.faceCount(); ++f) {
    if (surface.face_types[f] != type) continue;
    const auto& a = surface.vertices[surface.faces[f][0]];
    const auto& b = surface.vertices[surface.faces[f][1]];
    const auto& c = surface.vertices[surface.faces[f][2]];
    if (where((a + b + c) / 3.0)) area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}
double areaOf(const Polyhedron& surface, FaceType type) {
  return areaOf(surface, type, [](const Eigen::Vector3d&) { return true; });
}

TEST(WorldMap, TwoOverlappingCubesHaveTheExactUnionVolumeAndTypes) {
  for (double block_size : {10.0, 1.0}) {  // inside one block, and split over several
    WorldMap map(testing::unionEverythingConfig(block_size));
    // A's -x face and its top are frontier, the rest obstacle; B is all obstacle.
    auto a_types = allOf(FaceType::kObstacle);
    a_types[0] = FaceType::kFrontierFar;
    a_types[5] = FaceType::kFrontierFar;
    const IntegrationReport first =
        map.integrate(boxPolyhedron({0.25, 0.25, 0.25}, {1.25, 1.25, 1.25}, a_types), kIdentity);
    ASSERT_TRUE(first.ok) << first.status;
    // Into empty blocks: stored as they are, nothing cut.
    EXPECT_EQ(first.intersection_vertices, 0);
    EXPECT_EQ(first.unsimplified_faces, 0);
    const IntegrationReport report = map.integrate(
        boxPolyhedron({0.75, 0.25, 0.25}, {1.75, 1.25, 1.25}, allOf(FaceType::kObstacle)),
        kIdentity);
    ASSERT_TRUE(report.ok) << report.status;
    const MapStats stats = map.stats();
    // B's edges cut A's faces (at least where they cross the diagonals of A's four faces B lies
    // on). Re-simplification only removes faces: where the map is one block, the union that made
    // it had at least its faces (split over blocks, the map also holds blocks no union made).
    EXPECT_GE(report.intersection_vertices, 4);
    if (block_size > 2.0) {
      EXPECT_GE(report.unsimplified_faces, stats.faces);
    }
    EXPECT_NEAR(stats.volume_m3, 1.5, 1e-9) << "block size " << block_size;
    expectValidBlocks(map);
    const Polyhedron surface = map.surface();
    // The frontier left: A's -x face (1 m^2) and the part of A's top B does not cover (0.5 m^2);
    // where the tops coincide (x in [0.75, 1.25]) the obstacle wins.
    EXPECT_NEAR(areaOf(surface, FaceType::kFrontierFar), 1.5, 1e-9);
    EXPECT_NEAR(areaOf(surface, FaceType::kFrontierFar,
                       [](const Eigen::Vector3d& c) { return c.x() > 0.75; }),
                0.0, 1e-9);
    // Obstacle: B's +x face, the +-y faces and the bottom of the 1.5 x 1 x 1 union, and the top
    // where B covers it.
    EXPECT_NEAR(areaOf(surface, FaceType::kObstacle), 1.0 + 2 * 1.5 + 1.5 + 1.0, 1e-9);
    EXPECT_NEAR(stats.obstacle_area_m2, 6.5, 1e-9);
    EXPECT_NEAR(stats.frontier_area_m2, 1.5, 1e-9);
  }
}

TEST(WorldMap, CoveredFrontierDisappearsAndPartlyCoveredFrontierIsSplit) {
  auto types = allOf(FaceType::kObstacle);
  types[1] = FaceType::kFrontierFar;  // +x face of the first scan, at x = 1
  const Polyhedron first = boxPolyhedron({0.1, 0.1, 0.1}, {1.0, 1.0, 1.0}, types);
  {
    WorldMap map(testing::unionEverythingConfig(4.0));
    ASSERT_TRUE(map.integrate(first, kIdentity).ok);
    EXPECT_NEAR(areaOf(map.surface(), FaceType::kFrontierFar), 0.81, 1e-9);
    // The second scan contains the whole frontier face: it is inside known free space now.
    ASSERT_TRUE(
        map.integrate(boxPolyhedron({0.5, 0.0, 0.0}, {2.0, 1.5, 1.5}, allOf(FaceType::kObstacle)),
                      kIdentity)
            .ok);
    EXPECT_NEAR(areaOf(map.surface(), FaceType::kFrontierFar), 0.0, 1e-12);
  }
  {
    WorldMap map(testing::unionEverythingConfig(4.0));
    ASSERT_TRUE(map.integrate(first, kIdentity).ok);
    // The second scan covers the frontier face where y > 0.55: the rest stays frontier.
    ASSERT_TRUE(
        map.integrate(boxPolyhedron({0.5, 0.55, 0.0}, {2.0, 1.5, 1.5}, allOf(FaceType::kObstacle)),
                      kIdentity)
            .ok);
    const Polyhedron surface = map.surface();
    EXPECT_NEAR(areaOf(surface, FaceType::kFrontierFar), 0.9 * 0.45, 1e-9);
    EXPECT_NEAR(areaOf(surface, FaceType::kFrontierFar,
                       [](const Eigen::Vector3d& c) { return c.y() > 0.55; }),
                0.0, 1e-12);
  }
}

// A star-shaped view from `sensor` (looking along +z): an n x n grid of vertices on the rays
// (u, v, 1), u and v in [-0.5, 0.5], at depth(i, j) metres along z, typed type(i, j) per grid quad;
// the grid's border joined to the sensor by frontier-side faces.
template <class Depth, class Type>
Polyhedron viewPolyhedron(const Eigen::Vector3d& sensor, int n, Depth depth, Type type) {
  Polyhedron view;
  auto at = [n](int i, int j) { return 1 + i + n * j; };
  view.vertices.push_back(sensor);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double u = -0.5 + static_cast<double>(i) / (n - 1),
                   v = -0.5 + static_cast<double>(j) / (n - 1);
      view.vertices.push_back(sensor + depth(i, j) * Eigen::Vector3d(u, v, 1.0));
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const FaceType t = type(i, j);
      view.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      view.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
      view.face_types.insert(view.face_types.end(), 2, t);
    }
  }
  // The border, counter-clockwise seen from +z; each edge (p, q) closes with face (q, p, sensor).
  std::vector<int> border;
  for (int i = 0; i + 1 < n; ++i) border.push_back(at(i, 0));
  for (int j = 0; j + 1 < n; ++j) border.push_back(at(n - 1, j));
  for (int i = n - 1; i > 0; --i) border.push_back(at(i, n - 1));
  for (int j = n - 1; j > 0; --j) border.push_back(at(0, j));
  for (size_t k = 0; k < border.size(); ++k) {
    view.faces.push_back({border[(k + 1) % border.size()], border[k], 0});
    view.face_types.push_back(FaceType::kFrontierSide);
  }
  return view;
}

Eigen::Isometry3d sensorAt(const Eigen::Vector3d& position) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = position;
  return pose;
}

// Views unioned wherever they say something new, with the change test and settling at their
// defaults: the configuration of the real map without its keyframe rule and far-frontier erosion;
// block walls at multiples of 4 m, so that the views below lie inside block (0, 0, 0).
WorldMapConfig changeTestConfig() {
  WorldMapConfig config;
  config.block_grid_shift = 0.0;
  config.keyframe_distance = 0.0;
  config.keyframe_angle = 0.0;
  config.far_frontier_erosion = 0.0;
  return config;
}

TEST(WorldMap, SurfaceSeenJustBehindAFrontierIsMapped) {
  // The first view ends at a frontier 1 m away; the second sees a wall 3 cm behind it (less than
  // the change tolerance, so its free space alone would not update the map).
  WorldMap map(changeTestConfig());
  const Eigen::Vector3d sensor(2.0, 2.0, 0.5);
  auto constant = [](double d) { return [d](int, int) { return d; }; };
  auto all = [](FaceType t) { return [t](int, int) { return t; }; };
  ASSERT_TRUE(map.integrate(viewPolyhedron(sensor, 9, constant(1.0), all(FaceType::kFrontierFar)),
                            sensorAt(sensor))
                  .ok);
  EXPECT_NEAR(map.stats().obstacle_area_m2, 0.0, 1e-12);
  const Eigen::Vector3d second(2.03, 2.02, 0.5);
  const IntegrationReport report = map.integrate(
      viewPolyhedron(second, 9, constant(1.03), all(FaceType::kObstacle)), sensorAt(second));
  ASSERT_TRUE(report.ok) << report.status;
  EXPECT_EQ(report.blocks_changed, 1);
  // The wall, 1.03 m x 1.03 m, is in the map (observed vertices never settle onto a frontier).
  EXPECT_GT(map.stats().obstacle_area_m2, 0.9 * 1.03 * 1.03);
  expectValidBlocks(map);
}

TEST(WorldMap, AFrontierAtASurfaceSeenLaterBecomesObservedSurface) {
  // The first view closes missing data at a wall 1.02 m away: a far frontier there. The second
  // sees the wall at 1.0 m, inside the map's free space (no news for the union): the frontier
  // faces within the change tolerance of it take the obstacle type, and the free space stays.
  // Seen 0.1 m nearer (beyond the tolerance), the frontier stays.
  auto constant = [](double d) { return [d](int, int) { return d; }; };
  auto all = [](FaceType t) { return [t](int, int) { return t; }; };
  const Eigen::Vector3d sensor(2.0, 2.0, 0.5), second(2.01, 1.99, 0.5);
  for (const double seen : {1.0, 0.92}) {
    WorldMap map(changeTestConfig());
    ASSERT_TRUE(
        map.integrate(viewPolyhedron(sensor, 9, constant(1.02), all(FaceType::kFrontierFar)),
                      sensorAt(sensor))
            .ok);
    const MapStats before = map.stats();
    const IntegrationReport report = map.integrate(
        viewPolyhedron(second, 9, constant(seen), all(FaceType::kObstacle)), sensorAt(second));
    ASSERT_TRUE(report.ok) << report.status;
    const MapStats after = map.stats();
    expectValidBlocks(map);
    EXPECT_NEAR(after.volume_m3, before.volume_m3, 1e-9) << "only types change";
    if (seen == 1.0) {
      EXPECT_GT(report.faces_retyped, 0);
      EXPECT_EQ(report.blocks_changed, 1);
      EXPECT_GT(after.obstacle_area_m2, 0.9 * 1.02 * 1.02);
    } else {
      EXPECT_EQ(report.faces_retyped, 0);
      EXPECT_NEAR(after.obstacle_area_m2, 0.0, 1e-12);
    }
  }
}

TEST(WorldMap, SurfaceSeenAgainWithinTheToleranceStaysAsMapped) {
  // The second view sees the first one's wall again with +-2 cm of noise on its left half (x < 2)
  // and 0.5 m farther on its right half. Settled, the left half does not touch the mapped wall.
  const Eigen::Vector3d sensor(2.0, 2.0, 0.5), shift(0.03, 0.02, 0.0);
  auto first = viewPolyhedron(
      sensor, 11, [](int, int) { return 1.0; }, [](int, int) { return FaceType::kObstacle; });
  auto second = viewPolyhedron(
      sensor + shift, 11,
      [](int i, int j) { return i <= 5 ? 1.0 + 0.01 * ((i * 7 + j * 3) % 5 - 2) : 1.5; },
      [](int, int) { return FaceType::kObstacle; });
  // Map vertices on the wall's left part (away from the second view's sides, which stick out of
  // the first one's by 2 cm in +y) that are not on the first view's plane (z = 1.5).
  auto movedOnTheLeft = [](const WorldMap& map) {
    int moved = 0;
    const Polyhedron surface = map.surface();
    for (const Eigen::Vector3d& v : surface.vertices) {
      if (v.x() < 1.85 && std::abs(v.y() - 2.0) < 0.4 && v.z() > 1.4 &&
          std::abs(v.z() - 1.5) > 1e-9) {
        ++moved;
      }
    }
    return moved;
  };
  for (double settle_depth : {0.02, 0.0}) {
    WorldMapConfig config = changeTestConfig();
    config.settle_depth = settle_depth;
    WorldMap map(config);
    ASSERT_TRUE(map.integrate(first, sensorAt(sensor)).ok);
    const IntegrationReport report = map.integrate(second, sensorAt(sensor + shift));
    ASSERT_TRUE(report.ok) << report.status;
    EXPECT_EQ(report.blocks_changed, 1);
    expectValidBlocks(map);
    if (settle_depth > 0.0) {
      EXPECT_EQ(movedOnTheLeft(map), 0);
    } else {
      EXPECT_GT(movedOnTheLeft(map), 0) << "unsettled, the noise is unioned into the wall";
    }
  }
}

// Faces of `type` whose centroid lies within `distance` metres of the plane z = 0.
int facesNearZeroHeight(const WorldMap& map, FaceType type, double distance) {
  int count = 0;
  for (const auto& entry : map.blocks()) {
    const Polyhedron block = toPolyhedron(entry.second);
    for (int f = 0; f < block.faceCount(); ++f) {
      const auto& face = block.faces[f];
      const double z = (block.vertices[face[0]].z() + block.vertices[face[1]].z() +
                        block.vertices[face[2]].z()) /
                       3.0;
      count += block.face_types[f] == type && std::abs(z) < distance ? 1 : 0;
    }
  }
  return count;
}

TEST(WorldMap, AFloorAtZeroHeightStaysOffTheBlockWallsByDefault) {
  // A view of a floor at z = 0 with +-2 cm of noise (world frames put z = 0 on the floor). With
  // the walls at multiples of the block size, the noise crosses the wall z = 0 all over the floor
  // and cuts it into pieces on both sides; the default grid, shifted by half a block, keeps it
  // inside one layer of blocks. The solid is the same either way, up to the re-simplification
  // (which keeps walls planar: the floor's area differs by 2%).
  const Eigen::Vector3d sensor(0.7, 0.4, -1.0);  // looking up at the "floor" (along +z)
  const Polyhedron view = viewPolyhedron(
      sensor, 15, [](int i, int j) { return 1.0 + 0.01 * ((i * 7 + j * 3) % 5 - 2); },
      [](int, int) { return FaceType::kObstacle; });
  double volume[2] = {0.0, 0.0}, obstacle_area[2] = {0.0, 0.0};
  for (const double shift : {0.0, 0.5}) {
    WorldMapConfig config = changeTestConfig();
    config.block_grid_shift = shift;
    WorldMap map(config);
    const IntegrationReport report = map.integrate(view, sensorAt(sensor));
    ASSERT_TRUE(report.ok) << report.status;
    expectValidBlocks(map);
    const MapStats stats = map.stats();
    volume[shift > 0.0] = stats.volume_m3;
    obstacle_area[shift > 0.0] = stats.obstacle_area_m2;
    const int walls_at_the_floor = facesNearZeroHeight(map, FaceType::kBlockBoundary, 0.05);
    if (shift > 0.0) {
      EXPECT_EQ(walls_at_the_floor, 0);
      EXPECT_EQ(map.blocks().size(), 1u);
    } else {
      EXPECT_GT(walls_at_the_floor, 0);
      EXPECT_GT(map.blocks().size(), 1u);
    }
  }
  EXPECT_NEAR(volume[1], volume[0], 0.01 * volume[0]);
  EXPECT_NEAR(obstacle_area[1], obstacle_area[0], 0.03 * obstacle_area[0]);
}

TEST(WorldMap, NewsSmallerThanTheMinimumChangeAreaLeavesTheBlockAsItWas) {
  // A unit cube of free space, then a 12 cm square bar reaching 12 cm out of its +x face: beyond
  // the 5 cm tolerance, ~0.05 m^2 of the bar's surface is news (its end and four 7 cm strips),
  // under the default minimum change area (0.1 m^2) and over 0.02 m^2. Then a box doubling the
  // cube's length: square metres of news.
  const auto obstacle = allOf(FaceType::kObstacle);
  const Polyhedron cube = boxPolyhedron({0.25, 0.25, 0.25}, {1.25, 1.25, 1.25}, obstacle);
  const Polyhedron bar = boxPolyhedron({0.75, 0.6, 0.6}, {1.37, 0.72, 0.72}, obstacle);
  const Polyhedron wide = boxPolyhedron({0.75, 0.25, 0.25}, {1.75, 1.25, 1.25}, obstacle);
  for (double min_change_area : {WorldMapConfig().min_change_area, 0.02}) {
    WorldMapConfig config = changeTestConfig();
    config.block_size = 10.0;
    // The volumes stay exact: no settling; no re-simplification, so that only the area rule acts
    // here (re-simplified, see ReSimplificationKeepsASmallBarBesideLargeFaces).
    config.settle_depth = 0.0;
    config.simplify_tolerance = 0.0;
    config.min_change_area = min_change_area;
    WorldMap map(config);
    ASSERT_TRUE(map.integrate(cube, kIdentity).ok);
    const Polyhedron before = map.surface();
    const IntegrationReport small = map.integrate(bar, kIdentity);
    ASSERT_TRUE(small.ok) << small.status;
    if (min_change_area > 0.05) {
      EXPECT_EQ(small.blocks_changed, 0) << "min_change_area " << min_change_area;
      const Polyhedron after = map.surface();
      EXPECT_EQ(after.vertices, before.vertices);
      EXPECT_EQ(after.faces, before.faces);
    } else {
      EXPECT_EQ(small.blocks_changed, 1) << "min_change_area " << min_change_area;
      EXPECT_NEAR(map.stats().volume_m3, 1.0 + 0.12 * 0.12 * 0.12, 1e-9);
    }
    const IntegrationReport large = map.integrate(wide, kIdentity);
    ASSERT_TRUE(large.ok) << large.status;
    EXPECT_EQ(large.blocks_changed, 1) << "min_change_area " << min_change_area;
    EXPECT_NEAR(map.stats().volume_m3, 1.5, 1e-9);  // the bar lies inside the box
    expectValidBlocks(map);
  }
}

// The unit cube and 12 cm bar of the test above, unioned into `map` one after the other with
// re-simplification; the bar's report.
IntegrationReport unionCubeThenBar(WorldMap* map) {
  const auto obstacle = allOf(FaceType::kObstacle);
  const IntegrationReport cube =
      map->integrate(boxPolyhedron({0.25, 0.25, 0.25}, {1.25, 1.25, 1.25}, obstacle), kIdentity);
  EXPECT_TRUE(cube.ok) << cube.status;
  return map->integrate(boxPolyhedron({0.75, 0.6, 0.6}, {1.37, 0.72, 0.72}, obstacle), kIdentity);
}
WorldMapConfig cubeThenBarConfig() {
  WorldMapConfig config = changeTestConfig();
  config.block_size = 10.0;
  config.settle_depth = 0.0;
  config.min_change_area = 0.02;
  config.measure_simplification = true;
  return config;
}
constexpr double kCubeThenBarObstacleM2 = 6.0 + 4 * 0.12 * 0.12;  // minus the bar's foot, plus it
constexpr double kCubeThenBarM3 = 1.0 + 0.12 * 0.12 * 0.12;

TEST(WorldMap, ReSimplificationKeepsASmallBarBesideLargeFaces) {
  // The quadric's tolerance is an area-weighted RMS distance, dominated here by the cube's square
  // metre faces: by it alone, a collapse at the bar's root cut a 12 cm wedge off the bar
  // (1.00144 m^3). The bound on each collapse's worst point
  // (SimplifyTolerance::collapse_deviation_factor) keeps the bar whole.
  WorldMap map(cubeThenBarConfig());
  const IntegrationReport report = unionCubeThenBar(&map);
  ASSERT_TRUE(report.ok) << report.status;
  EXPECT_EQ(report.blocks_changed, 1);
  EXPECT_LT(map.stats().faces, report.unsimplified_faces);  // the simplification did collapse
  EXPECT_NEAR(map.stats().volume_m3, kCubeThenBarM3, 1e-9);
  // The measurement sees the whole obstacle surface, and none of it moved.
  EXPECT_NEAR(report.simplification_measured_m2, kCubeThenBarObstacleM2, 1e-6);
  EXPECT_EQ(report.simplification_beyond_m2, 0.0);
  EXPECT_LT(report.simplification_max_m, 1e-9);
  expectValidBlocks(map);
  // Without the bound the scene shows what it is for: the wedge goes, and the measurement sees it.
  WorldMapConfig unbounded = cubeThenBarConfig();
  unbounded.collapse_deviation_factor = 0.0;
  WorldMap rms_only(unbounded);
  const IntegrationReport cut = unionCubeThenBar(&rms_only);
  ASSERT_TRUE(cut.ok) << cut.status;
  EXPECT_LT(rms_only.stats().volume_m3, kCubeThenBarM3 - 1e-4);
  EXPECT_GT(cut.simplification_max_m, 3 * unbounded.simplify_tolerance);
}

TEST(WorldMap, SimplificationMeasurementReportsTheSurfaceThatMoved) {
  // Under a 20 cm tolerance the simplification may flatten the bar, and the measurement must then
  // see the bar's surface away from the result (by up to its 12 cm length).
  WorldMapConfig config = cubeThenBarConfig();
  config.simplify_tolerance = 0.2;
  config.frontier_simplify_tolerance = 0.2;
  WorldMap map(config);
  const IntegrationReport report = unionCubeThenBar(&map);
  ASSERT_TRUE(report.ok) << report.status;
  ASSERT_GT(kCubeThenBarM3 - map.stats().volume_m3, 1e-5)
      << "the bar was kept: nothing for the measurement to see";
  EXPECT_GT(report.simplification_max_m, 0.01);
  EXPECT_LE(report.simplification_max_m, 0.12 * std::sqrt(3.0) + 1e-9);
  EXPECT_EQ(report.simplification_beyond_m2, 0.0);  // nothing beyond the 20 cm tolerance
  EXPECT_NEAR(report.simplification_measured_m2, kCubeThenBarObstacleM2, 1e-6);
  // Measuring changes nothing: the same map without it.
  config.measure_simplification = false;
  WorldMap unmeasured(config);
  const IntegrationReport plain = unionCubeThenBar(&unmeasured);
  EXPECT_EQ(plain.simplification_measured_m2, 0.0);
  EXPECT_EQ(unmeasured.surface().vertices, map.surface().vertices);
  EXPECT_EQ(unmeasured.surface().faces, map.surface().faces);
}

TEST(WorldMap, RejectedScanLeavesTheMapByteIdentical) {
  WorldMap map(testing::unionEverythingConfig(1.0));
  ASSERT_TRUE(
      map.integrate(boxPolyhedron({0.2, 0.2, 0.2}, {1.4, 1.1, 0.9}, allOf(FaceType::kObstacle)),
                    kIdentity)
          .ok);
  const std::string before = tempPath("before.ply"), after = tempPath("after.ply");
  saveMap(before, map);

  Polyhedron open = boxPolyhedron({0.5, 0.5, 0.5}, {1.8, 1.5, 1.2}, allOf(FaceType::kObstacle));
  open.faces.pop_back();
  open.face_types.pop_back();
  Polyhedron not_finite =
      boxPolyhedron({0.5, 0.5, 0.5}, {1.8, 1.5, 1.2}, allOf(FaceType::kObstacle));
  not_finite.vertices[3].x() = std::nan("");
  Polyhedron inside_out =
      boxPolyhedron({0.5, 0.5, 0.5}, {1.8, 1.5, 1.2}, allOf(FaceType::kObstacle));
  for (auto& face : inside_out.faces) std::swap(face[1], face[2]);
  Eigen::Isometry3d bad_pose = kIdentity;
  bad_pose.translation().x() = std::nan("");
  // Coordinates beyond max_coordinate (1e4 m): refused before any geometry (at 1e30 the inside
  // tests of CGAL's AABB tree crawled for minutes).
  Polyhedron far_away =
      boxPolyhedron({1e30, 0.5, 0.5}, {2e30, 1.5, 1.2}, allOf(FaceType::kObstacle));
  Eigen::Isometry3d far_pose = kIdentity;
  far_pose.translation().x() = 2e4;
  Eigen::Isometry3d sheared = kIdentity;  // finite, but no rotation
  sheared.linear()(0, 1) = 0.5;

  const std::pair<const Polyhedron*, const Eigen::Isometry3d*> cases[] = {
      {&open, &kIdentity},    {&not_finite, &kIdentity}, {&inside_out, &kIdentity},
      {&open, &bad_pose},     {&far_away, &kIdentity},   {&inside_out, &far_pose},
      {&inside_out, &sheared}};
  for (const auto& entry : cases) {
    const IntegrationReport report = map.integrate(*entry.first, *entry.second);
    EXPECT_FALSE(report.ok);
    EXPECT_FALSE(report.status.empty());
    saveMap(after, map);
    EXPECT_TRUE(fileBytes(before) == fileBytes(after))
        << "the map changed after: " << report.status;
  }
  std::remove(before.c_str());
  std::remove(after.c_str());
}

// An integration that runs past integration_timeout is abandoned: the report says so, the map is
// byte for byte as it was, and the next scan is unioned as usual.
TEST(WorldMap, AnIntegrationPastItsTimeoutIsAbandonedAndTheMapStays) {
  WorldMapConfig config = testing::unionEverythingConfig(1.0);
  WorldMap map(config);
  ASSERT_TRUE(
      map.integrate(boxPolyhedron({0.2, 0.2, 0.2}, {1.4, 1.1, 0.9}, allOf(FaceType::kObstacle)),
                    kIdentity)
          .ok);
  const std::string before = tempPath("before_timeout.ply"), after = tempPath("after_timeout.ply");
  saveMap(before, map);
  const Polyhedron next =
      boxPolyhedron({0.5, 0.5, 0.5}, {2.8, 1.5, 1.2}, allOf(FaceType::kFrontierFar));
  config.integration_timeout = 1e-9;  // seconds: past before the first block
  map.setConfig(config);
  const IntegrationReport timed_out = map.integrate(next, kIdentity);
  EXPECT_FALSE(timed_out.ok);
  EXPECT_TRUE(timed_out.timed_out);
  EXPECT_NE(timed_out.status.find("integration_timeout"), std::string::npos) << timed_out.status;
  saveMap(after, map);
  EXPECT_TRUE(fileBytes(before) == fileBytes(after));
  EXPECT_EQ(map.keyframes().size(), 1u);
  config.integration_timeout = 10.0;
  map.setConfig(config);
  const IntegrationReport unioned = map.integrate(next, kIdentity);
  EXPECT_TRUE(unioned.ok) << unioned.status;
  EXPECT_FALSE(unioned.timed_out);
  std::remove(before.c_str());
  std::remove(after.c_str());
}

TEST(WorldMap, ShareOutsideFreeSpaceCountsPointsBeyondTheTolerance) {
  WorldMapConfig config;
  config.change_tolerance = 0.05;
  WorldMap map(config);
  EXPECT_EQ(map.shareOutsideFreeSpace({Eigen::Vector3d(0.5, 0.5, 0.5)}), 1.0) << "no block yet";
  ASSERT_TRUE(
      map.integrate(boxPolyhedron({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, allOf(FaceType::kObstacle)),
                    Eigen::Isometry3d::Identity())
          .ok);
  const std::vector<Eigen::Vector3d> points = {{0.5, 0.5, 0.5},   // inside the free space
                                               {1.03, 0.5, 0.5},  // outside, within the tolerance
                                               {1.2, 0.5, 0.5},   // outside, beyond it
                                               {0.5, 0.5, -0.3},  // beyond it, below
                                               {9.0, 9.0, 9.0}};  // in no block
  EXPECT_DOUBLE_EQ(map.shareOutsideFreeSpace(points), 3.0 / 5.0);
  EXPECT_EQ(map.shareOutsideFreeSpace({}), 0.0);
}

TEST(WorldMap, ObstacleDistanceIsTheDistanceToTheNearestObservedFace) {
  WorldMap map;
  const auto types = allOf(FaceType::kObstacle);
  ASSERT_TRUE(map.integrate(boxPolyhedron({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, types),
                            Eigen::Isometry3d::Identity())
                  .ok);
  EXPECT_NEAR(map.obstacleDistance({0.5, 0.5, 0.5}, 2.0), 0.5, 1e-9);
  EXPECT_NEAR(map.obstacleDistance({0.5, 0.5, 0.8}, 2.0), 0.2, 1e-9);
  EXPECT_NEAR(map.obstacleDistance({1.3, 0.5, 0.5}, 2.0), 0.3, 1e-9);
  EXPECT_EQ(map.obstacleDistance({0.5, 0.5, 0.5}, 0.1), 0.1) << "none within 0.1 m";
  EXPECT_EQ(WorldMap().obstacleDistance({0.5, 0.5, 0.5}, 1.0), 1.0) << "an empty map";
}

// The bar is no failed union at all; today none of these 100 scans is rejected, but at times one
// was (the exact union left block-wall faces a few nanometres off their wall, which rounding and
// every retry kept crossing). A rejected scan must leave the map valid, which is what this test
// guards.
TEST(WorldMap, HundredSyntheticScansStayValid) {
  const RoomScans room;
  WorldMapConfig config;
  config.keyframe_distance = 0.0;  // every scan is unioned
  config.keyframe_angle = 0.0;
  WorldMap map(config);
  int failed = 0;
  for (int k = 0; k < 100; ++k) {
    const IntegrationReport report = map.integrate(room.scan(k), room.pose(k));
    if (!report.ok) {
      ++failed;
      std::printf("scan %d rejected: %s\n", k, report.status.c_str());
    }
    if (k % 25 == 24) expectValidBlocks(map);
  }
  EXPECT_LE(failed, 3);
  // The room is 4 x 3 x 4 m minus the boxes; the map never claims more than that free space
  // (frontier caps pulled in, obstacles measured) plus the reduction's error.
  const MapStats stats = map.stats();
  EXPECT_GT(stats.volume_m3, 5.0);
  EXPECT_LT(stats.volume_m3, 4.0 * 3.0 * 4.0);
  EXPECT_GT(stats.obstacle_area_m2, 5.0);
}
}  // namespace
}  // namespace polyhedral_exploration