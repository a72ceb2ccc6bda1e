// heldout_eval: a map against depth frames it was not built from (OctoMap's cross-validation
// protocol): of each held-out frame's measured points, the share within the threshold of the map's
// surface, and the share the map claims as free space by more than the threshold (a sensor saw a
// surface where the map says free). For a polyhedral map (PLY) or an OctoMap tree (.bt), so that
// both are measured alike. Bad input exits 1 with one line; a usage mistake exits 2.
#include <getopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include <octomap/OcTree.h>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/free_space_geometry.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/octomap_tree.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/frame_selection.h"
#include "polyhedral_exploration/tools/json_writer.h"
#include "polyhedral_exploration/tools/scan_options.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "heldout_eval";

enum Option {
  kMap = 3000,
  kOctomap,
  kOutput,
  kPoints,
  kEvery,
  kFirst,
  kMaxFrames,
  kStride,
  kThreshold
};

// A tested point's state in the --points PLY (evaluate_map --heldout reads the same codes).
enum PointState : uint8_t { kNear = 0, kContradicted = 1, kNeither = 2 };

struct Arguments {
  std::string folder, map_path, octomap_path, output_path, points_path;
  int every = 2;
  int first = 1;
  int max_frames = 0;  // 0: all
  int stride = 4;
  double threshold = 0.05;  // metres
  pe::ScanOptions scan;     // intrinsics, depth scale, valid depth range
};

// What the protocol asks of a map, in world coordinates (metres).
class HeldOutMap {
 public:
  virtual ~HeldOutMap() = default;
  virtual bool nearSurface(const Eigen::Vector3d& p, double threshold) const = 0;
  virtual bool isFree(const Eigen::Vector3d& p) const = 0;
  // p and the 26 points `threshold` away from it along the axes and the diagonals of the cube
  // around it all lie in free space: p lies inside the free space by about that much.
  bool deepInFree(const Eigen::Vector3d& p, double threshold) const {
    if (!isFree(p)) return false;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
          if (!isFree(p + threshold * d)) return false;
        }
      }
    }
    return true;
  }
};

// A polyhedral map: its obstacle faces are the surface, the inside of its blocks the free space.
class PolyhedralMap : public HeldOutMap {
 public:
  explicit PolyhedralMap(const std::string& path) : map_(pe::loadMap(path)), geometry_(map_) {}
  bool nearSurface(const Eigen::Vector3d& p, double threshold) const override {
    return geometry_.obstacleDistance(p) <= threshold;
  }
  bool isFree(const Eigen::Vector3d& p) const override { return geometry_.isFree(p); }

 private:
  pe::WorldMap map_;
  pe::FreeSpaceGeometry geometry_;
};

// An OcTree: the centres of its occupied voxels are the surface (as evaluate_map --octomap), its
// free voxels the free space.
class VoxelMap : public HeldOutMap {
 public:
  explicit VoxelMap(const std::string& path) : tree_(pe::readOcTree(path)) {
    const int depth = static_cast<int>(tree_->getTreeDepth());
    for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
      if (!tree_->isNodeOccupied(*it)) continue;
      const int size = 1 << (depth - static_cast<int>(it.getDepth()));  // finest voxels a side
      const octomap::OcTreeKey corner =
          tree_->coordToKey(it.getCoordinate() - octomap::point3d(1, 1, 1) *
                                                     (0.5 * (size - 1) * tree_->getResolution()));
      for (int i = 0; i < size; ++i) {
        for (int j = 0; j < size; ++j) {
          for (int k = 0; k < size; ++k) {
            occupied_.insert(pack(corner[0] + i, corner[1] + j, corner[2] + k));
          }
        }
      }
    }
  }
  bool nearSurface(const Eigen::Vector3d& p, double threshold) const override {
    octomap::OcTreeKey key;
    if (!tree_->coordToKeyChecked(p.x(), p.y(), p.z(), key)) return false;
    const double r = tree_->getResolution();
    const int reach = static_cast<int>(std::ceil(threshold / r)) + 1;
    for (int i = -reach; i <= reach; ++i) {
      for (int j = -reach; j <= reach; ++j) {
        for (int k = -reach; k <= reach; ++k) {
          const octomap::point3d c =
              tree_->keyToCoord(octomap::OcTreeKey(key[0] + i, key[1] + j, key[2] + k));
          if ((Eigen::Vector3d(c.x(), c.y(), c.z()) - p).norm() > threshold) continue;
          if (occupied_.count(pack(key[0] + i, key[1] + j, key[2] + k)) != 0) return true;
        }
      }
    }
    return false;
  }
  bool isFree(const Eigen::Vector3d& p) const override { return pe::isFreeVoxel(*tree_, p); }

 private:
  static uint64_t pack(uint64_t x, uint64_t y, uint64_t z) { return (x << 32) | (y << 16) | z; }
  std::unique_ptr<octomap::OcTree> tree_;
  std::unordered_set<uint64_t> occupied_;  // finest keys of the occupied voxels
};

void printHelp() {
  std::cout
      << "Usage: " << kProgram
      << " TUM_FOLDER (--map map.ply | --octomap map.bt) [--output heldout.json] [switches]\n\n"
         "Tests a map on the frames of a TUM folder it was not built from (default: build it\n"
         "from every second frame, --every 2 of build_map or octomap_frames, and test the\n"
         "others). For every measured point (every --stride-th pixel in rows and columns):\n"
         "near, within --threshold of the map's surface (obstacle faces; occupied voxel\n"
         "centres); contradicted, inside the map's free space by more than --threshold.\n\n"
         "  --map FILE.ply      a polyhedral map (build_map, save_map)\n"
         "  --octomap FILE.bt   an OctoMap tree (octomap_frames)\n"
         "  --output FILE.json  per frame and summed\n"
         "  --points FILE.ply   every tested point (float x y z, uchar state: 0 near,\n"
         "                      1 contradicted, 2 neither), for evaluate_map --heldout\n"
         "  --every N           test every N-th frame (default 2) ...\n"
         "  --first K           ... starting at frame K (default 1)\n"
         "  --max-frames N      test at most N frames (default all)\n"
         "  --stride S          pixels (default 4)\n"
         "  --threshold M       metres (default 0.05)\n\n"
      << pe::scanOptionsHelp()
      << "  (only the intrinsics, --depth-scale and the valid depth range matter here)\n\n"
         "Exit status: 0 ok, 1 bad input, 2 usage error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<option> options = {{"map", required_argument, nullptr, kMap},
                                 {"octomap", required_argument, nullptr, kOctomap},
                                 {"output", required_argument, nullptr, kOutput},
                                 {"points", required_argument, nullptr, kPoints},
                                 {"every", required_argument, nullptr, kEvery},
                                 {"first", required_argument, nullptr, kFirst},
                                 {"max-frames", required_argument, nullptr, kMaxFrames},
                                 {"stride", required_argument, nullptr, kStride},
                                 {"threshold", required_argument, nullptr, kThreshold}};
  pe::appendScanLongOptions(&options);
  const auto atLeast = [](const char* name, int value, int low) {
    if (value < low) throw pe::UsageError(std::string(name) + " must be >= " + std::to_string(low));
    return value;
  };
  auto apply = [&](int code, const char* value) {
    if (pe::applyScanOption(code, value, &args.scan)) return true;
    switch (code) {
      case kMap:
        args.map_path = value;
        return true;
      case kOctomap:
        args.octomap_path = value;
        return true;
      case kOutput:
        args.output_path = value;
        return true;
      case kPoints:
        args.points_path = value;
        return true;
      case kEvery:
        args.every = atLeast("--every", pe::parseIntOption("--every", value), 1);
        return true;
      case kFirst:
        args.first = atLeast("--first", pe::parseIntOption("--first", value), 0);
        return true;
      case kMaxFrames:
        args.max_frames = atLeast("--max-frames", pe::parseIntOption("--max-frames", value), 0);
        return true;
      case kStride:
        args.stride = atLeast("--stride", pe::parseIntOption("--stride", value), 1);
        return true;
      case kThreshold:
        args.threshold = pe::parseDoubleOption("--threshold", value);
        if (!(args.threshold > 0.0 && args.threshold <= 1.0))
          throw pe::UsageError("--threshold must lie in (0, 1] m");
        return true;
      default:
        return false;
    }
  };
  const int first_operand =
      pe::parseCommandLine(argc, argv, options, pe::kScanShortOptions, printHelp, apply);
  if (first_operand + 1 != argc) throw pe::UsageError("give exactly one TUM folder");
  if (args.map_path.empty() == args.octomap_path.empty())
    throw pe::UsageError("give one of --map and --octomap");
  args.folder = argv[first_operand];
  args.scan.finishForMap();
  pe::checkAsUsage([&] { args.scan.config.validate(); });
  return args;
}

// The tested points as a binary PLY: float x y z (metres, world frame) and their state.
std::string pointsPly(const std::vector<Eigen::Vector3f>& points,
                      const std::vector<uint8_t>& states) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\ncomment heldout_eval: state 0 near, "
      "1 contradicted, 2 neither\nelement vertex " +
      std::to_string(points.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar state\nend_header\n";
  const size_t header = ply.size();
  ply.resize(header + points.size() * 13);
  char* out = &ply[header];
  for (size_t i = 0; i < points.size(); ++i, out += 13) {
    std::memcpy(out, points[i].data(), 12);  // little-endian floats, as the header says
    out[12] = static_cast<char>(states[i]);
  }
  return ply;
}

int run(const Arguments& args) {
  const pe::TumSequence sequence = pe::readTumSequence(args.folder);
  std::unique_ptr<HeldOutMap> map;
  if (!args.map_path.empty()) {
    map = std::make_unique<PolyhedralMap>(args.map_path);
  } else {
    map = std::make_unique<VoxelMap>(args.octomap_path);
  }
  const pe::ScanPreparationConfig& range = args.scan.config.preparation;
  pe::JsonWriter json;
  json.beginObject()
      .field("folder", args.folder)
      .field("map", args.map_path.empty() ? args.octomap_path : args.map_path)
      .field("threshold_m", args.threshold)
      .key("frames")
      .beginArray();
  long points = 0, near = 0, contradicted = 0;
  std::vector<Eigen::Vector3f> tested;  // with --points
  std::vector<uint8_t> states;
  int frames = 0;
  for (const pe::TumFrame* selected :
       pe::selectFrames(sequence, args.first, args.every, args.max_frames)) {
    const pe::TumFrame& frame = *selected;
    const int f = static_cast<int>(selected - sequence.frames.data());
    pe::DepthImage depth;
    try {
      depth = pe::readTumDepthPng(frame.depth_path, args.scan.depth_scale);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "%s: %s: skipped (%s)\n", kProgram, frame.depth_path.c_str(),
                   error.what());
      continue;
    }
    long frame_points = 0, frame_near = 0, frame_contradicted = 0;
    for (int v = 0; v < depth.height; v += args.stride) {
      for (int u = 0; u < depth.width; u += args.stride) {
        const float z = depth.at(u, v);
        if (!std::isfinite(z) || z < range.min_depth || z > range.max_depth) continue;
        const Eigen::Vector3d p =
            frame.T_world_camera * args.scan.intrinsics.pointAtDepth(u, v, z).cast<double>();
        ++frame_points;
        PointState state = kNeither;
        if (map->nearSurface(p, args.threshold)) {
          ++frame_near;
          state = kNear;
        } else if (map->deepInFree(p, args.threshold)) {
          ++frame_contradicted;
          state = kContradicted;
        }
        if (!args.points_path.empty()) {
          tested.push_back(p.cast<float>());
          states.push_back(state);
        }
      }
    }
    json.beginObject()
        .field("frame", f)
        .field("stamp", frame.stamp)
        .field("points", frame_points)
        .field("near_share", frame_points ? double(frame_near) / frame_points : 0.0)
        .field("contradicted_share", frame_points ? double(frame_contradicted) / frame_points : 0.0)
        .endObject();
    points += frame_points;
    near += frame_near;
    contradicted += frame_contradicted;
    ++frames;
  }
  if (points == 0) throw std::runtime_error(args.folder + ": no measured point in the frames");
  json.endArray()
      .field("frames_tested", frames)
      .field("points", points)
      .field("near_share", double(near) / points)
      .field("contradicted_share", double(contradicted) / points)
      .endObject();
  if (!args.output_path.empty()) pe::writeFileAtomically(args.output_path, json.str() + "\n");
  if (!args.points_path.empty())
    pe::writeFileAtomically(args.points_path, pointsPly(tested, states));
  std::printf(
      "%s: %d held-out frames, %ld points: %.4f within %g m of the surface, %.4f inside "
      "the free space by more than that\n",
      kProgram, frames, points, double(near) / points, args.threshold,
      double(contradicted) / points);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
