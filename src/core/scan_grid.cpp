#include "polyhedral_exploration/core/scan_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace polyhedral_exploration {

void ScanPreparationConfig::validate() const {
  if (crop < 0) throw std::invalid_argument("crop must be >= 0 pixels");
  if (!(frontier_distance > 0.0) || !std::isfinite(frontier_distance)) {
    throw std::invalid_argument("frontier_distance must be a positive number of metres");
  }
  if (!(min_depth >= 0.0) || !std::isfinite(min_depth)) {
    throw std::invalid_argument("min_depth must be >= 0 metres");
  }
  if (fill_holes < 0) throw std::invalid_argument("fill_holes must be >= 0 pixels");
}

namespace {

// Calls visit(members, touches_border) for every 4-connected component of missing (NaN) pixels of
// the row-major grid `depth`, with its pixel indices and whether it reaches the grid border.
template <class Visit>
void forEachMissingComponent(int width, int height, const std::vector<float>& depth, Visit visit) {
  const int n = width * height;
  std::vector<uint8_t> seen(n, 0);
  std::vector<int> stack, members;
  for (int seed = 0; seed < n; ++seed) {
    if (std::isfinite(depth[seed]) || seen[seed]) continue;
    members.clear();
    bool touches_border = false;
    stack.assign(1, seed);
    seen[seed] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      members.push_back(i);
      const int col = i % width, row = i / width;
      touches_border =
          touches_border || col == 0 || row == 0 || col == width - 1 || row == height - 1;
      const int neighbours[4] = {col > 0 ? i - 1 : -1, col + 1 < width ? i + 1 : -1,
                                 row > 0 ? i - width : -1, row + 1 < height ? i + width : -1};
      for (int j : neighbours) {
        if (j >= 0 && !std::isfinite(depth[j]) && !seen[j]) {
          seen[j] = 1;
          stack.push_back(j);
        }
      }
    }
    visit(members, touches_border);
  }
}

// Fills every 4-connected component of missing depth with at most max_pixels pixels that does not
// touch the grid border, from its border inwards: each pixel takes the mean depth of its known
// 4-neighbours. `depth` holds the cropped grid, NaN where missing. Returns the filled mask.
std::vector<uint8_t> fillSmallHoles(int width, int height, int max_pixels,
                                    std::vector<float>* depth) {
  const int n = width * height;
  std::vector<uint8_t> filled(n, 0);
  if (max_pixels <= 0) return filled;
  // Filling a component makes only its own pixels known, so the walk over the others is unchanged.
  forEachMissingComponent(
      width, height, *depth, [&](const std::vector<int>& members, bool touches_border) {
        if (touches_border || static_cast<int>(members.size()) > max_pixels) return;
        // Onion peeling: repeatedly fill the pixels that have a known neighbour.
        std::vector<int> remaining = members, next;
        while (!remaining.empty()) {
          next.clear();
          std::vector<std::pair<int, float>> layer;
          for (int i : remaining) {  // not on the border: all four neighbours exist
            const int neighbours[4] = {i - 1, i + 1, i - width, i + width};
            float sum = 0.0f;
            int count = 0;
            for (int j : neighbours) {
              if (std::isfinite((*depth)[j])) {
                sum += (*depth)[j];
                ++count;
              }
            }
            if (count > 0) {
              layer.emplace_back(i, sum / count);
            } else {
              next.push_back(i);
            }
          }
          for (const auto& fill : layer) {
            (*depth)[fill.first] = fill.second;
            filled[fill.first] = 1;
          }
          remaining.swap(next);
        }
      });
  return filled;
}

// For every 4-connected component of missing depth that does not touch the grid border: the
// largest depth of the known pixels 4-adjacent to it, written into `hole_depth` for each of its
// pixels (NaN elsewhere). `depth` holds the cropped grid, NaN where missing.
std::vector<float> enclosedMissingDepths(int width, int height, const std::vector<float>& depth) {
  std::vector<float> hole_depth(depth.size(), std::numeric_limits<float>::quiet_NaN());
  forEachMissingComponent(width, height, depth,
                          [&](const std::vector<int>& members, bool touches_border) {
                            if (touches_border) return;
                            float deepest_border = 0.0f;
                            for (int i : members) {  // not on the border: all four neighbours exist
                              for (int j : {i - 1, i + 1, i - width, i + width}) {
                                if (std::isfinite(depth[j]))
                                  deepest_border = std::max(deepest_border, depth[j]);
                              }
                            }
                            for (int i : members) hole_depth[i] = deepest_border;
                          });
  return hole_depth;
}

}  // namespace

ScanGrid prepareScanGrid(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                         const ScanPreparationConfig& config) {
  config.validate();
  if (depth.width <= 0 || depth.height <= 0 ||
      depth.depth_m.size() != static_cast<size_t>(depth.width) * depth.height) {
    throw std::invalid_argument("empty or inconsistent depth image");
  }
  intrinsics.validate(depth.width, depth.height);
  ScanGrid grid;
  grid.crop = config.crop;
  grid.width = depth.width - 2 * config.crop;
  grid.height = depth.height - 2 * config.crop;
  if (grid.width < 2 || grid.height < 2) {
    throw std::invalid_argument("crop of " + std::to_string(config.crop) +
                                " px leaves nothing of a " + std::to_string(depth.width) + "x" +
                                std::to_string(depth.height) + " frame");
  }
  grid.intrinsics = intrinsics;
  const size_t n = static_cast<size_t>(grid.width) * grid.height;
  grid.points_camera.resize(n);
  grid.missing.resize(n);
  // The cropped depths, NaN where missing.
  std::vector<float> cropped(n);
  const float min_depth = static_cast<float>(config.min_depth);
  for (int row = 0; row < grid.height; ++row) {
    const float* depth_row =
        depth.depth_m.data() + static_cast<size_t>(row + config.crop) * depth.width + config.crop;
    for (int col = 0; col < grid.width; ++col) {
      const float z = depth_row[col];
      const bool valid = std::isfinite(z) && z >= min_depth && z > 0.0f;
      cropped[static_cast<size_t>(row) * grid.width + col] =
          valid ? z : std::numeric_limits<float>::quiet_NaN();
      grid.valid_count += valid ? 1 : 0;
    }
  }
  grid.filled = fillSmallHoles(grid.width, grid.height, config.fill_holes, &cropped);
  std::vector<float> hole_depth;
  if (config.bound_enclosed_missing) {
    hole_depth = enclosedMissingDepths(grid.width, grid.height, cropped);
  }
  const float frontier_distance = static_cast<float>(config.frontier_distance);
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      const size_t i = static_cast<size_t>(row) * grid.width + col;
      const bool known = std::isfinite(cropped[i]);
      grid.missing[i] = known ? 0 : 1;
      grid.filled_count += grid.filled[i];
      float z = known ? cropped[i] : frontier_distance;
      if (!known && !hole_depth.empty() && std::isfinite(hole_depth[i])) {
        z = std::min(hole_depth[i], frontier_distance);
      }
      grid.points_camera[i] = intrinsics.pointAtDepth(col + config.crop, row + config.crop, z);
    }
  }
  if (grid.valid_count == 0) {
    throw std::invalid_argument("the frame has no valid depth pixel" +
                                std::string(config.crop > 0 ? " after cropping" : ""));
  }
  return grid;
}

}  // namespace polyhedral_exploration
