// Planner: paths through synthetic maps of boxes (corridor, rooms and doors) whose free space is
// known exactly, checked against the map's faces independently of the planner; the map of the
// shipped frames.
#include <gtest/gtest.h>

#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include "../common/box_polyhedron.h"
#include "../common/cli_run.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/path_planner.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {
namespace {

using testing::allOf;
using testing::boxPolyhedron;
using Vec = Eigen::Vector3d;

// A request for the nearest frontier from `start`.
PlanRequest startingAt(const Vec& start) {
  PlanRequest request;
  request.start = start;
  return request;
}

constexpr FaceType kObstacle = FaceType::kObstacle;
constexpr FaceType kFrontier = FaceType::kFrontierFar;

// Every box unioned as it is (no keyframe rule, no change test, no erosion).
WorldMap mapOfBoxes(const std::vector<Polyhedron>& boxes, double block_size = 4.0) {
  const WorldMapConfig config = testing::unionEverythingConfig(block_size);
  WorldMap map(config);
  for (const auto& box : boxes) {
    const IntegrationReport report = map.integrate(box, Eigen::Isometry3d::Identity());
    EXPECT_TRUE(report.ok) << report.status;
  }
  return map;
}

// An L-shaped corridor 1.2 m square in section: 6 m along x, then 6 m along y; its far end is a
// frontier. Spans two blocks.
WorldMap lCorridor() {
  auto second = allOf(kObstacle);
  second[3] = kFrontier;  // +y end
  return mapOfBoxes({boxPolyhedron({0, 0, 0}, {6, 1.2, 1.2}, allOf(kObstacle)),
                     boxPolyhedron({4.8, 0, 0}, {6, 6, 1.2}, second)});
}

// Two 3 x 3 x 2.5 m rooms side by side, 0.2 m of wall between them (x = 3 .. 3.2), joined by a
// door `door_width` wide (y centred at 1.5) and 2 m high; the far wall of the second room is a
// frontier.
WorldMap twoRooms(double door_width) {
  auto second = allOf(kObstacle);
  second[1] = kFrontier;  // +x wall of room B
  return mapOfBoxes({boxPolyhedron({0, 0, 0}, {3, 3, 2.5}, allOf(kObstacle)),
                     boxPolyhedron({3.2, 0, 0}, {6.2, 3, 2.5}, second),
                     boxPolyhedron({2.5, 1.5 - door_width / 2, 0}, {3.7, 1.5 + door_width / 2, 2},
                                   allOf(kObstacle))});
}

struct Triangle {
  Vec a, b, c;
};

std::vector<Triangle> obstacleTriangles(const WorldMap& map) {
  const Polyhedron surface = map.surface();
  std::vector<Triangle> triangles;
  for (int f = 0; f < surface.faceCount(); ++f) {
    if (surface.face_types[f] != kObstacle) continue;
    triangles.push_back({surface.vertices[surface.faces[f][0]],
                         surface.vertices[surface.faces[f][1]],
                         surface.vertices[surface.faces[f][2]]});
  }
  return triangles;
}

// Independent of the planner's AABB trees: every segment against every obstacle triangle
// (intersection), and its points every centimetre against every triangle (distance).
void expectSafePath(const std::vector<Vec>& path, const WorldMap& map, double radius) {
  ASSERT_FALSE(path.empty());
  const auto triangles = obstacleTriangles(map);
  auto point = [](const Vec& p) { return Kernel::Point_3(p.x(), p.y(), p.z()); };
  for (size_t i = 1; i < path.size(); ++i) {
    const Kernel::Segment_3 segment(point(path[i - 1]), point(path[i]));
    double nearest = std::numeric_limits<double>::infinity();
    const int steps =
        std::max(1, static_cast<int>(std::ceil((path[i] - path[i - 1]).norm() / 0.01)));
    for (const auto& t : triangles) {
      const Kernel::Triangle_3 triangle(point(t.a), point(t.b), point(t.c));
      ASSERT_FALSE(CGAL::do_intersect(segment, triangle))
          << "segment " << i << " crosses an obstacle face";
      for (int s = 0; s <= steps; ++s) {
        const Vec p = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(s) / steps);
        nearest = std::min(nearest, std::sqrt(CGAL::squared_distance(point(p), triangle)));
      }
    }
    EXPECT_GE(nearest, radius - 1e-9)
        << "segment " << i << " comes within " << nearest << " m of an obstacle";
  }
}

double lengthOf(const std::vector<Vec>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

// Brute force over the planner's graph: Dijkstra with a linear scan for the minimum (no heap), from
// the nodes the start links to, to the goal through the nodes the goal links to.
double bruteForceDijkstra(const PathPlanner& planner, const Vec& start, const Vec& goal) {
  const int n = planner.nodeCount();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<char> done(n, 0);
  for (int i : planner.linkedNodes(start)) cost[i] = (planner.node(i).position - start).norm();
  std::vector<char> joins_goal(n, 0);
  for (int i : planner.linkedNodes(goal)) joins_goal[i] = 1;
  double best = std::numeric_limits<double>::infinity();
  for (;;) {
    int u = -1;
    for (int i = 0; i < n; ++i) {
      if (!done[i] && std::isfinite(cost[i]) && (u < 0 || cost[i] < cost[u])) u = i;
    }
    if (u < 0 || cost[u] >= best) break;
    done[u] = 1;
    if (joins_goal[u]) best = std::min(best, cost[u] + (planner.node(u).position - goal).norm());
    for (int v : planner.usableNeighbours(u)) {
      cost[v] =
          std::min(cost[v], cost[u] + (planner.node(v).position - planner.node(u).position).norm());
    }
  }
  return best;
}

TEST(PathPlanner, LCorridorPathTurnsTheCornerSafely) {
  const WorldMap map = lCorridor();
  ASSERT_GE(map.blocks().size(), 2u);
  const PathPlanner planner(map);
  const Vec start(0.6, 0.6, 0.6);
  const PlanResult result = planner.plan(startingAt(start));
  ASSERT_EQ(result.goal_type, "frontier") << result.message;
  EXPECT_FALSE(result.start_moved);
  EXPECT_TRUE(result.path.front().isApprox(start));
  EXPECT_NEAR(result.frontier_centroid.y(), 6.0, 1e-9);  // the corridor's far end
  EXPECT_GT(result.frontier_area_m2, 0.01);
  // The corner forces at least one turn; the straight-line distance is a lower bound.
  EXPECT_GE(result.path.size(), 3u);
  EXPECT_GE(result.length_m, (result.path.back() - start).norm());
  EXPECT_LE(result.length_m, result.raw_length_m + 1e-9);  // shortcutting never lengthens
  EXPECT_NEAR(result.length_m, lengthOf(result.path), 1e-9);
  expectSafePath(result.path, map, planner.config().robot_radius);
  expectSafePath(result.raw_path, map, planner.config().robot_radius);
  // 0.6 m to the walls along the corridor's axis: the path stays in the corridor's middle part.
  for (const Vec& p : result.path) {
    EXPECT_TRUE((p.y() < 1.2 && p.x() < 6.0) || (p.x() > 4.8 && p.y() < 6.0)) << p.transpose();
  }
}

TEST(PathPlanner, TwoRoomsPathGoesThroughTheDoor) {
  const WorldMap map = twoRooms(0.8);
  const PathPlanner planner(map);
  const PlanResult result = planner.plan(startingAt(Vec(1.0, 1.0, 1.0)));
  ASSERT_EQ(result.goal_type, "frontier") << result.message;
  EXPECT_NEAR(result.frontier_centroid.x(), 6.2, 1e-9);
  expectSafePath(result.path, map, 0.2);
  // Where the path passes the wall (x = 3.1), it is inside the door's opening less the radius.
  bool passed = false;
  for (size_t i = 1; i < result.path.size(); ++i) {
    const Vec &a = result.path[i - 1], &b = result.path[i];
    if ((a.x() - 3.1) * (b.x() - 3.1) > 0.0) continue;
    const Vec p = a + (b - a) * ((3.1 - a.x()) / (b.x() - a.x()));
    EXPECT_GE(p.y(), 1.1 + 0.2 - 1e-6);
    EXPECT_LE(p.y(), 1.9 - 0.2 + 1e-6);
    EXPECT_LE(p.z(), 2.0 - 0.2 + 1e-6);
    passed = true;
  }
  EXPECT_TRUE(passed);
}

TEST(PathPlanner, DoorNarrowerThanTheRobotIsNotPassed) {
  const WorldMap map = twoRooms(0.3);  // narrower than 2 x 0.2 m
  const PathPlanner planner(map);
  const PlanResult result = planner.plan(startingAt(Vec(1.0, 1.0, 1.0)));
  EXPECT_EQ(result.goal_type, "none");
  EXPECT_TRUE(result.path.empty());
  EXPECT_NE(result.message.find("no reachable frontier"), std::string::npos) << result.message;
  // A smaller robot fits.
  PlannerConfig small;
  small.robot_radius = 0.1;
  const PlanResult fits = PathPlanner(map, small).plan(startingAt(Vec(1.0, 1.0, 1.0)));
  EXPECT_EQ(fits.goal_type, "frontier") << fits.message;
  expectSafePath(fits.path, map, 0.1);
}

TEST(PathPlanner, ClosedRoomHasNoFrontier) {
  const WorldMap map = mapOfBoxes({boxPolyhedron({0, 0, 0}, {3, 3, 2.5}, allOf(kObstacle))});
  const PathPlanner planner(map);
  EXPECT_EQ(planner.frontierCount(), 0);
  const PlanResult result = planner.plan(startingAt(Vec(1.5, 1.5, 1.0)));
  EXPECT_EQ(result.goal_type, "none");
  EXPECT_GT(result.expanded, 0);
}

TEST(PathPlanner, PointGoalIsOptimalOnTheGraphAndTheHeuristicExpandsLess) {
  const WorldMap map = twoRooms(0.8);
  const Vec start(0.7, 0.6, 1.2), goal(5.5, 2.4, 0.8);
  PlannerConfig config;
  config.shortcut = false;
  const PathPlanner planner(map, config);
  PlanRequest request = startingAt(start);
  request.has_goal = true;
  request.goal = goal;
  const PlanResult astar = planner.plan(request);
  ASSERT_EQ(astar.goal_type, "point") << astar.message;
  EXPECT_TRUE(astar.path.back().isApprox(goal));
  request.euclidean_heuristic = false;
  const PlanResult dijkstra = planner.plan(request);
  ASSERT_EQ(dijkstra.goal_type, "point");
  EXPECT_NEAR(astar.raw_length_m, dijkstra.raw_length_m, 1e-9);
  EXPECT_LT(astar.expanded, dijkstra.expanded);
  const double brute = bruteForceDijkstra(planner, start, goal);
  EXPECT_NEAR(astar.raw_length_m, brute, 0.01 * brute);
  expectSafePath(astar.path, map, config.robot_radius);
}

TEST(PathPlanner, StartOutsideFreeSpaceUsesTheNearestFreeNode) {
  const WorldMap map = lCorridor();
  const PathPlanner planner(map);
  for (const Vec& start : {Vec(0.6, 0.6, -0.5), Vec(0.6, 0.05, 0.6)}) {  // outside; too near a wall
    const PlanResult result = planner.plan(startingAt(start));
    ASSERT_EQ(result.goal_type, "frontier") << result.message;
    EXPECT_TRUE(result.start_moved);
    EXPECT_NE(result.message.find("nearest free node"), std::string::npos) << result.message;
    EXPECT_TRUE(planner.geometry().isFree(result.path.front()));
    expectSafePath(result.path, map, 0.2);
  }
}

TEST(PathPlanner, GoalFiltersAndBlacklist) {
  const WorldMap map = lCorridor();
  PlannerConfig config;
  config.min_frontier_area = 1.0;  // the end's two triangles are 0.72 m^2 each
  EXPECT_EQ(PathPlanner(map, config).plan(startingAt(Vec(0.6, 0.6, 0.6))).goal_type, "none");
  const PathPlanner planner(map);
  PlanRequest request = startingAt(Vec(0.6, 0.6, 0.6));
  const PlanResult first = planner.plan(request);
  ASSERT_EQ(first.goal_type, "frontier");
  request.blacklist.push_back(first.frontier_centroid);
  const PlanResult second = planner.plan(request);
  ASSERT_EQ(second.goal_type, "frontier");  // the end's other triangle
  EXPECT_GT((second.frontier_centroid - first.frontier_centroid).norm(), 0.3);
  request.blacklist.push_back(second.frontier_centroid);
  EXPECT_EQ(planner.plan(request).goal_type, "none");
}

// A frontier is a goal only when the unknown just beyond it (kBeyondFrontierM along its normal)
// lies inside the bounds: a frontier on the bounds' face is not.
TEST(PathPlanner, AFrontierOnABoundsFaceIsNoGoal) {
  // A room 4 x 1.2 x 1.6 m whose ceiling (z = 1.6) is a view's side face, facing up.
  auto types = allOf(kObstacle);
  types[5] = FaceType::kFrontierSide;
  const WorldMap map = mapOfBoxes({boxPolyhedron({0, 0, 0}, {4, 1.2, 1.6}, types)});
  const PathPlanner planner(map);
  PlanRequest request = startingAt(Vec(0.5, 0.6, 0.8));
  const double margin = PlanRequest::kBeyondFrontierM;
  request.bounds = Eigen::AlignedBox3d(Vec(-1, -1, -1), Vec(5, 3, 1.6 + 0.9 * margin));
  EXPECT_EQ(planner.plan(request).goal_type, "none");
  request.bounds = Eigen::AlignedBox3d(Vec(-1, -1, -1), Vec(5, 3, 1.6 + 1.1 * margin));
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.goal_type, "frontier") << result.message;
  EXPECT_NEAR(result.frontier_centroid.z(), 1.6, 1e-9);
}

// frontier_clearance keeps paths away from the frontiers with the unknown below them (the top of
// what lies below the camera's view is never seen), not from those facing up or sideways or from
// the views' side faces: a level camera's own path runs along those.
TEST(PathPlanner, FrontierClearanceKeepsAwayFromTheUnknownBelow) {
  // A room 4 x 1.2 x 1.6 m: an occlusion frontier below (z = 0), a view's side face above (z
  // = 1.6), an occlusion frontier at one long side (y = 0).
  auto types = allOf(kObstacle);
  types[4] = FaceType::kFrontierOcclusion;
  types[5] = FaceType::kFrontierSide;
  types[2] = FaceType::kFrontierOcclusion;
  const WorldMap map = mapOfBoxes({boxPolyhedron({0, 0, 0}, {4, 1.2, 1.6}, types)});
  const PathPlanner planner(map);
  PlanRequest request = startingAt(Vec(0.5, 0.6, 1.2));
  request.has_goal = true;
  request.goal = Vec(3.5, 0.6, 1.2);
  request.frontier_clearance = 1.1;  // z >= 1.1 from the floor's occlusion; y and z < 1.6 free
  const PlanResult result = planner.plan(request);
  ASSERT_EQ(result.goal_type, "point") << result.message;
  for (const Vec& p : result.path) EXPECT_GE(p.z(), 1.1 - 1e-6) << p.transpose();
  // 1.7 m from the floor: nowhere in the room.
  request.frontier_clearance = 1.7;
  EXPECT_EQ(planner.plan(request).goal_type, "none");
}

// A frontier is a goal when a cell beside it is reachable: the robot looks at it from afar, so
// the last edge, into its node, needs free space but not the robot's clearance.
TEST(PathPlanner, AFrontierBesideAnObstacleIsReachedFromTheCellsNextToIt) {
  // A room 4 x 3 x 1.6 m ending in a frontier (x = 4), searched with a 0.55 m radius: the robot
  // keeps to heights 0.55-1.05 m, but the nodes of the frontier's faces lie lower and higher (the
  // thirds of the wall's height), within the radius of the floor or the ceiling; the cells beside
  // them it can reach.
  auto types = allOf(kObstacle);
  types[1] = FaceType::kFrontierFar;
  const WorldMap map = mapOfBoxes({boxPolyhedron({0, 0, 0}, {4, 3, 1.6}, types)});
  PlannerConfig config;
  config.robot_radius = 0.55;
  const PathPlanner planner(map, config);
  PlanRequest request = startingAt(Vec(0.8, 1.5, 0.8));
  std::vector<double> heights;
  for (int k = 0; k < 20; ++k) {
    const PlanResult result = planner.plan(request);
    if (result.goal_type == "none") break;
    ASSERT_EQ(result.goal_type, "frontier") << result.message;
    EXPECT_NEAR(result.frontier_centroid.x(), 4.0, 1e-9);
    heights.push_back(result.frontier_centroid.z());
    request.blacklist.push_back(result.frontier_centroid);
    // Up to the last edge, into the frontier's node, the path keeps the robot's clearance.
    const std::vector<Vec> approach(result.path.begin(), result.path.end() - 1);
    if (approach.size() >= 2) expectSafePath(approach, map, config.robot_radius);
  }
  ASSERT_GE(heights.size(), 2u);
  EXPECT_LT(*std::min_element(heights.begin(), heights.end()), config.robot_radius);
  EXPECT_GT(*std::max_element(heights.begin(), heights.end()), 1.6 - config.robot_radius);
}

TEST(PathPlanner, RejectsBadConfigAndBadRequests) {
  const WorldMap map = lCorridor();
  PlannerConfig config;
  config.robot_radius = -1.0;
  try {
    PathPlanner planner(map, config);
    FAIL() << "a negative radius was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("robot_radius"), std::string::npos);
  }
  const PathPlanner planner(map);
  EXPECT_THROW(planner.plan(startingAt(Vec(NAN, 0, 0))), std::invalid_argument);
  PlanRequest request = startingAt(Vec(0.6, 0.6, 0.6));
  request.has_goal = true;
  request.goal = Vec(20, 20, 20);  // not in the map
  const PlanResult result = planner.plan(request);
  EXPECT_EQ(result.goal_type, "none");
  EXPECT_NE(result.message.find("goal"), std::string::npos);
}

TEST(PlanPathCli, WritesThePathAndRefusesBadMapsWithOneLine) {
  const std::string dir = ::testing::TempDir();
  const std::string map_path = dir + "/pe_plan_corridor.ply", json_path = dir + "/pe_plan.json",
                    obj_path = dir + "/pe_plan.obj";
  saveMap(map_path, lCorridor());
  testing::CliRun run =
      testing::runCli(PE_PLAN_PATH, "--map " + map_path + " --start '0.6 0.6 0.6' --output " +
                                        json_path + " --polyline " + obj_path);
  ASSERT_EQ(run.status, 0) << run.output;
  std::ifstream in(json_path);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"path\":[[0.6,0.6,0.6]", "\"length_m\":", "\"goal_type\":\"frontier\"",
                          "\"frontier\":{\"centroid\":", "\"expanded\":", "\"robot_radius\":0.2",
                          "\"times_ms\":{", "\"total_ms\":"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing in " << json;
  }
  std::ifstream obj(obj_path);
  std::string first;
  obj >> first;
  EXPECT_EQ(first, "v");

  // A map whose block is not closed: one line, exit 1. A usage mistake: exit 2.
  WorldMap open_map;
  SurfaceMesh open_block = toSurfaceMesh(boxPolyhedron({0, 0, 0}, {1, 1, 1}, allOf(kObstacle)));
  open_block.remove_face(*open_block.faces().begin());
  open_block.collect_garbage();
  std::map<BlockKey, SurfaceMesh> blocks;
  blocks[BlockKey{0, 0, 0}] = open_block;
  open_map.restore(blocks, {});
  const std::string open_path = dir + "/pe_plan_open.ply";
  saveMap(open_path, open_map);
  run = testing::runCli(PE_PLAN_PATH, "--map " + open_path + " --start '0.5 0.5 0.5'");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_EQ(testing::lineCount(run.output), 1) << run.output;
  run = testing::runCli(PE_PLAN_PATH, "--map " + map_path + " --start '0.5 0.5'");
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_EQ(testing::lineCount(run.output), 1) << run.output;
  for (const auto& path : {map_path, json_path, obj_path, open_path}) std::remove(path.c_str());
}

TEST(PathPlannerTum, ShippedFramesMapPlansFromTheLastCameraPosition) {
  const TumSequence sequence = readTumSequence(PE_TUM_DIR);
  ASSERT_GT(sequence.frames.size(), 100u);
  WorldMap map;
  ScanToPolyhedronConfig scan_config;
  scan_config.preparation.frontier_distance = 4.0;  // as build_map
  scan_config.reduction.limit = std::numeric_limits<double>::infinity();
  scan_config.reduction.target_faces = 1294;
  const Eigen::Isometry3d* last = nullptr;
  for (size_t i = 0; i < sequence.frames.size(); i += 10) {  // the whole trajectory, every 10th
    const TumFrame& frame = sequence.frames[i];
    const ScanPolyhedronResult scan = scanToPolyhedron(
        readTumDepthPng(frame.depth_path), PinholeIntrinsics(), frame.T_world_camera, scan_config);
    if (map.integrate(scan.polyhedron, frame.T_world_camera).ok) last = &frame.T_world_camera;
  }
  ASSERT_NE(last, nullptr);
  const PathPlanner planner(map);
  const PlanResult result = planner.plan(startingAt(last->translation()));
  EXPECT_EQ(result.goal_type, "frontier") << result.message;
  if (result.goal_type == "frontier") expectSafePath(result.path, map, 0.2);
  // From every view of the map: whatever is found never crosses an obstacle or the clearance.
  int found = 0;
  for (const Eigen::Isometry3d& view : map.keyframes()) {
    const PlanResult from_view = planner.plan(startingAt(view.translation()));
    if (from_view.goal_type == "none") continue;
    ++found;
    expectSafePath(from_view.path, map, 0.2);
  }
  EXPECT_GT(found, 0);
}

}  // namespace
}  // namespace polyhedral_exploration
