#include "polyhedral_exploration/core/scan_grid.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "polyhedral_exploration/core/depth_image.h"
#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {

void ScanPreparationConfig::validate() const {
  requireInRange("crop", crop, closedRange(0, kMaxDepthImageSide / 2), "px");
  requireInRange("frontier_distance", frontier_distance, aboveRange(0.0, 100.0), "m");
  requireInRange("max_depth", max_depth, aboveRange(0.0, 1000.0), "m");
  requireInRange("min_depth", min_depth, Range{0.0, max_depth, false, true}, "m");
  requireInRange("fill_holes", fill_holes, closedRange(0, 1 << 24), "px");
  requireInRange("bound_missing_within", bound_missing_within, closedRange(0, kMaxDepthImageSide),
                 "px");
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

// Sliding maximum over windows of 2 * radius + 1 values of `line` (stride apart, count of them),
// written back in place; `window_max` and `deque` are scratch space reused between calls.
void slidingMax(float* line, int count, int stride, int radius, std::vector<float>* window_max,
                std::vector<int>* deque) {
  window_max->resize(count);
  deque->resize(count);
  int head = 0, tail = 0;  // indices of candidates, their values decreasing
  int next = 0;            // next value to enter the window
  for (int i = 0; i < count; ++i) {
    for (; next < count && next <= i + radius; ++next) {
      const float value = line[static_cast<size_t>(next) * stride];
      while (tail > head && line[static_cast<size_t>((*deque)[tail - 1]) * stride] <= value) --tail;
      (*deque)[tail++] = next;
    }
    while ((*deque)[head] < i - radius) ++head;
    (*window_max)[i] = line[static_cast<size_t>((*deque)[head]) * stride];
  }
  for (int i = 0; i < count; ++i) line[static_cast<size_t>(i) * stride] = (*window_max)[i];
}

// For every pixel: the largest known depth within `radius` pixels in rows and columns (a square
// window), or NaN where there is none. `depth` holds the cropped grid, NaN where missing.
std::vector<float> deepestKnownNearby(int width, int height, int radius,
                                      const std::vector<float>& depth) {
  std::vector<float> deepest(depth.size());
  for (size_t i = 0; i < depth.size(); ++i) deepest[i] = std::isfinite(depth[i]) ? depth[i] : -1.0f;
  std::vector<float> window_max;
  std::vector<int> deque;
  for (int row = 0; row < height; ++row) {
    slidingMax(deepest.data() + static_cast<size_t>(row) * width, width, 1, radius, &window_max,
               &deque);
  }
  for (int col = 0; col < width; ++col) {
    slidingMax(deepest.data() + col, height, width, radius, &window_max, &deque);
  }
  for (float& z : deepest) {
    if (!(z > 0.0f)) z = std::numeric_limits<float>::quiet_NaN();
  }
  return deepest;
}

// For every pixel: the smallest depth among the nearest known pixels to its left, right, above and
// below (each within `radius` pixels along its row or column), or NaN where there is none.
// `depth` holds the cropped grid, NaN where missing.
std::vector<float> nearestKnownAround(int width, int height, int radius,
                                      const std::vector<float>& depth) {
  std::vector<float> nearest(depth.size(), std::numeric_limits<float>::infinity());
  // One sweep along a line (count values, stride apart) in one direction: each value takes the
  // smallest of itself and the last known depth, if that lies within `radius`.
  auto sweep = [&](size_t first, int count, std::ptrdiff_t stride) {
    float last = 0.0f;
    int since = radius + 1;  // values since the last known depth
    for (int i = 0; i < count; ++i) {
      const size_t at = static_cast<size_t>(static_cast<std::ptrdiff_t>(first) + i * stride);
      if (std::isfinite(depth[at])) {
        last = depth[at];
        since = 0;
      } else if (++since <= radius) {
        nearest[at] = std::min(nearest[at], last);
      }
    }
  };
  for (int row = 0; row < height; ++row) {
    const size_t begin = static_cast<size_t>(row) * width;
    sweep(begin, width, 1);
    sweep(begin + width - 1, width, -1);
  }
  for (int col = 0; col < width; ++col) {
    sweep(static_cast<size_t>(col), height, width);
    sweep(static_cast<size_t>(height - 1) * width + col, height,
          -static_cast<std::ptrdiff_t>(width));
  }
  for (float& z : nearest) {
    if (std::isinf(z)) z = std::numeric_limits<float>::quiet_NaN();
  }
  return nearest;
}

// Moves the window's edges inwards past every dead line (at least kDeadLineMissingShare of its
// pixels missing), one side after another until none of the four edges is dead, keeping at least
// 2 x 2 pixels. measured(col, row) says whether a frame pixel has depth.
template <class Measured>
void cutDeadBorder(const Measured& measured, int* left, int* right, int* top, int* bottom) {
  auto deadColumn = [&](int col) {
    int missing = 0;
    for (int row = *top; row < *bottom; ++row) missing += measured(col, row) ? 0 : 1;
    return missing >= kDeadLineMissingShare * (*bottom - *top);
  };
  auto deadRow = [&](int row) {
    int missing = 0;
    for (int col = *left; col < *right; ++col) missing += measured(col, row) ? 0 : 1;
    return missing >= kDeadLineMissingShare * (*right - *left);
  };
  for (bool cut = true; cut;) {
    cut = false;
    while (*right - *left > 2 && deadColumn(*left)) ++*left, cut = true;
    while (*right - *left > 2 && deadColumn(*right - 1)) --*right, cut = true;
    while (*bottom - *top > 2 && deadRow(*top)) ++*top, cut = true;
    while (*bottom - *top > 2 && deadRow(*bottom - 1)) --*bottom, cut = true;
  }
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
  // The window of the frame that becomes the grid: [left, right) x [top, bottom).
  int left = config.crop, right = depth.width - config.crop;
  int top = config.crop, bottom = depth.height - config.crop;
  if (right - left < 2 || bottom - top < 2) {
    throw std::invalid_argument("crop of " + std::to_string(config.crop) +
                                " px leaves nothing of a " + std::to_string(depth.width) + "x" +
                                std::to_string(depth.height) + " frame");
  }
  const float min_depth = static_cast<float>(config.min_depth);
  const float max_depth = static_cast<float>(config.max_depth);
  auto measured = [&](int col, int row) {
    const float z = depth.depth_m[static_cast<size_t>(row) * depth.width + col];
    return std::isfinite(z) && z >= min_depth && z > 0.0f && z <= max_depth;
  };
  if (config.crop_dead_border) cutDeadBorder(measured, &left, &right, &top, &bottom);
  ScanGrid grid;
  grid.column_offset = left;
  grid.row_offset = top;
  grid.width = right - left;
  grid.height = bottom - top;
  grid.intrinsics = intrinsics;
  const size_t n = static_cast<size_t>(grid.width) * grid.height;
  grid.points_camera.resize(n);
  grid.missing.resize(n);
  // The cropped depths, NaN where missing.
  std::vector<float> cropped(n);
  for (int row = 0; row < grid.height; ++row) {
    const float* depth_row = depth.depth_m.data() + static_cast<size_t>(row + top) * depth.width;
    for (int col = 0; col < grid.width; ++col) {
      const bool valid = measured(col + left, row + top);
      cropped[static_cast<size_t>(row) * grid.width + col] =
          valid ? depth_row[col + left] : std::numeric_limits<float>::quiet_NaN();
      grid.valid_count += valid ? 1 : 0;
    }
  }
  grid.filled = fillSmallHoles(grid.width, grid.height, config.fill_holes, &cropped);
  std::vector<float> hole_depth;
  if (config.bound_enclosed_missing) {
    hole_depth = enclosedMissingDepths(grid.width, grid.height, cropped);
  }
  std::vector<float> nearby_depth;
  if (config.bound_missing_within > 0) {
    nearby_depth =
        config.bound_missing_nearest
            ? nearestKnownAround(grid.width, grid.height, config.bound_missing_within, cropped)
            : deepestKnownNearby(grid.width, grid.height, config.bound_missing_within, cropped);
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
      } else if (!known && !nearby_depth.empty() && std::isfinite(nearby_depth[i])) {
        z = std::min(nearby_depth[i], frontier_distance);
      }
      grid.points_camera[i] = intrinsics.pointAtDepth(col + left, row + top, z);
    }
  }
  if (grid.valid_count == 0) {
    char range[96];
    std::snprintf(range, sizeof(range), " (finite, in [min_depth, max_depth] = [%g, %g] m)",
                  config.min_depth, config.max_depth);
    throw std::invalid_argument(
        "the frame has no valid depth pixel" + std::string(range) +
        std::string(config.crop > 0 || config.crop_dead_border ? " after cropping" : ""));
  }
  return grid;
}

}  // namespace polyhedral_exploration
