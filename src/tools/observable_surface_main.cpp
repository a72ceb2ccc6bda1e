// observable_surface: the ground truth an exploration is measured against. Samples a scene's
// surface within the bounds and marks what the robot's camera could observe: from the reachable
// free space (--start), or from the poses of a trajectory (--trajectory, TUM format). Writes the
// samples as a PLY of points with an `observable` flag; evaluate_map reads it.
#include <getopt.h>

#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/sim/observability.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/json_writer.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "observable_surface";

enum Option {
  kScene = 6000,
  kBounds,
  kStart,
  kTrajectory,
  kStride,
  kDensity,
  kGroundPlane,
  kRobotRadius,
  kMinRange,
  kMaxRange,
  kFov,
  kIncidence,
  kSpacing,
  kSeed,
  kOutput,
  kStats
};

struct Arguments {
  std::string scene, trajectory, output, stats;
  Eigen::AlignedBox3d bounds;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  bool has_start = false;
  int stride = 1;
  double density = 2500.0;  // samples per square metre (2 cm apart)
  bool ground_plane = true;
  int seed = 1;
  pe::ObservabilityConfig config;
};

void printHelp() {
  std::cout
      << "Usage: " << kProgram
      << " --scene S.ply --bounds \"xmin ymin zmin xmax ymax zmax\" (--start \"x y z\" |\n"
         "       --trajectory T.txt) --output samples.ply [switches]\n\n"
         "Samples the scene's surface within the bounds and marks the samples the robot's\n"
         "camera could observe: from the free space reachable from --start by a sphere of\n"
         "--robot-radius (looking level in any direction), or from the poses of --trajectory\n"
         "(TUM format, the camera's optical frame; 640x480, fx = fy = 525).\n\n"
         "  --scene FILE              PLY, OBJ or STL (metres, z up)\n"
         "  --bounds \"6 numbers\"      the region evaluated, metres\n"
         "  --start \"x y z\"           where the reachable free space is grown from\n"
         "  --trajectory FILE         instead: the poses the camera took\n"
         "  --stride N                every N-th pose of the trajectory (default 1)\n"
         "  --density D               samples per square metre (default 2500: 2 cm apart)\n"
         "  --ground-plane 0|1        a floor at z = 0 as the simulator's (default 1)\n"
         "  --robot-radius M          the reachable space keeps this clear (default 0.2)\n"
         "  --viewpoint-spacing M     reachable viewpoints this far apart (default 0.3)\n"
         "  --min-range M --max-range M  the camera's range (default 0.5, 4.5)\n"
         "  --half-vertical-fov DEG   the level camera's (default 24.6)\n"
         "  --max-incidence-angle DEG (default 80)\n"
         "  --seed N                  of the sampling (default 1)\n"
         "  --output FILE.ply         the samples: float x y z, uchar observable (and with\n"
         "                            --trajectory float first_seen_s: the first pose's time\n"
         "                            stamp, NaN if none)\n"
         "  --stats FILE.json         counts and times\n\n"
         "Exit status: 0 ok, 1 bad input, 2 usage error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  const std::vector<option> options = {
      {"scene", required_argument, nullptr, kScene},
      {"bounds", required_argument, nullptr, kBounds},
      {"start", required_argument, nullptr, kStart},
      {"trajectory", required_argument, nullptr, kTrajectory},
      {"stride", required_argument, nullptr, kStride},
      {"density", required_argument, nullptr, kDensity},
      {"ground-plane", required_argument, nullptr, kGroundPlane},
      {"robot-radius", required_argument, nullptr, kRobotRadius},
      {"min-range", required_argument, nullptr, kMinRange},
      {"max-range", required_argument, nullptr, kMaxRange},
      {"half-vertical-fov", required_argument, nullptr, kFov},
      {"max-incidence-angle", required_argument, nullptr, kIncidence},
      {"viewpoint-spacing", required_argument, nullptr, kSpacing},
      {"seed", required_argument, nullptr, kSeed},
      {"output", required_argument, nullptr, kOutput},
      {"stats", required_argument, nullptr, kStats}};
  auto apply = [&](int code, const char* value) {
    switch (code) {
      case kScene:
        args.scene = value;
        return true;
      case kBounds:
        args.bounds = pe::parseBoxOption("--bounds", value);
        return true;
      case kStart:
        args.start = pe::parsePointOption("--start", value);
        args.has_start = true;
        return true;
      case kTrajectory:
        args.trajectory = value;
        return true;
      case kStride:
        args.stride = pe::parseIntOption("--stride", value);
        if (args.stride < 1) throw pe::UsageError("--stride must be >= 1");
        return true;
      case kDensity:
        args.density = pe::parseDoubleOption("--density", value);
        return true;
      case kGroundPlane:
        args.ground_plane = pe::parseFlagOption("--ground-plane", value);
        return true;
      case kRobotRadius:
        args.config.robot_radius = pe::parseDoubleOption("--robot-radius", value);
        return true;
      case kMinRange:
        args.config.min_range = pe::parseDoubleOption("--min-range", value);
        return true;
      case kMaxRange:
        args.config.max_range = pe::parseDoubleOption("--max-range", value);
        return true;
      case kFov:
        args.config.half_vertical_fov = pe::parseDoubleOption("--half-vertical-fov", value);
        return true;
      case kIncidence:
        args.config.max_incidence_angle = pe::parseDoubleOption("--max-incidence-angle", value);
        return true;
      case kSpacing:
        args.config.viewpoint_spacing = pe::parseDoubleOption("--viewpoint-spacing", value);
        return true;
      case kSeed:
        args.seed = pe::parseIntOption("--seed", value);
        return true;
      case kOutput:
        args.output = value;
        return true;
      case kStats:
        args.stats = value;
        return true;
      default:
        return false;
    }
  };
  const int first = pe::parseCommandLine(argc, argv, options, "", printHelp, apply);
  if (first != argc) throw pe::UsageError(std::string("unexpected argument ") + argv[first]);
  if (args.scene.empty() || args.output.empty() || args.bounds.isEmpty()) {
    throw pe::UsageError("--scene, --bounds and --output are required");
  }
  if (args.has_start == !args.trajectory.empty()) {
    throw pe::UsageError("give one of --start and --trajectory");
  }
  pe::checkAsUsage([&] {
    pe::requireInRange("--density", args.density, pe::aboveRange(0.0, 1e5), "per m^2");
    pe::requireInRange("--robot-radius", args.config.robot_radius, pe::aboveRange(0.0, 5.0), "m");
    pe::requireInRange("--viewpoint-spacing", args.config.viewpoint_spacing,
                       pe::closedRange(0.05, 10.0), "m");
    pe::requireInRange("--min-range", args.config.min_range, pe::closedRange(0.0, 100.0), "m");
    pe::requireInRange("--max-range", args.config.max_range,
                       pe::Range{args.config.min_range, 100.0, true, false}, "m");
    pe::requireInRange("--half-vertical-fov", args.config.half_vertical_fov,
                       pe::aboveRange(0.0, 89.0), "deg");
    pe::requireInRange("--max-incidence-angle", args.config.max_incidence_angle,
                       pe::aboveRange(0.0, 90.0), "deg");
  });
  return args;
}

int run(const Arguments& args) {
  pe::StageClock clock;
  pe::SceneMesh scene = pe::readSceneMesh(args.scene);
  if (args.ground_plane) pe::addGroundPlane(&scene);
  const pe::RayCaster caster(scene);
  const pe::SurfaceSamples samples =
      pe::sampleSurface(scene, args.bounds, args.density, static_cast<uint32_t>(args.seed));
  const double sample_ms = clock.lapMs();
  std::vector<uint8_t> observable;
  std::vector<float> first_seen_s;  // with --trajectory: the time stamp of the first pose seeing it
  size_t views = 0;
  if (args.has_start) {
    std::vector<Eigen::Vector3f> viewpoints;
    try {
      viewpoints = pe::reachableViewpoints(scene, args.bounds, args.start, args.config);
    } catch (const std::invalid_argument& error) {
      throw std::runtime_error(std::string("--start: ") + error.what());
    }
    views = viewpoints.size();
    observable = pe::observableFromViewpoints(caster, samples, viewpoints, args.config);
  } else {
    std::vector<Eigen::Isometry3d> poses;
    std::vector<double> stamps;
    const auto trajectory = pe::readTumTrajectory(args.trajectory);
    for (size_t i = 0; i < trajectory.size(); i += args.stride) {
      poses.push_back(trajectory[i].T_world_camera);
      stamps.push_back(trajectory[i].stamp);
    }
    views = poses.size();
    const std::vector<uint32_t> seen_by = pe::firstSeeingPoses(
        caster, samples, poses, pe::PinholeIntrinsics(), 640, 480, args.config);
    for (uint32_t pose : seen_by) {
      observable.push_back(pose != pe::kNotSeen);
      first_seen_s.push_back(pose != pe::kNotSeen ? static_cast<float>(stamps[pose])
                                                  : std::numeric_limits<float>::quiet_NaN());
    }
  }
  const double observe_ms = clock.lapMs();
  size_t seen = 0;
  for (uint8_t o : observable) seen += o;
  pe::AtomicFile file(args.output);
  std::ostream& out = file.stream();
  out << "ply\nformat binary_little_endian 1.0\ncomment polyhedral_exploration ground-truth "
         "samples ("
      << args.density << " per m^2)\nelement vertex " << samples.points.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar observable\n"
      << (first_seen_s.empty() ? "" : "property float first_seen_s\n") << "end_header\n";
  for (size_t i = 0; i < samples.points.size(); ++i) {
    out.write(reinterpret_cast<const char*>(samples.points[i].data()), 12);
    out.put(static_cast<char>(observable[i]));
    if (!first_seen_s.empty()) out.write(reinterpret_cast<const char*>(&first_seen_s[i]), 4);
  }
  file.commit();
  pe::JsonWriter json;
  json.beginObject()
      .field("scene", args.scene)
      .field("samples", static_cast<int>(samples.points.size()))
      .field("observable", static_cast<int>(seen))
      .field("area_m2", samples.area_m2)
      .field("observable_area_m2", seen / args.density)
      .field(args.has_start ? "viewpoints" : "poses", static_cast<int>(views))
      .field("sample_ms", sample_ms)
      .field("observe_ms", observe_ms)
      .endObject();
  if (!args.stats.empty()) pe::writeFileAtomically(args.stats, json.str() + "\n");
  std::printf("%s: %zu of %zu samples (%.1f of %.1f m^2) observable from %zu %s; %.1f s\n",
              kProgram, seen, samples.points.size(), seen / args.density, samples.area_m2, views,
              args.has_start ? "reachable viewpoints" : "poses", (sample_ms + observe_ms) / 1000);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
