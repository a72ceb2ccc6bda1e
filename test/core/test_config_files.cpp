// The shipped parameter files agree with the code: every scan parameter in config/mapper.yaml has
// the value build_map and the mapper nodelet use when it is not given (ScanOptions::finishForMap),
// and is a switch of the command-line tools under the same name ('_' as '-'); the live ranges of
// cfg/Mapper.cfg are the core's, so that dynamic_reconfigure never clamps a value silently.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "polyhedral_exploration/core/octomap_insertion.h"
#include "polyhedral_exploration/core/path_planner.h"
#include "polyhedral_exploration/core/voxel_planner.h"
#include "polyhedral_exploration/core/world_map.h"
#include "polyhedral_exploration/tools/scan_options.h"

namespace pe = polyhedral_exploration;

namespace {

// The `key: value` lines of a flat YAML file (comments dropped), values as written.
std::map<std::string, std::string> readFlatYaml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::map<std::string, std::string> values;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    const size_t colon = line.find(':');
    if (colon == std::string::npos || line.empty() || line[0] == ' ') continue;
    std::istringstream value(line.substr(colon + 1));
    std::string word;
    value >> word;
    values[line.substr(0, colon)] = word;
  }
  return values;
}

// What `program --help` prints (stdout and stderr).
std::string helpText(const std::string& program) {
  FILE* pipe = ::popen((program + " --help 2>&1").c_str(), "r");
  if (pipe == nullptr) return "";
  std::string text;
  std::array<char, 512> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) text += buffer.data();
  ::pclose(pipe);
  return text;
}

double yamlNumber(const std::string& word) {
  if (word == "true") return 1.0;
  if (word == "false") return 0.0;
  return std::stod(word);
}

// The map scans' defaults, by parameter name.
std::map<std::string, double> mapScanDefaults() {
  pe::ScanOptions options;
  options.finishForMap();
  const pe::ScanToPolyhedronConfig& c = options.config;
  return {
      {"crop", c.preparation.crop},
      {"crop_dead_border", c.preparation.crop_dead_border},
      {"frontier_distance", c.preparation.frontier_distance},
      {"min_depth", c.preparation.min_depth},
      {"max_depth", c.preparation.max_depth},
      {"fill_holes", c.preparation.fill_holes},
      {"bound_enclosed_missing", c.preparation.bound_enclosed_missing},
      {"bound_missing_within", c.preparation.bound_missing_within},
      {"bound_missing_nearest", c.preparation.bound_missing_nearest},
      {"connect_origin", c.connect_origin},
      {"method", c.reduction.method},
      {"target_faces", c.reduction.target_faces},
      {"occlusion_angle", c.typing.occlusion_angle},
      {"occlusion_min_faces", c.typing.occlusion_min_faces},
      {"max_type_change", c.reduction.max_type_change},
      {"type_change_cost", c.reduction.type_change_cost},
      {"pace_type_budget", c.reduction.pace_type_budget},
      {"far_frontier_weight", c.reduction.far_frontier_weight},
      {"flip_edges", c.flipping.flip_edges},
      {"value_band", c.reduction.value_band},
      {"flat_block_tolerance", c.reduction.flat_block_tolerance},
  };
}

}  // namespace

TEST(ConfigFiles, MapperYamlHasTheMapScanDefaults) {
  const auto yaml = readFlatYaml(PE_CONFIG_DIR "/mapper.yaml");
  for (const auto& [name, value] : mapScanDefaults()) {
    const auto it = yaml.find(name);
    ASSERT_NE(it, yaml.end()) << name << " missing from mapper.yaml";
    EXPECT_DOUBLE_EQ(yamlNumber(it->second), value) << name;
  }
}

// The OctoMap baseline's own parameters (config/octomap_mapper.yaml) are the core's defaults.
TEST(ConfigFiles, OctomapMapperYamlHasTheCoreDefaults) {
  const auto yaml = readFlatYaml(PE_CONFIG_DIR "/octomap_mapper.yaml");
  const pe::OctomapConfig octomap;
  const pe::VoxelPlannerConfig planner;
  const std::map<std::string, double> defaults = {
      {"resolution", octomap.resolution},         {"prob_hit", octomap.prob_hit},
      {"prob_miss", octomap.prob_miss},           {"clamping_min", octomap.clamping_min},
      {"clamping_max", octomap.clamping_max},     {"cluster_radius", planner.cluster_radius},
      {"reach_distance", planner.reach_distance},
  };
  for (const auto& [name, value] : defaults) {
    const auto it = yaml.find(name);
    ASSERT_NE(it, yaml.end()) << name << " missing from octomap_mapper.yaml";
    EXPECT_DOUBLE_EQ(yamlNumber(it->second), value) << name;
  }
}

TEST(ConfigFiles, ScanParametersAreToolSwitchesOfTheSameName) {
  const std::string help = helpText(PE_SCAN_TO_POLYHEDRON);
  ASSERT_NE(help.find("Scan switches"), std::string::npos) << help;
  for (const auto& [name, value] : mapScanDefaults()) {
    if (name == "connect_origin") continue;  // the thesis's -o / --no-origin
    std::string option = "--" + name;
    for (char& ch : option) ch = ch == '_' ? '-' : ch;
    EXPECT_NE(help.find(option + " "), std::string::npos) << option;
  }
}

namespace {

// The configs the live-reconfigurable parameters belong to.
struct LiveConfigs {
  pe::ScanOptions scan;
  pe::WorldMapConfig map;
  pe::PlannerConfig planner;
};

// Whether the core accepts `value` for the live-reconfigurable parameter `name` (false: it throws
// std::invalid_argument); throws std::out_of_range for a name it does not know.
bool coreAccepts(const std::string& name, double value) {
  using Set = void (*)(LiveConfigs*, double);
  static const std::map<std::string, Set> kFields = {
      {"target_faces",
       [](LiveConfigs* c, double v) {
         c->scan.config.reduction.target_faces = static_cast<int>(v);
         c->scan.config.reduction.limit = 0.01;  // a face target of 0 stops at the limit
       }},
      {"keyframe_distance", [](LiveConfigs* c, double v) { c->map.keyframe_distance = v; }},
      {"keyframe_angle", [](LiveConfigs* c, double v) { c->map.keyframe_angle = v; }},
      {"keyframe_news_fraction",
       [](LiveConfigs* c, double v) { c->map.keyframe_news_fraction = v; }},
      {"change_tolerance", [](LiveConfigs* c, double v) { c->map.change_tolerance = v; }},
      {"robot_radius", [](LiveConfigs* c, double v) { c->planner.robot_radius = v; }},
      {"min_frontier_area", [](LiveConfigs* c, double v) { c->planner.min_frontier_area = v; }},
      {"min_goal_distance", [](LiveConfigs* c, double v) { c->planner.min_goal_distance = v; }},
  };
  LiveConfigs configs;
  configs.scan.finishForMap();
  kFields.at(name)(&configs, value);
  try {
    configs.scan.config.validate();
    configs.map.validate();
    configs.planner.validate();
  } catch (const std::invalid_argument&) {
    return false;
  }
  return true;
}

}  // namespace

TEST(ConfigFiles, ReconfigureRangesAreTheCoreRanges) {
  std::ifstream in(PE_CFG_DIR "/Mapper.cfg");
  ASSERT_TRUE(in) << PE_CFG_DIR "/Mapper.cfg";
  int numbers = 0;
  for (std::string line; std::getline(in, line);) {
    // gen.add("name", double_t, 0, "help", default, min, max)
    if (line.rfind("gen.add(", 0) != 0 || line.find("bool_t") != std::string::npos) continue;
    const std::string name = line.substr(9, line.find('"', 9) - 9);
    const size_t help_end = line.rfind('"');
    std::istringstream rest(line.substr(help_end + 2));  // past the help's quote and comma
    double value = 0.0, min = 0.0, max = 0.0;
    char comma = 0;
    ASSERT_TRUE(rest >> value >> comma >> min >> comma >> max) << line;
    ++numbers;
    EXPECT_TRUE(coreAccepts(name, value)) << name << " default " << value;
    EXPECT_TRUE(coreAccepts(name, min)) << name << " min " << min;
    EXPECT_TRUE(coreAccepts(name, max)) << name << " max " << max;
    const bool integer = line.find("int_t") != std::string::npos;
    const double step = integer ? 1.0 : 1e-6 * std::max(1.0, std::abs(max));
    EXPECT_FALSE(coreAccepts(name, max + step)) << name << ": the core allows more than " << max;
    EXPECT_FALSE(coreAccepts(name, min - step)) << name << ": the core allows less than " << min;
  }
  EXPECT_EQ(numbers, 8);
}
