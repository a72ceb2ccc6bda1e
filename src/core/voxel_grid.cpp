#include "polyhedral_exploration/core/voxel_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace polyhedral_exploration {

VoxelGrid::VoxelGrid(const octomap::OcTree& tree) : resolution_(tree.getResolution()) {
  const int depth = static_cast<int>(tree.getTreeDepth());
  int lo[3] = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
               std::numeric_limits<int>::max()};
  int hi[3] = {std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
               std::numeric_limits<int>::min()};
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey key = it.getIndexKey();
    const int span = 1 << (depth - static_cast<int>(it.getDepth()));
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<int>(key[a]));
      hi[a] = std::max(hi[a], static_cast<int>(key[a]) + span);
    }
  }
  if (lo[0] > hi[0]) {  // an empty tree: one unknown cell
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = static_cast<int>(tree.coordToKey(0.0));
  }
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    lo[a] -= 1;  // one unknown voxel round the known space
    size_[a] = hi[a] + 1 - lo[a];
    cells *= size_[a];
  }
  if (cells > kMaxCells) {
    std::ostringstream out;
    out << "the known space is " << size_[0] << " x " << size_[1] << " x " << size_[2]
        << " voxels, more than the planning grid's " << kMaxCells;
    throw std::invalid_argument(out.str());
  }
  // The minimum corner of the voxel of key lo: its centre less half a voxel.
  for (int a = 0; a < 3; ++a) {
    origin_[a] = tree.keyToCoord(static_cast<octomap::key_type>(lo[a])) - 0.5 * resolution_;
  }
  states_.assign(static_cast<size_t>(cells), static_cast<uint8_t>(VoxelState::kUnknown));
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey key = it.getIndexKey();
    const int span = 1 << (depth - static_cast<int>(it.getDepth()));
    const uint8_t value =
        static_cast<uint8_t>(tree.isNodeOccupied(*it) ? VoxelState::kOccupied : VoxelState::kFree);
    const int x0 = key[0] - lo[0], y0 = key[1] - lo[1], z0 = key[2] - lo[2];
    for (int z = z0; z < z0 + span; ++z) {
      for (int y = y0; y < y0 + span; ++y) {
        std::fill_n(states_.begin() + index(x0, y, z), span, value);
      }
    }
  }
}

Eigen::Vector3i VoxelGrid::cellOf(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d c = (p - origin_) / resolution_;
  return Eigen::Vector3i(static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y())),
                         static_cast<int>(std::floor(c.z())));
}

Eigen::Vector3d VoxelGrid::centre(const Eigen::Vector3i& c) const {
  return origin_ + (c.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution_;
}

Eigen::Vector3i VoxelGrid::cellAt(int64_t i) const {
  const int x = static_cast<int>(i % size_[0]);
  const int64_t rest = i / size_[0];
  return Eigen::Vector3i(x, static_cast<int>(rest % size_[1]), static_cast<int>(rest / size_[1]));
}

namespace {

// One row of the squared distance transform (Felzenszwalb and Huttenlocher 2012): d[q] =
// min_p (q - p)^2 + f[p], with the lower envelope of the parabolas rooted at each p.
void transformRow(const float* f, int n, float* d, int* v, float* z) {
  const auto intersection = [f](int q, int p) {
    return ((f[q] + static_cast<float>(q) * q) - (f[p] + static_cast<float>(p) * p)) /
           (2.0f * static_cast<float>(q - p));
  };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  for (int q = 1; q < n; ++q) {
    float s = intersection(q, v[k]);
    while (s <= z[k]) s = intersection(q, v[--k]);  // z[0] is -inf: ends at k = 0
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<float>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < static_cast<float>(q)) ++k;
    const float dq = static_cast<float>(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

void squaredDistanceTransform(std::vector<float>* f, const int size[3]) {
  const int longest = std::max({size[0], size[1], size[2]});
  std::vector<float> in(longest), out(longest), z(longest + 1);
  std::vector<int> v(longest);
  const int64_t stride[3] = {1, size[0], static_cast<int64_t>(size[0]) * size[1]};
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;  // the other two axes
    const int n = size[axis];
    for (int j = 0; j < size[b]; ++j) {
      for (int i = 0; i < size[a]; ++i) {
        const int64_t first = i * stride[a] + j * stride[b];
        for (int q = 0; q < n; ++q) in[q] = (*f)[first + q * stride[axis]];
        transformRow(in.data(), n, out.data(), v.data(), z.data());
        for (int q = 0; q < n; ++q) (*f)[first + q * stride[axis]] = out[q];
      }
    }
  }
}

}  // namespace polyhedral_exploration
