#include "polyhedral_exploration/core/octomap_tree.h"

#include <iostream>
#include <stdexcept>

namespace polyhedral_exploration {

std::unique_ptr<octomap::OcTree> readOcTree(const std::string& path) {
  auto tree = std::make_unique<octomap::OcTree>(0.1);  // readBinary sets the file's resolution
  std::streambuf* const log = std::cerr.rdbuf(nullptr);
  const bool read = tree->readBinary(path);
  std::cerr.rdbuf(log);
  if (!read) throw std::runtime_error(path + ": not an OctoMap binary tree (.bt)");
  return tree;
}

bool isFreeVoxel(const octomap::OcTree& tree, const Eigen::Vector3d& p) {
  const octomap::OcTreeNode* node = tree.search(p.x(), p.y(), p.z());
  return node != nullptr && !tree.isNodeOccupied(node);
}

}  // namespace polyhedral_exploration
