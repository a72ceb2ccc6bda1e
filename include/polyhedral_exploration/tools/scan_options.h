// The scan -> polyhedron switches shared by scan_to_polyhedron and build_map. The thesis's
// switches keep their letters (-c crop, -o no origin, -f frontier distance in mm, -m method);
// long options carry the parameter names of the config structs and the ROS parameters.
#pragma once

#include <getopt.h>

#include <string>
#include <vector>

#include "polyhedral_exploration/core/pinhole_intrinsics.h"
#include "polyhedral_exploration/core/scan_to_polyhedron.h"

namespace polyhedral_exploration {

struct ScanOptions {
  ScanToPolyhedronConfig config;
  PinholeIntrinsics intrinsics;  // --fx --fy --cx --cy (pixels)
  double depth_scale = 5000.0;   // --depth-scale: PNG counts per metre
  bool limit_given = false;
  bool target_faces_given = false;
  bool frontier_distance_given = false;  // -f or --frontier-distance
  bool crop_dead_border_given = false;
  bool bound_missing_within_given = false;
  bool pace_type_budget_given = false;
  bool flip_edges_given = false;
  bool far_frontier_weight_given = false;

  // Default stop rule: the contribution limit, unless only --target-faces was given; a tool may
  // default to a face target instead (default_target_faces > 0) when neither was given.
  void finish(int default_target_faces = 0);
  // The defaults of scans that go into a map (build_map, the mapper nodelet), where neither stop
  // rule nor frontier distance was given: kMapScanTargetFaces and kMapScanFrontierDistance; and
  // kMapScanCropDeadBorder, kMapScanBoundMissingWithin, kMapScanPaceTypeBudget,
  // kMapScanFlipEdges and kMapScanFarFrontierWeight unless given.
  // (Map scans use the
  // flat-block step as single scans do: build_map on the shipped frames, 10,440 faces and 0 failed
  // unions with it, 10,476 and 0 with --flat-block-tolerance 0; scan ~140 against ~430 ms.)
  void finishForMap();
};

constexpr int kMapScanTargetFaces = 1294;  // the thesis's map experiment
// Metres. The map's scans re-project missing data to 4 m, the Kinect's working range, not the
// thesis's 8 m: every view's far cap is swept through the map, and at 8 m a turn of a few degrees
// sweeps four times the area, most of it space nothing was measured in.
constexpr double kMapScanFrontierDistance = 4.0;
// The map's scans cut the sensor's dead border and bound missing data near measurements (within
// 32 px) by the depth around it, instead of the thesis's cones of free space to the frontier
// distance, which the unions carved through obstacles other views saw (see
// ScanPreparationConfig). build_map on the shipped frames: 11.0 m^2 of obstacle surface in 10,768
// faces, against 5.5 m^2 in 16,284 faces with the thesis's rule (--crop-dead-border 0
// --bound-missing-within 0); the obstacle area of that map shrank while frames were added. 32 px,
// not the 8 px of before: holes up to ~64 px wide then close near their surface too, which is
// more conservative (less free space claimed: 6.8 against 8.2 m^3), and the unions cut less (at 8
// px: 5,710 faces, 19,542 vertices cut by the unions, union + simplification 132-134 ms per
// keyframe; at 32 px: 4,690, 15,763 and 101-104 ms; 16, 24, 48 and 64 px: 5,350, 4,540, 4,606 and
// 5,044 faces).
constexpr bool kMapScanCropDeadBorder = true;
constexpr int kMapScanBoundMissingWithin = 32;
// The map's scans spend the type-change budget in geometric order (ReductionConfig::
// pace_type_budget off). Pacing brings them nearer their face target (median 1,351 against 1,488
// faces per keyframe scan on the shipped frames), but the maps it gives are no better: 5,022
// against 4,752 faces and 16,208 against 14,975 vertices cut by the unions on all shipped
// frames, union + simplification +8% and +10% summed over the keyframes (two runs in turn, each
// way); 4,164 against 4,510 faces with --every 2, 6,090 against 6,044 with --keyframe-distance
// 0.05.
constexpr bool kMapScanPaceTypeBudget = false;
// The map's scans keep the reduction's own diagonals (EdgeFlipConfig::flip_edges off). Flips fit
// each scan closer to its points but give longer, thinner faces (on every 40th shipped frame with
// the map scans' settings: 11-18% more obstacle edge length, 14% -> 20% of the obstacle faces
// with an aspect ratio above 10), which the unions cut more: on all shipped frames 5,244 against
// 4,752 map faces, 16,666 against 14,975 vertices cut by the unions.
constexpr bool kMapScanFlipEdges = false;
// The map's scans weigh their far frontier like observed surface (ReductionConfig::
// far_frontier_weight 1). With most missing data bounded at the depth around it
// (kMapScanBoundMissingWithin), a map scan's far faces are frontiers next to obstacles, and
// weighing them less gives no better map: 4,956 faces at 0.04 and 4,642 at 0.2 against 4,752 on
// all shipped frames, with as many vertices cut by the unions (15,724 and 15,955 against 14,975).
constexpr double kMapScanFarFrontierWeight = 1.0;

// getopt short options of the scan switches.
extern const char kScanShortOptions[];
// Appends the scan switches to a getopt_long option table (which the caller terminates).
void appendScanLongOptions(std::vector<option>* options);
// Applies option `code` (a getopt return value); false if it is not a scan switch. Throws
// UsageError on a bad value.
bool applyScanOption(int code, const char* argument, ScanOptions* options);
// Help text of the scan switches.
std::string scanOptionsHelp();

}  // namespace polyhedral_exploration
