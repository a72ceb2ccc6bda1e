// Organized point clouds as PCD files (PCL's format: ascii, binary or binary_compressed).
#pragma once

#include <string>

#include "polyhedral_exploration/core/depth_image.h"

namespace polyhedral_exploration {

// Reads an organized PCD file with float fields x, y, z (other fields are skipped), width and
// height each in [2, kMaxDepthImageSide]. Every size in the header is checked against the bytes
// the file holds before anything is allocated. Throws std::runtime_error naming the file, the
// field and the reason.
OrganizedCloud readOrganizedPcd(const std::string& path);

// Writes an organized cloud as a binary PCD file (fields x y z, float32), all or nothing.
void writeOrganizedPcd(const std::string& path, const OrganizedCloud& cloud);

}  // namespace polyhedral_exploration
