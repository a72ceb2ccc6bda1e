// plan_path: a saved world map (build_map --output) -> a path from a start point to the nearest
// reachable frontier, or to a goal point, as JSON (and a polyline to view). World frame, metres.
#include <getopt.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/path_planner.h"
#include "polyhedral_exploration/core/rigid_pose.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/json_writer.h"
#include "polyhedral_exploration/tools/planner_options.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "plan_path";

enum Option {
  kMap = 3000,
  kStart,
  kFromLastKeyframe,
  kGoal,
  kBlacklist,
  kNoHeuristic,
  kOutput,
  kPolyline,
  kFrontierClearance
};

struct Arguments {
  std::string map_path, output_path, polyline_path;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  bool has_start = false, from_last_keyframe = false, has_goal = false, euclidean_heuristic = true;
  double frontier_clearance = 0.0;  // metres
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> blacklist;
  pe::PlannerConfig planner;
};

void printHelp() {
  std::cout << "Usage: " << kProgram
            << " --map MAP.ply (--start \"x y z\" | --from-last-keyframe) [--goal \"x y z\"]\n"
               "       [switches] --output PATH.json\n\n"
               "Plans a path in a saved world map (world frame, metres) from the start to the\n"
               "nearest reachable frontier face, or to the goal point.\n\n"
               "  --map FILE.ply            the map (build_map --output)\n"
               "  --start \"x y z\"           start point; outside free space, the nearest free\n"
               "                            node is used (and the output says so)\n"
               "  --from-last-keyframe      start at the sensor position of the map's last view\n"
               "  --goal \"x y z\"            plan to this point instead of a frontier\n"
               "  --blacklist \"x y z\"       a frontier found unreachable before (repeatable)\n"
               "  --no-heuristic            point goals: h = 0 instead of the Euclidean distance\n"
               "  --frontier-clearance M    keep M metres from frontier faces too (the unknown\n"
               "                            may hold obstacles): paths a robot follows\n"
               "  --output FILE.json        the result (path, length, goal, stage times)\n"
               "  --polyline FILE.ply|.obj  the path as a polyline to view\n\n"
            << pe::plannerOptionsHelp()
            << "\nExit status: 0 ok (also when nothing is reachable: goal_type \"none\"), 1 bad "
               "input (unreadable map, a block that is not closed), 2 usage error.\n";
}

Eigen::Vector3d parsePoint(const std::string& option, const char* text) {
  std::istringstream in(text);
  Eigen::Vector3d p;
  std::string rest;
  if (!(in >> p.x() >> p.y() >> p.z()) || (in >> rest) || !p.allFinite())
    throw pe::UsageError(option + " expects three numbers \"x y z\", got '" + text + "'");
  if (p.cwiseAbs().maxCoeff() > pe::kDefaultMaxCoordinateM) {
    throw pe::UsageError(option + " lies farther than max_coordinate (" +
                         std::to_string(pe::kDefaultMaxCoordinateM) + " m) from the origin");
  }
  return p;
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<option> options = {
      {"map", required_argument, nullptr, kMap},
      {"start", required_argument, nullptr, kStart},
      {"from-last-keyframe", no_argument, nullptr, kFromLastKeyframe},
      {"goal", required_argument, nullptr, kGoal},
      {"blacklist", required_argument, nullptr, kBlacklist},
      {"no-heuristic", no_argument, nullptr, kNoHeuristic},
      {"output", required_argument, nullptr, kOutput},
      {"polyline", required_argument, nullptr, kPolyline},
      {"frontier-clearance", required_argument, nullptr, kFrontierClearance}};
  pe::appendPlannerLongOptions(&options);
  auto apply = [&](int code, const char* value) {
    if (pe::applyPlannerOption(code, value, &args.planner)) return true;
    switch (code) {
      case kMap:
        args.map_path = value;
        return true;
      case kStart:
        args.start = parsePoint("--start", value);
        args.has_start = true;
        return true;
      case kFromLastKeyframe:
        args.from_last_keyframe = true;
        return true;
      case kGoal:
        args.goal = parsePoint("--goal", value);
        args.has_goal = true;
        return true;
      case kBlacklist:
        args.blacklist.push_back(parsePoint("--blacklist", value));
        return true;
      case kNoHeuristic:
        args.euclidean_heuristic = false;
        return true;
      case kOutput:
        args.output_path = value;
        return true;
      case kPolyline:
        args.polyline_path = value;
        return true;
      case kFrontierClearance:
        args.frontier_clearance = pe::parseDoubleOption("--frontier-clearance", value);
        return true;
      default:
        return false;
    }
  };
  const int first_operand = pe::parseCommandLine(argc, argv, options, "", printHelp, apply);
  if (first_operand != argc)
    throw pe::UsageError(std::string("unexpected argument ") + argv[first_operand]);
  if (args.map_path.empty()) throw pe::UsageError("--map is required");
  if (args.has_start == args.from_last_keyframe)
    throw pe::UsageError("give one of --start and --from-last-keyframe");
  pe::checkAsUsage([&] {
    args.planner.validate();
    pe::requireInRange("--frontier-clearance", args.frontier_clearance, pe::closedRange(0.0, 5.0),
                       "m");
  });
  return args;
}

void writePoint(pe::JsonWriter* json, const Eigen::Vector3d& p) {
  json->beginArray().value(p.x()).value(p.y()).value(p.z()).endArray();
}

void writePolyline(const std::string& path, const std::vector<Eigen::Vector3d>& points) {
  pe::AtomicFile file(path);
  std::ostream& out = file.stream();
  out.precision(9);
  const bool obj = path.size() >= 4 && path.compare(path.size() - 4, 4, ".obj") == 0;
  if (obj) {
    for (const auto& p : points) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    if (points.size() >= 2) {
      out << "l";
      for (size_t i = 0; i < points.size(); ++i) out << " " << i + 1;
      out << "\n";
    }
  } else {
    const size_t edges = points.empty() ? 0 : points.size() - 1;
    out << "ply\nformat ascii 1.0\nelement vertex " << points.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement edge " << edges
        << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    for (const auto& p : points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (size_t i = 0; i < edges; ++i) out << i << " " << i + 1 << "\n";
  }
  file.commit();
}

int run(const Arguments& args) {
  pe::StageClock clock;
  const pe::WorldMap map = pe::loadMap(args.map_path);
  const double load_ms = clock.lapMs();
  Eigen::Vector3d start = args.start;
  if (args.from_last_keyframe) {
    if (map.keyframes().empty()) throw std::runtime_error(args.map_path + ": the map has no views");
    start = map.keyframes().back().translation();
  }
  const pe::PathPlanner planner(map, args.planner);
  pe::PlanRequest request;
  request.start = start;
  request.has_goal = args.has_goal;
  request.goal = args.goal;
  request.euclidean_heuristic = args.euclidean_heuristic;
  request.blacklist = args.blacklist;
  request.frontier_clearance = args.frontier_clearance;
  const pe::PlanResult result = planner.plan(request);
  const pe::PlannerBuildTimes& build = planner.buildTimes();
  const pe::PlanTimes& times = result.times;
  const double total_ms = build.total() + times.total();

  pe::JsonWriter json;
  json.beginObject().field("map", args.map_path).key("start");
  writePoint(&json, start);
  json.key("path").beginArray();
  for (const auto& p : result.path) writePoint(&json, p);
  json.endArray()
      .field("length_m", result.length_m)
      .field("raw_length_m", result.raw_length_m)
      .field("raw_nodes", static_cast<int>(result.raw_path.size()))
      .field("goal_type", result.goal_type)
      .field("start_moved", result.start_moved)
      .field("message", result.message)
      .key("frontier");
  if (result.goal_type == "frontier") {
    json.beginObject().key("centroid");
    writePoint(&json, result.frontier_centroid);
    json.field("area_m2", result.frontier_area_m2)
        .field("type", pe::faceTypeName(result.frontier_type))
        .endObject();
  } else {
    json.value("none");
  }
  json.field("expanded", result.expanded)
      .field("edges_checked", result.edges_checked)
      .field("robot_radius", args.planner.robot_radius)
      .key("graph")
      .beginObject()
      .field("cells", planner.cellCount())
      .field("frontier_nodes", planner.frontierCount())
      .field("obstacle_faces", planner.geometry().obstacleFaces())
      .endObject()
      .key("times_ms")
      .beginObject()
      .field("load", load_ms)
      .field("geometry", build.geometry_ms)
      .field("points", build.points_ms)
      .field("tetrahedralize", build.tetrahedralize_ms)
      .field("graph", build.graph_ms)
      .field("connect", times.connect_ms)
      .field("search", times.search_ms)
      .field("shortcut", times.shortcut_ms)
      .endObject()
      .field("total_ms", total_ms)
      .endObject();
  if (!args.output_path.empty()) pe::writeFileAtomically(args.output_path, json.str() + "\n");
  if (!args.polyline_path.empty()) writePolyline(args.polyline_path, result.path);

  std::printf("%s: %s", kProgram, result.goal_type.c_str());
  if (result.goal_type != "none") {
    std::printf(", %.2f m in %zu segments (graph path %.2f m)", result.length_m,
                result.path.size() - 1, result.raw_length_m);
  }
  std::printf("; %d nodes expanded, %d edges checked\n", result.expanded, result.edges_checked);
  if (!result.message.empty()) std::printf("  note        %s\n", result.message.c_str());
  std::printf("  graph       %d cells, %d frontier nodes, %d obstacle faces\n", planner.cellCount(),
              planner.frontierCount(), planner.geometry().obstacleFaces());
  std::printf(
      "  time        geometry %.1f, points %.1f, tetrahedralize %.1f, graph %.1f, connect %.1f, "
      "search %.1f, shortcut %.1f = %.1f ms (load %.1f ms)\n",
      build.geometry_ms, build.points_ms, build.tetrahedralize_ms, build.graph_ms, times.connect_ms,
      times.search_ms, times.shortcut_ms, total_ms, load_ms);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
