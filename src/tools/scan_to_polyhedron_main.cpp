// scan_to_polyhedron: one depth frame (TUM depth PNG or organized PCD) -> typed polyhedron (PLY)
// and stage statistics (JSON). Bad input exits 1 with one line; a usage mistake exits 2.
#include <getopt.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "polyhedral_exploration/core/atomic_file.h"
#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/depth_png.h"
#include "polyhedral_exploration/core/mesh_validation.h"
#include "polyhedral_exploration/core/pcd_io.h"
#include "polyhedral_exploration/core/ply_io.h"
#include "polyhedral_exploration/core/rigid_pose.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"
#include "polyhedral_exploration/core/surface_distance.h"
#include "polyhedral_exploration/core/value_check.h"
#include "polyhedral_exploration/tools/cli_parse.h"
#include "polyhedral_exploration/tools/json_writer.h"
#include "polyhedral_exploration/tools/scan_options.h"

namespace pe = polyhedral_exploration;

namespace {

constexpr const char* kProgram = "scan_to_polyhedron";

enum Option { kDepth = 2000, kPcd, kPose, kOutput, kStats, kAscii, kNoEvaluate };

struct Arguments {
  pe::ScanOptions scan;
  std::string depth_path, pcd_path, output_path, stats_path;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // --pose
  bool ascii = false;
  bool evaluate = true;
};

void printHelp() {
  std::cout
      << "Usage: " << kProgram
      << " (--depth FILE.png | --pcd FILE.pcd) [switches] [--output FILE.ply] [--stats "
         "FILE.json]\n\n"
         "Turns one depth frame into a closed polyhedron of observed free space whose faces\n"
         "are typed obstacle (0), frontier-far (1), frontier-side (2) or frontier-occlusion\n"
         "(3), after the diploma thesis 'A geometric approach to exploration of an unknown\n"
         "3D environment' (chapter 3).\n\n"
         "Input and output:\n"
         "      --depth FILE.png      TUM depth PNG (16-bit, value / depth-scale = metres)\n"
         "      --pcd FILE.pcd        organized PCD (x y z, camera optical frame, NaN = missing)\n"
         "      --pose \"tx ty tz qx qy qz qw\"  camera pose in the world (default identity)\n"
         "      --output FILE.ply     typed polyhedron (binary; --ascii for text)\n"
         "      --stats FILE.json     time per stage, counts, reduction error\n"
         "      --no-evaluate         skip the error and validity evaluation\n\n"
      << pe::scanOptionsHelp() << "\nExit status: 0 ok, 1 bad input, 2 usage error.\n";
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::vector<option> options = {{"depth", required_argument, nullptr, kDepth},
                                 {"pcd", required_argument, nullptr, kPcd},
                                 {"pose", required_argument, nullptr, kPose},
                                 {"output", required_argument, nullptr, kOutput},
                                 {"stats", required_argument, nullptr, kStats},
                                 {"ascii", no_argument, nullptr, kAscii},
                                 {"no-evaluate", no_argument, nullptr, kNoEvaluate}};
  pe::appendScanLongOptions(&options);
  auto apply = [&](int code, const char* value) {
    if (pe::applyScanOption(code, value, &args.scan)) return true;
    switch (code) {
      case kDepth:
        args.depth_path = value;
        return true;
      case kPcd:
        args.pcd_path = value;
        return true;
      case kPose:
        pe::checkAsUsage([&] {
          args.T_world_camera = pe::parsePose(value);
          pe::requirePoseWithin("--pose", args.T_world_camera, pe::kDefaultMaxCoordinateM);
        });
        return true;
      case kOutput:
        args.output_path = value;
        return true;
      case kStats:
        args.stats_path = value;
        return true;
      case kAscii:
        args.ascii = true;
        return true;
      case kNoEvaluate:
        args.evaluate = false;
        return true;
      default:
        return false;
    }
  };
  const int first_operand =
      pe::parseCommandLine(argc, argv, options, pe::kScanShortOptions, printHelp, apply);
  if (first_operand < argc)
    throw pe::UsageError(std::string("unexpected argument '") + argv[first_operand] + "'");
  if (args.depth_path.empty() == args.pcd_path.empty()) {
    throw pe::UsageError("give exactly one of --depth FILE.png or --pcd FILE.pcd");
  }
  args.scan.finish();
  pe::checkAsUsage([&] {
    args.scan.config.validate();
    pe::requireInRange("--depth-scale", args.scan.depth_scale, pe::kDepthScaleRange, "counts/m");
  });
  return args;
}

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

int run(const Arguments& args) {
  const auto load_start = std::chrono::steady_clock::now();
  pe::DepthImage depth;
  if (!args.depth_path.empty()) {
    depth = pe::readTumDepthPng(args.depth_path, args.scan.depth_scale);
  } else {
    depth = pe::depthImageFromCloud(pe::readOrganizedPcd(args.pcd_path), args.scan.intrinsics);
  }
  const double load_ms = msSince(load_start);
  pe::checkAsUsage([&] { args.scan.intrinsics.validate(depth.width, depth.height); });
  const Eigen::Isometry3d& T_world_camera = args.T_world_camera;

  pe::ScanIntermediates intermediates;
  const pe::ScanPolyhedronResult result =
      pe::scanToPolyhedron(depth, args.scan.intrinsics, T_world_camera, args.scan.config,
                           args.evaluate ? &intermediates : nullptr);

  const pe::Polyhedron& poly = result.polyhedron;
  const auto counts = poly.faceTypeCounts();
  const pe::ReductionReport& red = result.reduction;
  pe::MeshValidity validity;
  pe::SurfaceDistance error;
  double type_agreement = red.type_agreement;
  if (args.evaluate) {
    validity = pe::validateMesh(poly);
    // Error of the reduced grid surface against the frame's measured points (camera frame).
    pe::Polyhedron surface = pe::buildScanPolyhedron(intermediates.reduced_mesh, false);
    error =
        pe::pointToMeshDistance(intermediates.valid_points_camera, surface.vertices, surface.faces);
    type_agreement = pe::measureTypeAgreement(intermediates.reduced_mesh);
  }
  const std::string input = args.depth_path.empty() ? args.pcd_path : args.depth_path;
  std::printf("%s: %s (%dx%d, %d valid pixels)\n", kProgram, input.c_str(), depth.width,
              depth.height, result.valid_pixels);
  std::printf("  grid mesh   %d vertices, %d faces -> %d vertices, %d faces (stopped: %s)\n",
              red.vertices_before, red.faces_before, red.vertices_after, red.faces_after,
              red.stop_reason.c_str());
  std::printf(
      "  polyhedron  %d vertices, %d faces: %d obstacle, %d frontier-far, %d frontier-side, "
      "%d frontier-occlusion\n",
      poly.vertexCount(), poly.faceCount(), counts[0], counts[1], counts[2], counts[3]);
  std::printf("  time        load %.1f ms |", load_ms);
  const char* separator = " ";
  result.times.forEachStage([&separator](const char* stage, double ms) {
    std::printf("%s%s %.1f", separator, stage, ms);
    separator = ", ";
  });
  std::printf(" = %.1f ms\n", result.times.total());
  if (args.evaluate) {
    std::printf(
        "  quality     error rms %.2f mm, max %.1f mm over %zu points; type agreement "
        "%.2f %%; %s\n",
        1000 * error.rms_m, 1000 * error.max_m, error.points, 100 * type_agreement,
        args.scan.config.connect_origin ? validity.describe().c_str() : "open surface (-o)");
  }
  std::string stats_text;
  if (!args.stats_path.empty()) {
    pe::JsonWriter json;
    const auto& cfg = args.scan.config;
    json.beginObject()
        .field("input", input)
        .field("width", depth.width)
        .field("height", depth.height)
        .field("valid_pixels", result.valid_pixels);
    json.key("config")
        .beginObject()
        .field("crop", cfg.preparation.crop)
        .field("crop_dead_border", cfg.preparation.crop_dead_border)
        .field("fill_holes", cfg.preparation.fill_holes)
        .field("bound_enclosed_missing", cfg.preparation.bound_enclosed_missing)
        .field("bound_missing_within", cfg.preparation.bound_missing_within)
        .field("bound_missing_nearest", cfg.preparation.bound_missing_nearest)
        .field("connect_origin", cfg.connect_origin)
        .field("frontier_distance", cfg.preparation.frontier_distance)
        .field("method", cfg.reduction.method)
        .field("limit", cfg.reduction.limit)
        .field("target_faces", cfg.reduction.target_faces)
        .field("occlusion_angle", cfg.typing.occlusion_angle)
        .field("max_type_change", cfg.reduction.max_type_change)
        .field("type_change_cost", cfg.reduction.type_change_cost)
        .field("pace_type_budget", cfg.reduction.pace_type_budget)
        .field("far_frontier_weight", cfg.reduction.far_frontier_weight)
        .field("flip_edges", cfg.flipping.flip_edges)
        .field("flat_block_tolerance", cfg.reduction.flat_block_tolerance)
        .field("min_depth", cfg.preparation.min_depth)
        .field("fx", args.scan.intrinsics.fx)
        .field("fy", args.scan.intrinsics.fy)
        .field("cx", args.scan.intrinsics.cx)
        .field("cy", args.scan.intrinsics.cy)
        .field("depth_scale", args.scan.depth_scale)
        .endObject();
    json.key("times_ms").beginObject().field("load", load_ms);
    result.times.forEachStage([&json](const char* stage, double ms) { json.field(stage, ms); });
    json.field("total", result.times.total()).endObject();
    json.key("grid_mesh")
        .beginObject()
        .field("vertices_before", red.vertices_before)
        .field("faces_before", red.faces_before)
        .field("vertices_after", red.vertices_after)
        .field("faces_after", red.faces_after)
        .field("stop_reason", red.stop_reason)
        .field("stop_value_m", red.stop_value)
        .field("removed_interior", red.removed_interior)
        .field("removed_border", red.removed_border)
        .field("removed_type_boundary", red.removed_type_boundary)
        .field("flat_blocks", red.flat_blocks)
        .field("removed_flat", red.removed_flat)
        .field("flat_block_ms", red.flat_block_ms)
        .field("passes", red.passes)
        .field("budget_refused", red.budget_refused)
        .field("type_deferred", red.type_deferred)
        .field("type_change_cost_m", red.type_change_cost)
        .field("type_changed_samples", red.type_changed_samples)
        .field("triangulation_refused", red.triangulation_refused)
        .endObject();
    json.key("edge_flips")
        .beginObject()
        .field("flips", result.flipping.flips)
        .field("edges_checked", result.flipping.edges_checked)
        .field("misfit_before_m2", result.flipping.misfit_before_m2)
        .field("misfit_after_m2", result.flipping.misfit_after_m2)
        .endObject();
    json.key("polyhedron")
        .beginObject()
        .field("vertices", poly.vertexCount())
        .field("faces", poly.faceCount());
    json.key("faces_by_type").beginObject();
    for (int t = 0; t < pe::kFaceTypeCount; ++t) {
      json.field(pe::faceTypeName(static_cast<pe::FaceType>(t)), counts[t]);
    }
    json.endObject();
    if (args.evaluate) {
      json.field("valid_solid", validity.isValidSolid())
          .field("closed", validity.closed())
          .field("manifold", validity.manifold())
          .field("self_intersecting", validity.self_intersecting)
          .field("volume_m3", validity.volume_m3)
          .field("euler_characteristic", validity.euler_characteristic);
    }
    json.endObject();
    if (args.evaluate) {
      json.key("error_mm")
          .beginObject()
          .field("rms", 1000 * error.rms_m)
          .field("mean", 1000 * error.mean_m)
          .field("max", 1000 * error.max_m)
          .field("points", error.points)
          .endObject();
    }
    json.field("type_agreement", type_agreement).endObject();
    stats_text = json.str() + "\n";
  }
  // Both outputs at the end, each all or nothing.
  if (!args.output_path.empty()) {
    pe::writePolyhedronPly(
        args.output_path, result.polyhedron,
        args.ascii ? pe::PlyEncoding::kAscii : pe::PlyEncoding::kBinaryLittleEndian);
  }
  if (!stats_text.empty()) pe::writeFileAtomically(args.stats_path, stats_text);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return pe::runCommandLineTool(kProgram, [&] { return run(parseArguments(argc, argv)); });
}
