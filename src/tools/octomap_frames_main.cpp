// octomap_frames: a TUM RGB-D folder -> an OctoMap OcTree (.bt), the voxel baseline beside
// build_map. The same frames, poses and missing-data rule (build_map's scan switches), so that
// the two maps differ only in the representation. Bad input exits 1 with one line; a usage
// mistake exits 2.
#include <getopt.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/octomap_insertion.h"
#include "polyhedral_exploration/core/scan_grid.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/frame_selection.h"
#include "polyhedral_exploration/tools/json_writer.h"
#include "polyhedral_exploration/tools/scan_options.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "octomap_frames";

enum Option { kOutput = 3000, kStats, kResolution, kEvery, kFirst, kMaxFrames, kStride };

struct Arguments {
  std::string folder, output_path, stats_path;
  pe::OctomapConfig octomap;
  int every = 1;
  int first = 0;
  int max_frames = 0;  // 0: all
  int stride = 1;
  pe::ScanOptions scan;
};

void printHelp() {
  std::cout
      << "Usage: " << kProgram
      << " TUM_FOLDER --output map.bt [--stats stats.json] [switches]\n\n"
         "Inserts the depth frames of a TUM RGB-D folder (each with the ground-truth pose\n"
         "nearest in time, as build_map) into an OctoMap OcTree and writes it (.bt). A\n"
         "measured pixel is a ray ending in an occupied voxel; a missing one, re-projected by\n"
         "the scan switches' rule (build_map's defaults), a free ray with no occupied end.\n\n"
         "  --output FILE.bt     the tree (OctoMap binary: free and occupied voxels)\n"
         "  --stats FILE.json    frames, ms per frame, leaves, bytes in memory and on disk\n"
         "  --resolution M       voxel edge in metres (default 0.05)\n"
         "  --every N            use every N-th frame (default 1) ...\n"
         "  --first K            ... starting at frame K (default 0)\n"
         "  --max-frames N       stop after N frames (default all)\n"
         "  --stride S           every S-th pixel in rows and columns (default 1: all)\n\n"
      << pe::scanOptionsHelp() << "\nExit status: 0 ok, 1 bad input, 2 usage error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<option> options = {{"output", required_argument, nullptr, kOutput},
                                 {"stats", required_argument, nullptr, kStats},
                                 {"resolution", required_argument, nullptr, kResolution},
                                 {"every", required_argument, nullptr, kEvery},
                                 {"first", required_argument, nullptr, kFirst},
                                 {"max-frames", required_argument, nullptr, kMaxFrames},
                                 {"stride", required_argument, nullptr, kStride}};
  pe::appendScanLongOptions(&options);
  const auto positive = [](const char* name, int value, int low) {
    if (value < low) throw pe::UsageError(std::string(name) + " must be >= " + std::to_string(low));
    return value;
  };
  auto apply = [&](int code, const char* value) {
    if (pe::applyScanOption(code, value, &args.scan)) return true;
    switch (code) {
      case kOutput:
        args.output_path = value;
        return true;
      case kStats:
        args.stats_path = value;
        return true;
      case kResolution:
        args.octomap.resolution = pe::parseDoubleOption("--resolution", value);
        return true;
      case kEvery:
        args.every = positive("--every", pe::parseIntOption("--every", value), 1);
        return true;
      case kFirst:
        args.first = positive("--first", pe::parseIntOption("--first", value), 0);
        return true;
      case kMaxFrames:
        args.max_frames = positive("--max-frames", pe::parseIntOption("--max-frames", value), 0);
        return true;
      case kStride:
        args.stride = positive("--stride", pe::parseIntOption("--stride", value), 1);
        return true;
      default:
        return false;
    }
  };
  const int first_operand =
      pe::parseCommandLine(argc, argv, options, pe::kScanShortOptions, printHelp, apply);
  if (first_operand + 1 != argc) throw pe::UsageError("give exactly one TUM folder");
  if (args.output_path.empty()) throw pe::UsageError("--output is required");
  args.folder = argv[first_operand];
  args.scan.finishForMap();
  pe::checkAsUsage([&] {
    args.octomap.validate();
    args.scan.config.validate();
  });
  return args;
}

int run(const Arguments& args) {
  const pe::TumSequence sequence = pe::readTumSequence(args.folder);
  const std::vector<const pe::TumFrame*> frames =
      pe::selectFrames(sequence, args.first, args.every, args.max_frames);
  if (frames.empty()) throw std::runtime_error(args.folder + ": no depth frame selected");
  octomap::OcTree tree = pe::makeOcTree(args.octomap);
  std::vector<double> frame_ms;
  int unreadable = 0;
  bool intrinsics_checked = false;
  for (const pe::TumFrame* frame : frames) {
    pe::DepthImage depth;
    try {
      depth = pe::readTumDepthPng(frame->depth_path, args.scan.depth_scale);
    } catch (const std::exception& error) {  // one line, the frame skipped
      std::fprintf(stderr, "%s: %s: skipped (%s)\n", kProgram, frame->depth_path.c_str(),
                   error.what());
      ++unreadable;
      continue;
    }
    if (!intrinsics_checked) {
      pe::checkAsUsage([&] { args.scan.intrinsics.validate(depth.width, depth.height); });
      intrinsics_checked = true;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      const pe::ScanGrid grid =
          pe::prepareScanGrid(depth, args.scan.intrinsics, args.scan.config.preparation);
      pe::insertScanGrid(&tree, grid, frame->T_world_camera, args.stride);
    } catch (const std::invalid_argument& error) {  // e.g. a frame without any valid depth
      std::fprintf(stderr, "%s: %s: skipped (%s)\n", kProgram, frame->depth_path.c_str(),
                   error.what());
      ++unreadable;
      continue;
    }
    frame_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  if (frame_ms.empty()) throw std::runtime_error(args.folder + ": no frame could be inserted");
  tree.prune();  // children of one state merged, as octomap_server keeps its trees
  std::ostringstream bytes;
  std::streambuf* const log = std::cerr.rdbuf(nullptr);  // liboctomap's debug lines ("done.")
  const bool written = tree.writeBinaryConst(bytes);
  std::cerr.rdbuf(log);
  if (!written) throw std::runtime_error("the tree could not be written");
  pe::writeFileAtomically(args.output_path, bytes.str());
  size_t occupied = 0, free = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    (tree.isNodeOccupied(*it) ? occupied : free) += 1;
  pe::JsonWriter json;
  json.beginObject()
      .field("folder", args.folder)
      .field("resolution_m", args.octomap.resolution)
      .field("frames", static_cast<int>(frame_ms.size()))
      .field("frames_skipped", unreadable)
      .field("frame_ms_median", pe::median(frame_ms))
      .field("frame_ms_max", *std::max_element(frame_ms.begin(), frame_ms.end()))
      .field("occupied_leaves", occupied)
      .field("free_leaves", free)
      .field("memory_bytes", tree.memoryUsage())
      .field("file_bytes", bytes.str().size())
      .endObject();
  if (!args.stats_path.empty()) pe::writeFileAtomically(args.stats_path, json.str() + "\n");
  std::printf(
      "%s: %zu frames at %g m: %.1f ms a frame (median), %zu occupied and %zu free "
      "leaves, %zu bytes in memory, %zu in %s\n",
      kProgram, frame_ms.size(), args.octomap.resolution, pe::median(frame_ms), occupied, free,
      tree.memoryUsage(), bytes.str().size(), args.output_path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
