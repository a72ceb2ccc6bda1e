// claimed_free_space: how much free space a map claims through a scene's surfaces (behind its
// walls, inside its solids), on a grid over the bounds. Bad input exits 1 with one line; a usage
// mistake exits 2.
#include <getopt.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/free_space_geometry.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/octomap_tree.h"
#include "polyhedral_exploration/core/sim/claimed_free_space.h"
#include "polyhedral_exploration/core/sim/scene_mesh.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/json_writer.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "claimed_free_space";

enum Option {
  kMap = 3000,
  kOctomap,
  kScene,
  kBounds,
  kStart,
  kVoxel,
  kMargin,
  kGroundPlane,
  kOutput
};

struct Arguments {
  std::string map_path, octomap_path, scene_path, output_path;
  Eigen::AlignedBox3d bounds;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  bool has_bounds = false, has_start = false;
  double voxel = 0.05;   // metres
  double margin = 0.05;  // metres
  bool ground_plane = true;
};

void printHelp() {
  std::cout
      << "Usage: " << kProgram
      << " (--map map.ply | --octomap map.bt) --scene S.ply --bounds \"xmin ymin zmin xmax ymax "
         "zmax\" --start \"x y "
         "z\"\n       [--output claimed.json] [switches]\n\n"
         "On a grid over the bounds, the voxels whose centre the map holds free; of them, the\n"
         "ones claimed through the scene's surfaces: more than --margin from the scene and not\n"
         "reachable from --start without passing nearer than that to it (behind a wall, inside\n"
         "a solid).\n\n"
         "  --map FILE.ply       a polyhedral map (build_map, save_map, explore)\n"
         "  --octomap FILE.bt    or an OctoMap tree (octomap_frames): its free voxels\n"
         "  --scene FILE         PLY, OBJ or STL (metres, z up)\n"
         "  --bounds \"6 numbers\" the region tested, metres\n"
         "  --start \"x y z\"      a point of the scene's free space the map was made from\n"
         "  --voxel M            grid spacing (default 0.05)\n"
         "  --margin M           distance to the scene within which nothing counts (default 0.05)\n"
         "  --ground-plane 0|1   a floor at z = 0 as the simulator's (default 1)\n"
         "  --output FILE.json   the volumes\n\n"
         "Exit status: 0 ok, 1 bad input, 2 usage error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  const std::vector<option> options = {{"map", required_argument, nullptr, kMap},
                                       {"octomap", required_argument, nullptr, kOctomap},
                                       {"scene", required_argument, nullptr, kScene},
                                       {"bounds", required_argument, nullptr, kBounds},
                                       {"start", required_argument, nullptr, kStart},
                                       {"voxel", required_argument, nullptr, kVoxel},
                                       {"margin", required_argument, nullptr, kMargin},
                                       {"ground-plane", required_argument, nullptr, kGroundPlane},
                                       {"output", required_argument, nullptr, kOutput}};
  auto apply = [&](int code, const char* value) {
    switch (code) {
      case kMap:
        args.map_path = value;
        return true;
      case kOctomap:
        args.octomap_path = value;
        return true;
      case kScene:
        args.scene_path = value;
        return true;
      case kBounds:
        args.bounds = pe::parseBoxOption("--bounds", value);
        args.has_bounds = true;
        return true;
      case kStart:
        args.start = pe::parsePointOption("--start", value);
        args.has_start = true;
        return true;
      case kVoxel:
        args.voxel = pe::parseDoubleOption("--voxel", value);
        if (!(args.voxel >= 0.005 && args.voxel <= 1.0))
          throw pe::UsageError("--voxel must lie in [0.005, 1] m");
        return true;
      case kMargin:
        args.margin = pe::parseDoubleOption("--margin", value);
        if (!(args.margin > 0.0 && args.margin <= 1.0))
          throw pe::UsageError("--margin must lie in (0, 1] m");
        return true;
      case kGroundPlane:
        args.ground_plane = pe::parseFlagOption("--ground-plane", value);
        return true;
      case kOutput:
        args.output_path = value;
        return true;
      default:
        return false;
    }
  };
  const int first_operand = pe::parseCommandLine(argc, argv, options, "", printHelp, apply);
  if (first_operand != argc) throw pe::UsageError("no operands are taken");
  if (args.map_path.empty() == args.octomap_path.empty())
    throw pe::UsageError("give one of --map and --octomap");
  if (args.scene_path.empty() || !args.has_bounds || !args.has_start)
    throw pe::UsageError("--scene, --bounds and --start are required");
  return args;
}

pe::ClaimedFreeSpace measure(const Arguments& args, const pe::SceneMesh& scene) {
  if (!args.octomap_path.empty()) {
    const std::unique_ptr<octomap::OcTree> tree = pe::readOcTree(args.octomap_path);
    return pe::claimedFreeSpace(
        [&tree](const Eigen::Vector3d& p) { return pe::isFreeVoxel(*tree, p); }, scene, args.bounds,
        args.start, args.voxel, args.margin);
  }
  const pe::WorldMap map = pe::loadMap(args.map_path);
  return pe::claimedFreeSpace(pe::FreeSpaceGeometry(map), scene, args.bounds, args.start,
                              args.voxel, args.margin);
}

int run(const Arguments& args) {
  pe::SceneMesh scene = pe::readSceneMesh(args.scene_path);
  if (args.ground_plane) pe::addGroundPlane(&scene);
  const pe::ClaimedFreeSpace claimed = measure(args, scene);
  pe::JsonWriter json;
  json.beginObject()
      .field("map", args.map_path.empty() ? args.octomap_path : args.map_path)
      .field("scene", args.scene_path)
      .field("voxel_m", args.voxel)
      .field("margin_m", args.margin)
      .field("free_m3", claimed.free_m3)
      .field("claimed_through_surfaces_m3", claimed.claimed_m3)
      .field("voxels", claimed.voxels)
      .endObject();
  if (!args.output_path.empty()) pe::writeFileAtomically(args.output_path, json.str() + "\n");
  std::printf(
      "%s: %.3f m^3 of the map's %.3f m^3 of free space in the bounds lie behind or "
      "inside the scene's surfaces (more than %g m from them)\n",
      kProgram, claimed.claimed_m3, claimed.free_m3, args.margin);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
