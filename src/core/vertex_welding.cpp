#include "polyhedral_exploration/core/vertex_welding.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace polyhedral_exploration {
namespace {

// Bit 2 * axis (+1 for the upper plane) set: the point lies exactly on that wall plane.
int wallMaskOf(const Eigen::AlignedBox3d& walls, const Eigen::Vector3d& p) {
  int mask = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (p[axis] == walls.min()[axis]) mask |= 1 << (2 * axis);
    if (p[axis] == walls.max()[axis]) mask |= 1 << (2 * axis + 1);
  }
  return mask;
}

int wallCount(int mask) { return static_cast<int>(std::bitset<6>(mask).count()); }

int findRoot(std::vector<int>* parent, int v) {
  while ((*parent)[v] != v) {
    (*parent)[v] = (*parent)[(*parent)[v]];
    v = (*parent)[v];
  }
  return v;
}

}  // namespace

double shortestEdge(const Polyhedron& mesh) {
  double shortest_squared = std::numeric_limits<double>::infinity();
  for (const auto& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d edge = mesh.vertices[face[k]] - mesh.vertices[face[(k + 1) % 3]];
      shortest_squared = std::min(shortest_squared, edge.squaredNorm());
    }
  }
  return std::sqrt(shortest_squared);
}

std::vector<WeldCluster> findWeldClusters(const Eigen::AlignedBox3d& walls, double min_edge_m,
                                          const Polyhedron& mesh, int* unweldable) {
  if (unweldable != nullptr) *unweldable = 0;
  const int n = mesh.vertexCount();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  bool any = false;
  for (const auto& face : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const int a = face[k], b = face[(k + 1) % 3];
      if (!((mesh.vertices[a] - mesh.vertices[b]).squaredNorm() < min_edge_m * min_edge_m))
        continue;
      const int ra = findRoot(&parent, a), rb = findRoot(&parent, b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // the root is the lowest vertex
      any = true;
    }
  }
  std::vector<WeldCluster> clusters;
  if (!any) return clusters;
  // Members by root (vertices joined to another only); the vertex to keep is the first with the
  // most wall planes.
  std::vector<int> size(n, 0);
  for (int v = 0; v < n; ++v) ++size[findRoot(&parent, v)];
  std::vector<int> cluster_of(n, -1), cluster_mask;
  std::vector<int> masks(n, 0);
  for (int v = 0; v < n; ++v) {
    const int root = findRoot(&parent, v);
    if (size[root] < 2) continue;
    masks[v] = wallMaskOf(walls, mesh.vertices[v]);
    if (cluster_of[root] < 0) {
      cluster_of[root] = static_cast<int>(clusters.size());
      clusters.emplace_back();
      cluster_mask.push_back(0);
    }
    WeldCluster& cluster = clusters[cluster_of[root]];
    cluster_mask[cluster_of[root]] |= masks[v];
    if (cluster.keep < 0 || wallCount(masks[v]) > wallCount(masks[cluster.keep])) {
      if (cluster.keep >= 0) cluster.merged.push_back(cluster.keep);
      cluster.keep = v;
    } else {
      cluster.merged.push_back(v);
    }
  }
  // A cluster none of whose vertices lies on all its wall planes cannot be welded without moving a
  // wall.
  std::vector<WeldCluster> weldable;
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (masks[clusters[c].keep] != cluster_mask[c]) {
      if (unweldable != nullptr) ++*unweldable;
      continue;
    }
    weldable.push_back(std::move(clusters[c]));
  }
  return weldable;
}

int weldClusters(const std::vector<WeldCluster>& clusters, Polyhedron* mesh) {
  std::vector<int> target(mesh->vertexCount());
  std::iota(target.begin(), target.end(), 0);
  for (const WeldCluster& cluster : clusters) {
    for (int v : cluster.merged) target[v] = cluster.keep;
  }
  Polyhedron welded;
  std::vector<int> number(mesh->vertexCount(), -1);
  int dropped = 0;
  for (int f = 0; f < mesh->faceCount(); ++f) {
    std::array<int, 3> corners;
    for (int k = 0; k < 3; ++k) corners[k] = target[mesh->faces[f][k]];
    if (corners[0] == corners[1] || corners[1] == corners[2] || corners[2] == corners[0]) {
      ++dropped;
      continue;
    }
    for (int& corner : corners) {
      if (number[corner] < 0) {
        number[corner] = welded.vertexCount();
        welded.vertices.push_back(mesh->vertices[corner]);
      }
      corner = number[corner];
    }
    welded.faces.push_back(corners);
    welded.face_types.push_back(mesh->face_types[f]);
  }
  *mesh = std::move(welded);
  return dropped;
}

}  // namespace polyhedral_exploration
