// The planner switches of plan_path (and, by the same names with '_' for '-', the mapper's ROS
// parameters): one row per PlannerConfig field.
#pragma once

#include <getopt.h>

#include <string>
#include <utility>
#include <vector>

#include "polyhedral_exploration/core/path_planner.h"

namespace polyhedral_exploration {

// Appends the planner switches to a getopt_long option table (which the caller terminates).
void appendPlannerLongOptions(std::vector<option>* options);
// Applies option `code` (a getopt return value); false if it is not a planner switch. Throws
// UsageError on a bad value (the config's own validation runs when the planner is made).
bool applyPlannerOption(int code, const char* argument, PlannerConfig* config);
// Help text of the planner switches, with the defaults.
std::string plannerOptionsHelp();

// The number-valued fields of `config` by switch name ("robot-radius", ...; the flag
// --no-shortcut is left out), for the other front ends: the ROS parameters take these names with
// '_'.
std::vector<std::pair<std::string, double*>> plannerNumberFields(PlannerConfig* config);

}  // namespace polyhedral_exploration
