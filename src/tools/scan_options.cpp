#include "polyhedral_exploration/tools/scan_options.h"

#include <limits>

#include "polyhedral_exploration/tools/cli_parse.h"

namespace polyhedral_exploration {
namespace {

enum LongOnly {
  kFx = 1000,
  kFy,
  kCx,
  kCy,
  kDepthScale,
  kLimit,
  kTargetFaces,
  kFrontierDistance,
  kOcclusionAngle,
  kMaxTypeChange,
  kTypeChangeCost,
  kPaceTypeBudget,
  kFlipEdges,
  kFarFrontierWeight,
  kMinDepth,
  kMaxDepth,
  kValueBand,
  kFlatBlockTolerance,
  kFillHoles,
  kBoundEnclosedMissing,
  kBoundMissingWithin,
  kBoundMissingNearest,
  kCropDeadBorder,
  kOcclusionMinFaces,
};

}  // namespace

const char kScanShortOptions[] = "c:of:m:";

void ScanOptions::finish(int default_target_faces) {
  if (!target_faces_given && !limit_given && default_target_faces > 0) {
    config.reduction.target_faces = default_target_faces;
    target_faces_given = true;
  }
  if (target_faces_given && !limit_given) {
    config.reduction.limit = std::numeric_limits<double>::infinity();
  }
}

void ScanOptions::finishForMap() {
  finish(kMapScanTargetFaces);
  if (!frontier_distance_given) config.preparation.frontier_distance = kMapScanFrontierDistance;
  if (!crop_dead_border_given) config.preparation.crop_dead_border = kMapScanCropDeadBorder;
  if (!bound_missing_within_given) {
    config.preparation.bound_missing_within = kMapScanBoundMissingWithin;
  }
  if (!pace_type_budget_given) config.reduction.pace_type_budget = kMapScanPaceTypeBudget;
  if (!flip_edges_given) config.flipping.flip_edges = kMapScanFlipEdges;
  if (!far_frontier_weight_given) config.reduction.far_frontier_weight = kMapScanFarFrontierWeight;
}

void appendScanLongOptions(std::vector<option>* options) {
  const option scan[] = {
      {"crop", required_argument, nullptr, 'c'},
      {"no-origin", no_argument, nullptr, 'o'},
      {"method", required_argument, nullptr, 'm'},
      {"fx", required_argument, nullptr, kFx},
      {"fy", required_argument, nullptr, kFy},
      {"cx", required_argument, nullptr, kCx},
      {"cy", required_argument, nullptr, kCy},
      {"depth-scale", required_argument, nullptr, kDepthScale},
      {"limit", required_argument, nullptr, kLimit},
      {"target-faces", required_argument, nullptr, kTargetFaces},
      {"frontier-distance", required_argument, nullptr, kFrontierDistance},
      {"occlusion-angle", required_argument, nullptr, kOcclusionAngle},
      {"max-type-change", required_argument, nullptr, kMaxTypeChange},
      {"type-change-cost", required_argument, nullptr, kTypeChangeCost},
      {"pace-type-budget", required_argument, nullptr, kPaceTypeBudget},
      {"flip-edges", required_argument, nullptr, kFlipEdges},
      {"far-frontier-weight", required_argument, nullptr, kFarFrontierWeight},
      {"min-depth", required_argument, nullptr, kMinDepth},
      {"max-depth", required_argument, nullptr, kMaxDepth},
      {"value-band", required_argument, nullptr, kValueBand},
      {"flat-block-tolerance", required_argument, nullptr, kFlatBlockTolerance},
      {"fill-holes", required_argument, nullptr, kFillHoles},
      {"bound-enclosed-missing", required_argument, nullptr, kBoundEnclosedMissing},
      {"bound-missing-within", required_argument, nullptr, kBoundMissingWithin},
      {"bound-missing-nearest", required_argument, nullptr, kBoundMissingNearest},
      {"crop-dead-border", required_argument, nullptr, kCropDeadBorder},
      {"occlusion-min-faces", required_argument, nullptr, kOcclusionMinFaces},
  };
  options->insert(options->end(), std::begin(scan), std::end(scan));
}

bool applyScanOption(int code, const char* argument, ScanOptions* options) {
  ScanToPolyhedronConfig& config = options->config;
  switch (code) {
    case 'c':
      config.preparation.crop = parseIntOption("-c/--crop", argument);
      return true;
    case 'o':
      config.connect_origin = false;
      return true;
    case 'f':  // the thesis's switch is in millimetres
      config.preparation.frontier_distance = parseDoubleOption("-f", argument) / 1000.0;
      options->frontier_distance_given = true;
      return true;
    case 'm':
      config.reduction.method = parseIntOption("-m/--method", argument);
      return true;
    case kFx:
      options->intrinsics.fx = parseDoubleOption("--fx", argument);
      return true;
    case kFy:
      options->intrinsics.fy = parseDoubleOption("--fy", argument);
      return true;
    case kCx:
      options->intrinsics.cx = parseDoubleOption("--cx", argument);
      return true;
    case kCy:
      options->intrinsics.cy = parseDoubleOption("--cy", argument);
      return true;
    case kDepthScale:
      options->depth_scale = parseDoubleOption("--depth-scale", argument);
      return true;
    case kLimit:
      config.reduction.limit = parseDoubleOption("--limit", argument);
      options->limit_given = true;
      return true;
    case kTargetFaces:
      config.reduction.target_faces = parseIntOption("--target-faces", argument);
      options->target_faces_given = true;
      return true;
    case kFrontierDistance:
      config.preparation.frontier_distance = parseDoubleOption("--frontier-distance", argument);
      options->frontier_distance_given = true;
      return true;
    case kOcclusionAngle:
      config.typing.occlusion_angle = parseDoubleOption("--occlusion-angle", argument);
      return true;
    case kMaxTypeChange:
      config.reduction.max_type_change = parseDoubleOption("--max-type-change", argument);
      return true;
    case kOcclusionMinFaces:
      config.typing.occlusion_min_faces = parseIntOption("--occlusion-min-faces", argument);
      return true;
    case kFillHoles:
      config.preparation.fill_holes = parseIntOption("--fill-holes", argument);
      return true;
    case kBoundEnclosedMissing:
      config.preparation.bound_enclosed_missing =
          parseFlagOption("--bound-enclosed-missing", argument);
      return true;
    case kBoundMissingWithin:
      config.preparation.bound_missing_within = parseIntOption("--bound-missing-within", argument);
      options->bound_missing_within_given = true;
      return true;
    case kBoundMissingNearest:
      config.preparation.bound_missing_nearest =
          parseFlagOption("--bound-missing-nearest", argument);
      return true;
    case kCropDeadBorder:
      config.preparation.crop_dead_border = parseFlagOption("--crop-dead-border", argument);
      options->crop_dead_border_given = true;
      return true;
    case kValueBand:
      config.reduction.value_band = parseDoubleOption("--value-band", argument);
      return true;
    case kTypeChangeCost:
      config.reduction.type_change_cost = parseDoubleOption("--type-change-cost", argument);
      return true;
    case kPaceTypeBudget:
      config.reduction.pace_type_budget = parseFlagOption("--pace-type-budget", argument);
      options->pace_type_budget_given = true;
      return true;
    case kFlipEdges:
      config.flipping.flip_edges = parseFlagOption("--flip-edges", argument);
      options->flip_edges_given = true;
      return true;
    case kFarFrontierWeight:
      config.reduction.far_frontier_weight = parseDoubleOption("--far-frontier-weight", argument);
      options->far_frontier_weight_given = true;
      return true;
    case kFlatBlockTolerance:
      config.reduction.flat_block_tolerance = parseDoubleOption("--flat-block-tolerance", argument);
      return true;
    case kMinDepth:
      config.preparation.min_depth = parseDoubleOption("--min-depth", argument);
      return true;
    case kMaxDepth:
      config.preparation.max_depth = parseDoubleOption("--max-depth", argument);
      return true;
    default:
      return false;
  }
}

std::string scanOptionsHelp() {
  const ScanOptions d;
  const auto& c = d.config;
  auto num = [](double x) {
    std::string s = std::to_string(x);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return "Scan switches (thesis letters; long names = ROS parameter names):\n"
         "  -c, --crop N              pixels cut from every side (default " +
         std::to_string(c.preparation.crop) +
         ")\n"
         "  -o, --no-origin           do not connect the boundary to the camera origin: output "
         "the\n"
         "                            open surface, not a polyhedron\n"
         "  -f MM                     frontier distance in millimetres (default " +
         num(c.preparation.frontier_distance * 1000) +
         ")\n"
         "      --frontier-distance M the same in metres\n"
         "  -m, --method 0|1|2|3      contribution value: 0 LSQ (Eq. 3.3-3.6), 1 centroid\n"
         "                            (Eq. 3.1-3.2), 2 plane distance, 3 quadric error (default " +
         std::to_string(c.reduction.method) +
         ")\n"
         "      --limit M             stop reducing when the lowest contribution exceeds M metres\n"
         "                            (default " +
         num(c.reduction.limit) +
         "; off when only --target-faces is given)\n"
         "      --target-faces N      stop when the grid mesh has N faces (the polyhedron adds "
         "its\n"
         "                            closing faces)\n"
         "      --occlusion-angle DEG faces seen more grazing than this are frontier-occlusion\n"
         "                            (default " +
         num(c.typing.occlusion_angle) +
         "; 90 = off)\n"
         "      --occlusion-min-faces N  grazing faces are frontier-occlusion only in connected\n"
         "                            groups of at least N faces (default " +
         std::to_string(c.typing.occlusion_min_faces) +
         ")\n"
         "      --max-type-change F   share of full-resolution faces whose type the reduction may\n"
         "                            change (default " +
         num(c.reduction.max_type_change) +
         ")\n"
         "      --type-change-cost M  metres of value per face a type-boundary removal moves\n"
         "                            between frontier and obstacle (default " +
         num(c.reduction.type_change_cost) +
         ")\n"
         "      --pace-type-budget 0|1  1: with a face target, spend the type-change budget no\n"
         "                            faster than the faces approach the target (default " +
         std::to_string(c.reduction.pace_type_budget ? 1 : 0) + "; for maps " +
         std::to_string(kMapScanPaceTypeBudget ? 1 : 0) +
         ")\n"
         "      --flip-edges 0|1      1: flip the shared edge of two obstacle faces where the\n"
         "                            other diagonal fits the measured points better (default " +
         std::to_string(c.flipping.flip_edges ? 1 : 0) + "; for maps " +
         std::to_string(kMapScanFlipEdges ? 1 : 0) +
         ")\n"
         "      --far-frontier-weight W  weight of frontier-far faces in the quadric error (-m "
         "3),\n"
         "                            against 1 for observed ones (default " +
         num(c.reduction.far_frontier_weight) + "; for maps " + num(kMapScanFarFrontierWeight) +
         ")\n"
         "      --value-band B        remove vertices within a factor 1+B of the lowest value\n"
         "                            together, in sweeps (default " +
         num(c.reduction.value_band) +
         "); 0 = exact lowest-first order (the\n"
         "                            thesis's binary heap; slower)\n"
         "      --flat-block-tolerance M  first replace blocks of up to 16x16 pixels of one type\n"
         "                            whose points lie within M metres of a plane by fans, at\n"
         "                            once (default " +
         num(c.reduction.flat_block_tolerance) +
         "; 0 = off)\n"
         "      --fill-holes N        fill missing-data components of at most N pixels (sensor\n"
         "                            dropouts) from their border (default " +
         std::to_string(c.preparation.fill_holes) +
         "; 0 = off)\n"
         "      --bound-enclosed-missing 0|1  1: missing data not touching the frame border is\n"
         "                            re-projected to the deepest depth around it, not to the\n"
         "                            frontier distance (default " +
         std::to_string(c.preparation.bound_enclosed_missing ? 1 : 0) +
         ")\n"
         "      --bound-missing-within N  missing pixels within N pixels of measured depth are\n"
         "                            re-projected to the deepest depth there (default " +
         std::to_string(c.preparation.bound_missing_within) + "; 0 = off; for maps " +
         std::to_string(kMapScanBoundMissingWithin) +
         ")\n"
         "      --bound-missing-nearest 0|1  1: ... to the nearest of the measured depths next\n"
         "                            to them in their row and column, not the deepest in the\n"
         "                            window (default " +
         std::to_string(c.preparation.bound_missing_nearest ? 1 : 0) +
         ")\n"
         "      --crop-dead-border 0|1  1: also cut edge rows and columns that are at least 90%\n"
         "                            missing (default " +
         std::to_string(c.preparation.crop_dead_border ? 1 : 0) + "; for maps " +
         std::to_string(kMapScanCropDeadBorder ? 1 : 0) +
         ")\n"
         "      --min-depth M         depths below this count as missing (default " +
         num(c.preparation.min_depth) +
         ")\n"
         "      --max-depth M         depths beyond this count as missing (default " +
         num(c.preparation.max_depth) +
         ")\n"
         "      --fx --fy --cx --cy   pinhole intrinsics in pixels (default 525 525 319.5 239.5)\n"
         "      --depth-scale S       depth PNG counts per metre (default 5000, TUM)\n";
}

}  // namespace polyhedral_exploration
