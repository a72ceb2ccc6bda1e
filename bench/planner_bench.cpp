// planner_bench: planning times against map size (not a test).
//
//   planner_bench [--map MAP.ply] [--repeat N]
//
// Synthetic maps: a row of 1, 2, 4, 8 and 16 rooms (3 x 3 x 2.5 m, joined by 0.8 m doors, a
// frontier at the far end), unioned into a world map, planned from the first room to the nearest
// frontier; on the default block grid and, for comparison, on walls at multiples of 4 m. With
// --map, also the saved map (build_map --output), planned from its last keyframe. Each case:
// tetrahedralization, graph building and search (best of N), cells, nodes expanded, path length.
// Prints a table on stderr and JSON on stdout. One core, Release.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "../test/common/box_polyhedron.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/path_planner.h"
#include "polyhedral_exploration/core/world_map.h"
#include "polyhedral_exploration/tools/json_writer.h"

namespace pe = polyhedral_exploration;

namespace {

// A box of obstacle walls; its +x wall of type plus_x.
pe::Polyhedron box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, pe::FaceType plus_x) {
  auto types = pe::testing::allOf(pe::FaceType::kObstacle);
  types[1] = plus_x;
  return pe::testing::boxPolyhedron(lo, hi, types);
}

// `block_grid_shift`: the map's (0.5, the default, cuts every room into 8 blocks at y = 2 and
// z = 2; 0 keeps a room in the blocks of its x range).
pe::WorldMap roomRow(int rooms, double block_grid_shift) {
  pe::WorldMapConfig config = pe::testing::unionEverythingConfig(4.0);
  config.block_grid_shift = block_grid_shift;
  pe::WorldMap map(config);
  const Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
  for (int i = 0; i < rooms; ++i) {
    const double x = 3.2 * i;
    const auto far = i + 1 == rooms ? pe::FaceType::kFrontierFar : pe::FaceType::kObstacle;
    auto report = map.integrate(box({x, 0, 0}, {x + 3, 3, 2.5}, far), sensor);
    if (!report.ok) throw std::runtime_error("room union failed: " + report.status);
    if (i + 1 < rooms) {
      report =
          map.integrate(box({x + 2.5, 1.1, 0}, {x + 3.7, 1.9, 2}, pe::FaceType::kObstacle), sensor);
      if (!report.ok) throw std::runtime_error("door union failed: " + report.status);
    }
  }
  return map;
}

struct Case {
  std::string name;
  int map_faces = 0, cells = 0, frontier_nodes = 0, expanded = 0, edges_checked = 0;
  double geometry_ms = 1e300, points_ms = 1e300, tetrahedralize_ms = 1e300, graph_ms = 1e300,
         plan_ms = 1e300, length_m = 0.0;
  std::string goal_type;
  double total() const { return geometry_ms + points_ms + tetrahedralize_ms + graph_ms + plan_ms; }
};

Case measure(const std::string& name, const pe::WorldMap& map, const Eigen::Vector3d& start,
             int repeat) {
  Case c;
  c.name = name;
  c.map_faces = map.size().faces;
  for (int r = 0; r < repeat; ++r) {
    const pe::PathPlanner planner(map);
    pe::PlanRequest request;
    request.start = start;
    const pe::PlanResult result = planner.plan(request);
    c.geometry_ms = std::min(c.geometry_ms, planner.buildTimes().geometry_ms);
    c.points_ms = std::min(c.points_ms, planner.buildTimes().points_ms);
    c.tetrahedralize_ms = std::min(c.tetrahedralize_ms, planner.buildTimes().tetrahedralize_ms);
    c.graph_ms = std::min(c.graph_ms, planner.buildTimes().graph_ms);
    c.plan_ms = std::min(c.plan_ms, result.times.total());
    c.cells = planner.cellCount();
    c.frontier_nodes = planner.frontierCount();
    c.expanded = result.expanded;
    c.edges_checked = result.edges_checked;
    c.goal_type = result.goal_type;
    c.length_m = result.length_m;
  }
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string map_path;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--map") && i + 1 < argc) {
      map_path = argv[++i];
    } else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: planner_bench [--map MAP.ply] [--repeat N]\n");
      return 2;
    }
  }
  try {
    std::vector<Case> cases;
    const double default_shift = pe::WorldMapConfig().block_grid_shift;
    for (double shift : {default_shift, 0.0}) {
      for (int rooms : {1, 2, 4, 8, 16}) {
        const std::string name =
            std::to_string(rooms) + " rooms" + (shift == default_shift ? "" : ", shift 0");
        cases.push_back(
            measure(name, roomRow(rooms, shift), Eigen::Vector3d(1.0, 1.0, 1.0), repeat));
      }
    }
    if (!map_path.empty()) {
      const pe::WorldMap map = pe::loadMap(map_path);
      if (map.keyframes().empty()) throw std::runtime_error(map_path + ": no keyframes");
      cases.push_back(measure("shipped frames", map, map.keyframes().back().translation(), repeat));
    }
    std::fprintf(stderr, "%-22s %8s %8s %9s %8s %8s %8s %8s %8s %8s %9s %8s\n", "map", "faces",
                 "cells", "frontiers", "geometry", "points", "tetra", "graph", "plan", "total",
                 "expanded", "goal");
    pe::JsonWriter json;
    json.beginObject().field("repeat", repeat).key("cases").beginArray();
    for (const Case& c : cases) {
      std::fprintf(stderr, "%-22s %8d %8d %9d %8.1f %8.1f %8.1f %8.1f %8.1f %8.1f %9d %8s\n",
                   c.name.c_str(), c.map_faces, c.cells, c.frontier_nodes, c.geometry_ms,
                   c.points_ms, c.tetrahedralize_ms, c.graph_ms, c.plan_ms, c.total(), c.expanded,
                   c.goal_type.c_str());
      json.beginObject()
          .field("map", c.name)
          .field("map_faces", c.map_faces)
          .field("cells", c.cells)
          .field("frontier_nodes", c.frontier_nodes)
          .field("geometry_ms", c.geometry_ms)
          .field("points_ms", c.points_ms)
          .field("tetrahedralize_ms", c.tetrahedralize_ms)
          .field("graph_ms", c.graph_ms)
          .field("plan_ms", c.plan_ms)
          .field("total_ms", c.total())
          .field("expanded", c.expanded)
          .field("edges_checked", c.edges_checked)
          .field("goal_type", c.goal_type)
          .field("length_m", c.length_m)
          .endObject();
    }
    json.endArray().endObject();
    std::cout << json.str() << "\n";
  } catch (const std::exception& error) {
    std::fprintf(stderr, "planner_bench: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
