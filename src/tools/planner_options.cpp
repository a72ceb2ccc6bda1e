#include "polyhedral_exploration/tools/planner_options.h"

#include <cstdio>

#include "polyhedral_exploration/tools/cli_parse.h"

namespace polyhedral_exploration {
namespace {

constexpr int kFirstPlannerOption = 5000;

struct PlannerSwitch {
  const char* name;
  double PlannerConfig::*field;  // null: the flag --no-shortcut
  const char* help;
};

const PlannerSwitch kPlannerSwitches[] = {
    {"robot-radius", &PlannerConfig::robot_radius,
     "no path comes nearer than this to an obstacle, metres"},
    {"min-frontier-area", &PlannerConfig::min_frontier_area,
     "smaller frontier faces are not goals, square metres"},
    {"min-goal-distance", &PlannerConfig::min_goal_distance,
     "frontier faces nearer than this to the start are not goals, metres"},
    {"blacklist-radius", &PlannerConfig::blacklist_radius,
     "frontier faces this near a --blacklist point are not goals, metres"},
    {"frontier-offset", &PlannerConfig::frontier_offset,
     "a frontier face's node lies this far inside its face, metres"},
    {"sample-spacing", &PlannerConfig::sample_spacing,
     "spacing of the grid of extra points in free space the triangulation takes, metres"},
    {"no-shortcut", nullptr, "keep the graph path (no line-of-sight shortcutting)"},
};
constexpr int kPlannerSwitchCount = sizeof(kPlannerSwitches) / sizeof(kPlannerSwitches[0]);

}  // namespace

void appendPlannerLongOptions(std::vector<option>* options) {
  for (int i = 0; i < kPlannerSwitchCount; ++i) {
    const bool flag = kPlannerSwitches[i].field == nullptr;
    options->push_back({kPlannerSwitches[i].name, flag ? no_argument : required_argument, nullptr,
                        kFirstPlannerOption + i});
  }
}

bool applyPlannerOption(int code, const char* argument, PlannerConfig* config) {
  const int index = code - kFirstPlannerOption;
  if (index < 0 || index >= kPlannerSwitchCount) return false;
  const PlannerSwitch& entry = kPlannerSwitches[index];
  if (entry.field == nullptr) {
    config->shortcut = false;
  } else {
    config->*entry.field = parseDoubleOption(std::string("--") + entry.name, argument);
  }
  return true;
}

std::vector<std::pair<std::string, double*>> plannerNumberFields(PlannerConfig* config) {
  return numberFieldsOf(kPlannerSwitches, config);
}

std::string plannerOptionsHelp() {
  const PlannerConfig defaults;
  std::string text = "Planner switches (long names = ROS parameter names, '-' as '_'):\n";
  for (const PlannerSwitch& entry : kPlannerSwitches) {
    char line[256];
    if (entry.field == nullptr) {
      std::snprintf(line, sizeof(line), "  --%-30s %s\n", entry.name, entry.help);
    } else {
      std::snprintf(line, sizeof(line), "  --%-30s %s (default %g)\n",
                    (std::string(entry.name) + " X").c_str(), entry.help, defaults.*entry.field);
    }
    text += line;
  }
  return text;
}

}  // namespace polyhedral_exploration
