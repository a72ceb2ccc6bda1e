// Depth images as 16-bit grey PNG files (the TUM RGB-D layout: counts / depth_scale = metres,
// 0 = missing).
#pragma once

#include <string>

#include "polyhedral_exploration/core/depth_image.h"

namespace polyhedral_exploration {

// Reads a 16-bit grey PNG (interlaced or not): depth_m = value / depth_scale, where depth_scale is
// in counts per metre (5000 for TUM; kDepthScaleRange). Sizes are checked against the file before
// anything is allocated: at most kMaxDepthImageSide pixels a side, and no more pixels than the
// file's bytes can hold. Throws std::runtime_error naming the file and the reason (missing,
// unreadable, truncated, not 16-bit grey, too large).
DepthImage readTumDepthPng(const std::string& path, double depth_scale = 5000.0);

// Writes a depth image as a 16-bit grey PNG (value = round(depth_m * depth_scale), 0 where missing
// or out of range), all or nothing (atomic_file.h). Throws std::runtime_error with the path.
void writeTumDepthPng(const std::string& path, const DepthImage& depth,
                      double depth_scale = 5000.0);

}  // namespace polyhedral_exploration
