// The voxel baseline's planning grid: an OctoMap OcTree's known space laid out as a dense grid of
// its finest voxels (unknown, free, occupied), and the squared Euclidean distance transform the
// planner's clearances are measured with. Frames and units: the tree's (world frame, metres).
#pragma once

#include <octomap/OcTree.h>

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace polyhedral_exploration {

enum class VoxelState : uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

class VoxelGrid {
 public:
  // The largest grid laid out; a larger known space is refused before any work.
  static constexpr double kMaxCells = 4e7;

  // The finest voxels of the tree's known space and one unknown voxel round it (so that every
  // free voxel at the edge of the known space has an unknown neighbour). Throws
  // std::invalid_argument when the grid would exceed kMaxCells.
  explicit VoxelGrid(const octomap::OcTree& tree);

  int size(int axis) const { return size_[axis]; }
  int64_t cells() const { return static_cast<int64_t>(size_[0]) * size_[1] * size_[2]; }
  double resolution() const { return resolution_; }
  int64_t index(int x, int y, int z) const {
    return (static_cast<int64_t>(z) * size_[1] + y) * size_[0] + x;
  }
  bool inside(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < size_[0] && y < size_[1] && z < size_[2];
  }
  Eigen::Vector3i cellOf(const Eigen::Vector3d& p) const;
  Eigen::Vector3d centre(const Eigen::Vector3i& c) const;
  Eigen::Vector3i cellAt(int64_t i) const;
  // Outside the grid: unknown.
  VoxelState state(int x, int y, int z) const {
    return inside(x, y, z) ? static_cast<VoxelState>(states_[index(x, y, z)])
                           : VoxelState::kUnknown;
  }
  const std::vector<uint8_t>& states() const { return states_; }

 private:
  double resolution_;
  Eigen::Vector3d origin_;  // the minimum corner of cell (0, 0, 0), metres
  int size_[3];
  std::vector<uint8_t> states_;  // VoxelState per cell, x fastest
};

// The value of a cell that is no source of a distance transform (cells^2; finite, so that the
// transform's arithmetic stays finite).
constexpr float kNoSource = 1e10f;

// Squared Euclidean distances (in cells^2) from every cell to the nearest source cell (f = 0 at
// the sources, kNoSource elsewhere; replaced in place), exact on the grid (Felzenszwalb and
// Huttenlocher's separable transform). Without a source, every value stays at least kNoSource.
void squaredDistanceTransform(std::vector<float>* f, const int size[3]);

}  // namespace polyhedral_exploration
