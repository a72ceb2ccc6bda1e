// An OctoMap tree read back from a .bt file, and the free-space test the evaluations ask of it.
#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <string>

#include <Eigen/Core>

namespace polyhedral_exploration {

// The tree of an OctoMap binary file (octomap_frames writes them). Throws std::runtime_error
// naming the file when it cannot be read as one. liboctomap's progress lines on std::cerr are
// silenced.
std::unique_ptr<octomap::OcTree> readOcTree(const std::string& path);

// The point (world frame, metres) lies in a known free voxel (unknown space is not free).
bool isFreeVoxel(const octomap::OcTree& tree, const Eigen::Vector3d& p);

}  // namespace polyhedral_exploration
