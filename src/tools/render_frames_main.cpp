// render_frames: the simulated Kinect's frames along a trajectory, as a TUM folder. Renders the
// scene from every pose of a TUM trajectory (the camera's optical frame, e.g. the trajectory.txt
// of an exploration run) with the simulator's camera, and writes depth/<stamp>.png (16-bit,
// 5000 per metre), depth.txt and groundtruth.txt, so that build_map replays the run offline.
#include <getopt.h>

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/sim/depth_camera.h"
#include "polyhedral_exploration/core/sim/ray_caster.h"
#include "polyhedral_exploration/core/sim/scene_mesh.h"
#include "polyhedral_exploration/core/stage_clock.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/tools/cli_parse.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "render_frames";

enum Option { kScene = 7000, kTrajectory, kOutput, kGroundPlane, kNoise, kSeed };

struct Arguments {
  std::string scene, trajectory, output;
  bool ground_plane = true;
  pe::DepthCameraConfig camera;
};

void printHelp() {
  std::cout << "Usage: " << kProgram
            << " --scene S.ply --trajectory T.txt --output DIR [switches]\n\n"
               "Renders the simulated Kinect's depth frames (640x480, fx = fy = 525, 0.5-4.5 m,\n"
               "the simulator's noise) from the poses of a TUM trajectory (the camera's optical\n"
               "frame) and writes them as a TUM folder: DIR/depth/*.png, DIR/depth.txt and\n"
               "DIR/groundtruth.txt. `build_map --tum DIR` then maps them.\n\n"
               "  --scene FILE          PLY, OBJ or STL (metres, z up)\n"
               "  --trajectory FILE     'timestamp tx ty tz qx qy qz qw' lines\n"
               "  --output DIR          created if missing\n"
               "  --ground-plane 0|1    a floor at z = 0, as the simulator's (default 1)\n"
               "  --noise 0|1           the Kinect's noise and disparity steps (default 1)\n"
               "  --seed N              of the noise (default 1, the simulator's)\n\n"
               "Exit status: 0 ok, 1 bad input, 2 usage error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  const std::vector<option> options = {{"scene", required_argument, nullptr, kScene},
                                       {"trajectory", required_argument, nullptr, kTrajectory},
                                       {"output", required_argument, nullptr, kOutput},
                                       {"ground-plane", required_argument, nullptr, kGroundPlane},
                                       {"noise", required_argument, nullptr, kNoise},
                                       {"seed", required_argument, nullptr, kSeed}};
  auto apply = [&](int code, const char* value) {
    switch (code) {
      case kScene:
        args.scene = value;
        return true;
      case kTrajectory:
        args.trajectory = value;
        return true;
      case kOutput:
        args.output = value;
        return true;
      case kGroundPlane:
        args.ground_plane = pe::parseFlagOption("--ground-plane", value);
        return true;
      case kNoise:
        args.camera.noise = pe::parseFlagOption("--noise", value);
        return true;
      case kSeed: {
        const int seed = pe::parseIntOption("--seed", value);
        if (seed < 0) throw pe::UsageError("--seed must be >= 0");
        args.camera.seed = static_cast<uint32_t>(seed);
        return true;
      }
      default:
        return false;
    }
  };
  const int first = pe::parseCommandLine(argc, argv, options, "", printHelp, apply);
  if (first != argc) throw pe::UsageError(std::string("unexpected argument ") + argv[first]);
  if (args.scene.empty() || args.trajectory.empty() || args.output.empty()) {
    throw pe::UsageError("--scene, --trajectory and --output are required");
  }
  return args;
}

std::string stampText(double stamp) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(6) << stamp;
  return text.str();
}

int run(const Arguments& args) {
  pe::StageClock clock;
  const auto poses = pe::readTumTrajectory(args.trajectory);
  pe::SceneMesh scene = pe::readSceneMesh(args.scene);
  if (args.ground_plane) pe::addGroundPlane(&scene);
  const pe::RayCaster caster(scene);
  pe::DepthCamera camera(args.camera);
  std::filesystem::create_directories(args.output + "/depth");
  std::ostringstream depth_list, truth_list;
  depth_list << "# depth frames rendered by " << kProgram << " from " << args.scene << "\n";
  truth_list << "# timestamp tx ty tz qx qy qz qw (the camera's optical frame)\n";
  for (const pe::TumPose& pose : poses) {
    const std::string name = "depth/" + stampText(pose.stamp) + ".png";
    pe::writeTumDepthPng(args.output + "/" + name, camera.render(caster, pose.T_world_camera));
    depth_list << stampText(pose.stamp) << " " << name << "\n";
    const Eigen::Vector3d t = pose.T_world_camera.translation();
    const Eigen::Quaterniond q(pose.T_world_camera.rotation());
    truth_list << stampText(pose.stamp) << std::setprecision(7) << " " << t.x() << " " << t.y()
               << " " << t.z() << " " << q.x() << " " << q.y() << " " << q.z() << " " << q.w()
               << "\n";
  }
  pe::writeFileAtomically(args.output + "/groundtruth.txt", truth_list.str());
  pe::writeFileAtomically(args.output + "/depth.txt", depth_list.str());
  std::printf("%s: %zu frames in %s; %.1f s\n", kProgram, poses.size(), args.output.c_str(),
              clock.lapMs() / 1000);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
