// The world-map switches of build_map (and, by the same names with '_' for '-', the mapper's ROS
// parameters): one row per WorldMapConfig field.
#pragma once

#include <getopt.h>

#include <string>
#include <utility>
#include <vector>

#include "polyhedral_exploration/core/world_map.h"

namespace polyhedral_exploration {

// Appends the map switches to a getopt_long option table (which the caller terminates).
void appendMapLongOptions(std::vector<option>* options);
// Applies option `code` (a getopt return value); false if it is not a map switch. Throws
// UsageError on a bad value (the config's own validation runs when the map is made).
bool applyMapOption(int code, const char* argument, WorldMapConfig* config);
// Help text of the map switches, with the defaults.
std::string mapOptionsHelp();

// The number-valued fields of `config` by switch name ("block-size", ...; union_retries, an
// integer, is left out), for the other front ends: the ROS parameters take these names with '_'.
std::vector<std::pair<std::string, double*>> mapNumberFields(WorldMapConfig* config);

}  // namespace polyhedral_exploration
