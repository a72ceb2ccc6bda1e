// build_map: a TUM RGB-D folder -> world map (PLY) and per-frame statistics (JSON lines). Every
// depth frame with a ground-truth pose becomes a scan polyhedron that is unioned into the map.
#include <getopt.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/frame_memory.h"
#include "polyhedral_exploration/core/map_io.h"
#include "polyhedral_exploration/core/mapping_pipeline.h"
#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/tum_dataset.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/core/world_map.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/frame_selection.h"
#include "polyhedral_exploration/tools/json_writer.h"
#include "polyhedral_exploration/tools/map_options.h"
#include "polyhedral_exploration/tools/progress_bar.h"
#include "polyhedral_exploration/tools/scan_options.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "build_map";

enum Option {
  kOutput = 3000,
  kStats,
  kLoad,
  kEvery,
  kMaxFrames,
  kSaveScans,
  kMeasureSimplification
};

struct Arguments {
  std::string folder, output_path, stats_path, load_path;
  std::string
      save_scans_dir;  // --save-scans: unioned (scan_*) and failed (failed_*) scans, world frame
  int every = 1;
  int max_frames = 0;  // 0: all
  pe::ScanOptions scan;
  pe::WorldMapConfig map;
};

void printHelp() {
  std::cout
      << "Usage: " << kProgram
      << " TUM_FOLDER --output map.ply --stats stats.jsonl [switches]\n\n"
         "Unions the scan polyhedra of a TUM RGB-D sequence (depth.txt, groundtruth.txt, depth\n"
         "PNGs; depth frames get the ground-truth pose nearest in time, within 0.02 s) into a\n"
         "world map of typed faces (thesis chapter 2, 5.6).\n\n"
         "  --output FILE.ply         the map (blocks, double coordinates, face types)\n"
         "  --stats FILE.jsonl        a line per frame: times, map size, union status\n"
         "  --load FILE.ply           continue a saved map\n"
         "  --every N                 use every N-th frame (default 1)\n"
         "  --max-frames N            stop after N frames (default all)\n"
         "  --save-scans DIR          write every unioned scan polyhedron (world frame) as\n"
         "                            DIR/scan_FRAME.ply, and every rejected one as\n"
         "                            DIR/failed_FRAME.ply (benchmarks, debugging)\n"
         "  --measure-simplification  measure how far each re-simplification moved the observed\n"
         "                            surface (simplification_* in the stats; slower)\n\n"
      << pe::mapOptionsHelp() << "\n"
      << pe::scanOptionsHelp() << "  (build_map: --target-faces " << pe::kMapScanTargetFaces
      << " unless --limit or --target-faces is given, -f " << 1000 * pe::kMapScanFrontierDistance
      << " unless -f or --frontier-distance is given)\n\nExit status: 0 ok, 1 bad input, 2 usage "
         "error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<option> options = {
      {"output", required_argument, nullptr, kOutput},
      {"stats", required_argument, nullptr, kStats},
      {"load", required_argument, nullptr, kLoad},
      {"every", required_argument, nullptr, kEvery},
      {"max-frames", required_argument, nullptr, kMaxFrames},
      {"save-scans", required_argument, nullptr, kSaveScans},
      {"measure-simplification", no_argument, nullptr, kMeasureSimplification}};
  pe::appendScanLongOptions(&options);
  pe::appendMapLongOptions(&options);
  auto apply = [&](int code, const char* value) {
    if (pe::applyScanOption(code, value, &args.scan)) return true;
    if (pe::applyMapOption(code, value, &args.map)) return true;
    switch (code) {
      case kOutput:
        args.output_path = value;
        return true;
      case kStats:
        args.stats_path = value;
        return true;
      case kLoad:
        args.load_path = value;
        return true;
      case kSaveScans:
        args.save_scans_dir = value;
        return true;
      case kMeasureSimplification:
        args.map.measure_simplification = true;
        return true;
      case kEvery:
        args.every = pe::parseIntOption("--every", value);
        if (args.every < 1) throw pe::UsageError("--every must be >= 1");
        return true;
      case kMaxFrames:
        args.max_frames = pe::parseIntOption("--max-frames", value);
        if (args.max_frames < 0) throw pe::UsageError("--max-frames must be >= 0");
        return true;
      default:
        return false;
    }
  };
  const int first_operand =
      pe::parseCommandLine(argc, argv, options, pe::kScanShortOptions, printHelp, apply);
  if (first_operand + 1 != argc) throw pe::UsageError("give exactly one TUM folder");
  args.folder = argv[first_operand];
  args.scan.finishForMap();
  pe::checkAsUsage([&] {
    args.map.validate();
    args.scan.config.validate();
    pe::requireInRange("--depth-scale", args.scan.depth_scale, pe::kDepthScaleRange, "counts/m");
  });
  return args;
}

int run(const Arguments& args) {
  if (!pe::keepFreedMemoryForReuse()) {  // frame after frame: no page faults for the same buffers
    std::fprintf(stderr, "%s: mallopt refused; frames may page-fault more\n", kProgram);
  }
  const pe::TumSequence sequence = pe::readTumSequence(args.folder);
  pe::MappingPipeline pipeline(args.scan.config, args.load_path.empty()
                                                     ? pe::WorldMap(args.map)
                                                     : pe::loadMap(args.load_path, args.map));
  const pe::WorldMap& map = pipeline.map();
  const std::vector<const pe::TumFrame*> frames =
      pe::selectFrames(sequence, 0, args.every, args.max_frames);
  if (frames.empty()) {
    throw std::runtime_error(args.folder + ": no depth frame with a ground-truth pose (" +
                             std::to_string(sequence.frames_without_pose) + " without one)");
  }
  if (!args.save_scans_dir.empty()) {  // made before the first frame, as render_frames does
    std::error_code error;
    std::filesystem::create_directories(args.save_scans_dir, error);
    if (!std::filesystem::is_directory(args.save_scans_dir)) {
      throw std::runtime_error("--save-scans " + args.save_scans_dir + ": cannot make the folder" +
                               (error ? " (" + error.message() + ")" : std::string()));
    }
  }
  std::unique_ptr<pe::AtomicFile> stats;  // written line by line, in place only at the end
  if (!args.stats_path.empty()) stats = std::make_unique<pe::AtomicFile>(args.stats_path);
  bool intrinsics_checked = false;  // against the first frame read: a usage mistake if wrong
  std::string first_failure;
  pe::ProgressBar progress(kProgram, static_cast<int>(frames.size()));
  std::vector<double> scan_ms, union_ms, simplify_ms;
  int failed = 0, unreadable = 0;
  double measured_m2 = 0.0, beyond_m2 = 0.0, deviation_max_m = 0.0;  // --measure-simplification
  for (size_t i = 0; i < frames.size(); ++i) {
    const pe::TumFrame& frame = *frames[i];
    pe::JsonWriter line;
    line.beginObject().field("frame", static_cast<int>(i)).field("stamp", frame.stamp);
    try {
      pe::DepthImage depth;
      const auto read_depth = [&]() -> const pe::DepthImage& {
        depth = pe::readTumDepthPng(frame.depth_path, args.scan.depth_scale);
        if (!intrinsics_checked) {
          pe::checkAsUsage([&] { args.scan.intrinsics.validate(depth.width, depth.height); });
          intrinsics_checked = true;
        }
        return depth;
      };
      pe::Polyhedron scan;
      const pe::FrameReport frame_report =
          pipeline.process(read_depth, args.scan.intrinsics, frame.T_world_camera, &scan);
      const pe::IntegrationReport& report = frame_report.integration;
      const pe::MapStats size = map.size();
      if (frame_report.scanned && !args.save_scans_dir.empty()) {
        char name[40];
        std::snprintf(name, sizeof(name), frame_report.ok ? "/scan_%04zu.ply" : "/failed_%04zu.ply",
                      i);
        pe::writePolyhedronPly(args.save_scans_dir + name, scan,
                               pe::PlyEncoding::kBinaryLittleEndian);
      }
      if (frame_report.scanned) {  // the medians are over the new views
        scan_ms.push_back(frame_report.scan_times.total());
        union_ms.push_back(report.unionStageMs());
        simplify_ms.push_back(report.simplify_ms);
      }
      measured_m2 += report.simplification_measured_m2;
      beyond_m2 += report.simplification_beyond_m2;
      deviation_max_m = std::max(deviation_max_m, report.simplification_max_m);
      failed += frame_report.ok ? 0 : 1;
      if (!frame_report.ok && first_failure.empty()) first_failure = frame_report.status;
      line.field("scan_ms", frame_report.scan_times.total())
          .field("scan_faces", frame_report.scan_faces)
          .field("settle_ms", report.settle_ms)
          .field("clip_ms", report.clip_ms)
          .field("union_ms", report.unionStageMs())
          .field("simplify_ms", report.simplify_ms)
          .field("validate_ms", report.validate_ms)
          .field("other_ms", report.other_ms)
          .field("frame_ms", frame_report.wall_ms)
          .field("blocks_touched", report.blocks_touched)
          .field("blocks_changed", report.blocks_changed)
          .field("map_blocks", size.blocks)
          .field("map_faces", size.faces)
          .field("map_vertices", size.vertices)
          .field("map_bytes", size.bytes)
          .field("keyframe", report.keyframe)
          .field("retries", report.retries)
          .field("simplifications_dropped", report.simplifications_dropped)
          .field("frozen_regions", report.frozen_regions)
          .field("exact_operations", report.exact_operations)
          .field("rounding_repairs", report.rounding_repairs)
          .field("clip_fallbacks", report.clip_fallbacks)
          .field("welded_clusters", report.welded_clusters)
          .field("welds_refused", report.welds_refused)
          .field("faces_retyped", report.faces_retyped)
          .field("intersection_vertices", report.intersection_vertices)
          .field("unsimplified_faces", report.unsimplified_faces);
      // Tested only for views near a keyframe (WorldMapConfig::keyframe_news_fraction).
      if (frame_report.news_fraction >= 0.0)
        line.field("news_fraction", frame_report.news_fraction);
      if (args.map.measure_simplification) {
        line.field("simplification_measured_m2", report.simplification_measured_m2)
            .field("simplification_beyond_m2", report.simplification_beyond_m2)
            .field("simplification_max_m", report.simplification_max_m);
      }
      line.field("union_status", frame_report.status);
      char detail[96];
      if (frame_report.scanned) {
        std::snprintf(detail, sizeof(detail), "| map %d faces | union %.0f ms%s", size.faces,
                      report.unionStageMs(), frame_report.ok ? "" : " | FAILED");
      } else {
        std::snprintf(detail, sizeof(detail), "| %s", frame_report.ok ? "known view" : "FAILED");
      }
      progress.update(static_cast<int>(i + 1), detail);
    } catch (const pe::UsageError&) {
      throw;
    } catch (const std::exception& error) {  // an unreadable frame is skipped, counted and reported
      ++unreadable;
      if (first_failure.empty()) first_failure = error.what();
      line.field("union_status", std::string("frame skipped: ") + error.what());
      progress.update(static_cast<int>(i + 1), "| frame skipped");
    }
    line.endObject();
    if (stats) stats->stream() << line.str() << "\n";
  }
  const size_t integrated = frames.size() - unreadable - failed;
  if (integrated == 0) {
    throw std::runtime_error("none of the " + std::to_string(frames.size()) + " frames of " +
                             args.folder + " could be used (" + std::to_string(failed) +
                             " rejected, " + std::to_string(unreadable) +
                             " unreadable; the first: " + first_failure + ")");
  }
  if (!args.output_path.empty()) pe::saveMap(args.output_path, map);
  if (stats) stats->commit();
  const pe::MapStats s = map.stats();
  std::printf("%s: %zu frames integrated (%d failed unions, %d unreadable, %d without a pose)\n",
              kProgram, integrated, failed, unreadable, sequence.frames_without_pose);
  std::printf("  new views   %zu of the frames were scanned (the rest repeat a keyframe's view)\n",
              scan_ms.size());
  std::printf("  per view    median scan %.1f ms, union %.1f ms, simplify %.1f ms\n",
              pe::median(scan_ms), pe::median(union_ms), pe::median(simplify_ms));
  std::printf(
      "  map         %d blocks, %d faces, %d vertices, %.2f MB; obstacle %.2f m^2, frontier %.2f "
      "m^2, "
      "volume %.2f m^3\n",
      s.blocks, s.faces, s.vertices, s.bytes / 1e6, s.obstacle_area_m2, s.frontier_area_m2,
      s.volume_m3);
  if (args.map.measure_simplification) {
    std::printf(
        "  simplified  %.2f of %.1f m^2 of obstacle surface moved farther than %.0f mm "
        "(%.2f%%), at most %.1f mm\n",
        beyond_m2, measured_m2, 1000 * args.map.simplify_tolerance,
        measured_m2 > 0 ? 100 * beyond_m2 / measured_m2 : 0.0, 1000 * deviation_max_m);
  }
  if (!args.output_path.empty()) std::printf("  wrote %s\n", args.output_path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
