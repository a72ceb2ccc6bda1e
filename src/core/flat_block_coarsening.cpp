#include "polyhedral_exploration/core/flat_block_coarsening.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace polyhedral_exploration {
namespace {

constexpr int8_t kNotFlat = -1;

// True when every point of the block of s x s cells with top-left vertex (col0, row0) lies within
// tolerance_m of the plane through the block's corners (normal: the cross product of its
// diagonals).
bool blockIsFlat(const GridMesh& mesh, int col0, int row0, int s, float tolerance_m) {
  const int w = mesh.width();
  const int top_left = row0 * w + col0, top_right = top_left + s;
  const int bottom_left = top_left + s * w, bottom_right = bottom_left + s;
  const Eigen::Vector3f& p00 = mesh.point(top_left);
  const Eigen::Vector3f& p10 = mesh.point(top_right);
  const Eigen::Vector3f& p01 = mesh.point(bottom_left);
  const Eigen::Vector3f& p11 = mesh.point(bottom_right);
  Eigen::Vector3f normal = (p11 - p00).cross(p01 - p10);
  const float length = normal.norm();
  if (!(length > 0.0f)) return false;
  normal /= length;
  const float offset = normal.dot(0.25f * (p00 + p10 + p01 + p11));
  for (int row = row0; row <= row0 + s; ++row) {
    for (int v = row * w + col0, end = v + s; v <= end; ++v) {
      if (std::abs(normal.dot(mesh.point(v)) - offset) > tolerance_m) return false;
    }
  }
  return true;
}

struct Block {
  int col0, row0, size;  // top-left vertex, side in pixel cells
  FaceType type;
};

}  // namespace

FlatBlockReport coarsenFlatBlocks(GridMesh* mesh, double tolerance_m) {
  FlatBlockReport report;
  const int w = mesh->width(), h = mesh->height();
  if (!(tolerance_m > 0.0) || mesh->vertexCount() != mesh->vertexSlots() ||
      mesh->faceCount() != mesh->originalFaceCount() || w < 3 || h < 3) {
    return report;
  }
  // Level 0: the type of each pixel cell when both its faces share it (the full-resolution mesh
  // keeps face 2 * cell and 2 * cell + 1 in cell order).
  const int cells_per_row = w - 1, cell_rows = h - 1;
  std::vector<std::vector<int8_t>> type_of_block(kMaxFlatBlockLevel + 1);
  std::vector<int8_t>& cells = type_of_block[0];
  cells.resize(static_cast<size_t>(cells_per_row) * cell_rows);
  for (size_t cell = 0; cell < cells.size(); ++cell) {
    const FaceType lower = mesh->faceType(static_cast<int>(2 * cell));
    const FaceType upper = mesh->faceType(static_cast<int>(2 * cell + 1));
    cells[cell] = lower == upper ? static_cast<int8_t>(lower) : kNotFlat;
  }
  // Level l: a block is flat when its four children are flat, of one type, and it is flat itself.
  const float tolerance = static_cast<float>(tolerance_m);
  for (int level = 1; level <= kMaxFlatBlockLevel; ++level) {
    const int s = 1 << level;
    const int columns = cells_per_row >> level, rows = cell_rows >> level;
    const int child_columns = cells_per_row >> (level - 1);
    const std::vector<int8_t>& children = type_of_block[level - 1];
    std::vector<int8_t>& blocks = type_of_block[level];
    blocks.assign(static_cast<size_t>(columns) * rows, kNotFlat);
    for (int row = 0; row < rows; ++row) {
      for (int col = 0; col < columns; ++col) {
        const int first = 2 * row * child_columns + 2 * col;
        const int8_t type = children[first];
        if (type == kNotFlat || children[first + 1] != type ||
            children[first + child_columns] != type ||
            children[first + child_columns + 1] != type) {
          continue;
        }
        if (blockIsFlat(*mesh, col * s, row * s, s, tolerance)) {
          blocks[static_cast<size_t>(row) * columns + col] = type;
        }
      }
    }
  }
  // The maximal flat blocks, largest first.
  std::vector<uint8_t> covered(cells.size(), 0);
  std::vector<Block> chosen;
  for (int level = kMaxFlatBlockLevel; level >= 1; --level) {
    const int s = 1 << level;
    const int columns = cells_per_row >> level, rows = cell_rows >> level;
    for (int row = 0; row < rows; ++row) {
      for (int col = 0; col < columns; ++col) {
        const int8_t type = type_of_block[level][static_cast<size_t>(row) * columns + col];
        if (type == kNotFlat || covered[static_cast<size_t>(row * s) * cells_per_row + col * s]) {
          continue;
        }
        chosen.push_back(Block{col * s, row * s, s, static_cast<FaceType>(type)});
        for (int r = row * s; r < (row + 1) * s; ++r) {
          std::fill_n(covered.begin() + static_cast<size_t>(r) * cells_per_row + col * s, s, 1);
        }
      }
    }
  }
  if (chosen.empty()) return report;

  // Live vertices: the corners of every remaining cell, the corners and centres of the blocks.
  std::vector<uint8_t> live(static_cast<size_t>(w) * h, 0);
  size_t face_bound = 0;  // two faces per remaining cell, at most four per unit of block side
  for (int row = 0; row < cell_rows; ++row) {
    for (int col = 0; col < cells_per_row; ++col) {
      if (covered[static_cast<size_t>(row) * cells_per_row + col]) continue;
      const int v = row * w + col;
      live[v] = live[v + 1] = live[v + w] = live[v + w + 1] = 1;
      face_bound += 2;
    }
  }
  for (const Block& b : chosen) {
    const int v = b.row0 * w + b.col0;
    live[v] = live[v + b.size] = live[v + b.size * w] = live[v + b.size * w + b.size] = 1;
    live[v + (b.size / 2) * (w + 1)] = 1;
    face_bound += 4 * b.size;
  }
  std::vector<std::array<int32_t, 3>> faces;
  std::vector<FaceType> types;
  faces.reserve(face_bound);
  types.reserve(face_bound);
  for (int row = 0; row < cell_rows; ++row) {
    for (int col = 0; col < cells_per_row; ++col) {
      const int cell = row * cells_per_row + col;
      if (covered[cell]) continue;
      const int p00 = row * w + col, p10 = p00 + 1, p01 = p00 + w, p11 = p01 + 1;
      faces.push_back({p00, p11, p01});
      types.push_back(mesh->faceType(2 * cell));
      faces.push_back({p00, p10, p11});
      types.push_back(mesh->faceType(2 * cell + 1));
    }
  }
  std::vector<int32_t> boundary;
  for (const Block& b : chosen) {
    // The live boundary vertices counter-clockwise in this mesh's sense (column right, row down):
    // along the top row rightwards, down the right column, leftwards along the bottom, up the left.
    boundary.clear();
    const int s = b.size, top_left = b.row0 * w + b.col0;
    auto take = [&](int v) {
      if (live[v]) boundary.push_back(v);
    };
    for (int i = 0; i < s; ++i) take(top_left + i);
    for (int i = 0; i < s; ++i) take(top_left + s + i * w);
    for (int i = 0; i < s; ++i) take(top_left + s * w + s - i);
    for (int i = 0; i < s; ++i) take(top_left + (s - i) * w);
    const int centre = top_left + (s / 2) * (w + 1);
    const int k = static_cast<int>(boundary.size());
    for (int i = 0; i < k; ++i) {
      faces.push_back({centre, boundary[i], boundary[(i + 1) % k]});
      types.push_back(b.type);
    }
  }
  const int before = mesh->vertexCount();
  mesh->retile(faces, types);
  report.blocks = static_cast<int>(chosen.size());
  report.vertices_removed = before - mesh->vertexCount();
  return report;
}

}  // namespace polyhedral_exploration
