#include "polyhedral_exploration/tools/map_options.h"

#include <cstdio>

#include "polyhedral_exploration/tools/cli_parse.h"

namespace polyhedral_exploration {
namespace {

constexpr int kFirstMapOption = 4000;

struct MapSwitch {
  const char* name;
  double WorldMapConfig::*field;  // null for the integer switch below
  const char* help;
};

const MapSwitch kMapSwitches[] = {
    {"block-size", &WorldMapConfig::block_size,
     "edge of the map blocks, metres (a loaded map keeps its own grid)"},
    {"block-grid-shift", &WorldMapConfig::block_grid_shift,
     "block walls at (k + this) * block size on every axis; 0 = at multiples of it"},
    {"simplify-tolerance", &WorldMapConfig::simplify_tolerance,
     "re-simplification bound near obstacles, metres; 0 = off"},
    {"frontier-simplify-tolerance", &WorldMapConfig::frontier_simplify_tolerance,
     "re-simplification bound of frontier and block-wall faces away from obstacles, metres"},
    {"boundary-simplify-tolerance", &WorldMapConfig::boundary_simplify_tolerance,
     "how far the re-simplification may move a type boundary beside an obstacle, metres"},
    {"collapse-deviation-factor", &WorldMapConfig::collapse_deviation_factor,
     "no collapse moves the surface by more than this many times its tolerance; 0 = no bound"},
    {"scan-erosion", &WorldMapConfig::scan_erosion, "shrink each scan towards its sensor, metres"},
    {"far-frontier-erosion", &WorldMapConfig::far_frontier_erosion,
     "pull each scan's far frontier in towards its sensor by this much more, metres"},
    {"change-tolerance", &WorldMapConfig::change_tolerance,
     "a block is updated only where the scan extends it by more than this, metres; 0 = always"},
    {"min-change-area", &WorldMapConfig::min_change_area,
     "... over at least this area, square metres"},
    {"settle-depth", &WorldMapConfig::settle_depth,
     "scan vertices within --change-tolerance of the map are moved this deep into it, metres"},
    {"min-region-area", &WorldMapConfig::min_region_area,
     "type regions smaller than this (square metres) inside one other region take its type"},
    {"keyframe-distance", &WorldMapConfig::keyframe_distance,
     "a scan is unioned only this far (metres) ..."},
    {"keyframe-angle", &WorldMapConfig::keyframe_angle,
     "... or this much turned (degrees) from earlier views"},
    {"keyframe-news-fraction", &WorldMapConfig::keyframe_news_fraction,
     "... or when this share of its depth points lies outside the map; 0 = the pose rule alone"},
    {"max-coordinate", &WorldMapConfig::max_coordinate,
     "scans and poses farther than this from the world origin (metres, any axis) are refused"},
    {"integration-timeout", &WorldMapConfig::integration_timeout,
     "a frame's integration still running after this many seconds is abandoned; 0 = no limit"},
    {"sensor-clearance", &WorldMapConfig::sensor_clearance,
     "a frame that sees an observed obstacle nearer than this (metres) to its sensor is not "
     "unioned; 0 = every frame"},
    {"union-retries", nullptr, "retries of a failed union with a slightly shrunk scan"},
};
constexpr int kMapSwitchCount = sizeof(kMapSwitches) / sizeof(kMapSwitches[0]);

}  // namespace

void appendMapLongOptions(std::vector<option>* options) {
  for (int i = 0; i < kMapSwitchCount; ++i) {
    options->push_back({kMapSwitches[i].name, required_argument, nullptr, kFirstMapOption + i});
  }
}

bool applyMapOption(int code, const char* argument, WorldMapConfig* config) {
  const int index = code - kFirstMapOption;
  if (index < 0 || index >= kMapSwitchCount) return false;
  const MapSwitch& entry = kMapSwitches[index];
  const std::string flag = std::string("--") + entry.name;
  if (entry.field == nullptr) {
    config->union_retries = parseIntOption(flag, argument);
  } else {
    config->*entry.field = parseDoubleOption(flag, argument);
  }
  return true;
}

std::vector<std::pair<std::string, double*>> mapNumberFields(WorldMapConfig* config) {
  return numberFieldsOf(kMapSwitches, config);
}

std::string mapOptionsHelp() {
  const WorldMapConfig defaults;
  std::string text = "Map switches (long names = ROS parameter names, '-' as '_'):\n";
  for (const MapSwitch& entry : kMapSwitches) {
    char line[256];
    const double value = entry.field == nullptr ? defaults.union_retries : defaults.*entry.field;
    std::snprintf(line, sizeof(line), "  --%-30s %s (default %g)\n",
                  (std::string(entry.name) + " X").c_str(), entry.help, value);
    text += line;
  }
  return text;
}

}  // namespace polyhedral_exploration
