// The shipped parameter file agrees with the code: every scan parameter in config/mapper.yaml has
// the value build_map and the mapper nodelet use when it is not given (ScanOptions::finishForMap),
// and is a switch of the command-line tools under the same name ('_' as '-').
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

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
