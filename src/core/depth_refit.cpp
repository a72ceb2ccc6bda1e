#include "polyhedral_exploration/core/depth_refit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "polyhedral_exploration/core/value_check.h"

namespace polyhedral_exploration {
namespace {

// |cos| of the angle between the normal of triangle (a, b, c) and the ray from the camera origin to
// its centroid (camera frame); 1 for a degenerate triangle.
double incidenceCos(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d normal = (b - a).cross(c - a), ray = a + b + c;
  const double norms = normal.norm() * ray.norm();
  return norms > 0.0 ? std::abs(normal.dot(ray)) / norms : 1.0;
}

}  // namespace

void DepthRefitConfig::validate() const {
  requireInRange("anchor_weight", anchor_weight, aboveRange(0.0, 1e6));
  requireInRange("max_relative_change", max_relative_change, aboveRange(0.0, 10.0));
  requireInRange("min_incidence_cos", min_incidence_cos, aboveRange(0.0, 1.0));
}

DepthRefitReport refitDepths(GridMesh* mesh, const DepthRefitConfig& config) {
  config.validate();
  DepthRefitReport report;
  if (!config.refit_depths) return report;
  // Unknowns: live, measured vertices of obstacle faces.
  std::vector<int> unknown(mesh->vertexSlots(), -1);
  std::vector<int> vertex_of;
  for (int f = 0; f < mesh->faceSlots(); ++f) {
    if (!mesh->faceAlive(f) || mesh->faceType(f) != FaceType::kObstacle) continue;
    for (int v : mesh->faceVertices(f)) {
      if (unknown[v] < 0 && mesh->isMeasured(v)) {
        unknown[v] = static_cast<int>(vertex_of.size());
        vertex_of.push_back(v);
      }
    }
  }
  const int n = static_cast<int>(vertex_of.size());
  if (n == 0) return report;
  // Normal equations A w = b, accumulated per face as dense 3x3 blocks.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  const int width = mesh->width();
  for (int f = 0; f < mesh->faceSlots(); ++f) {
    if (!mesh->faceAlive(f) || mesh->faceType(f) != FaceType::kObstacle) continue;
    const auto& fv = mesh->faceVertices(f);
    const PixelPoint pa = mesh->pixel(fv[0]), pb = mesh->pixel(fv[1]), pc = mesh->pixel(fv[2]);
    const double area = static_cast<double>(orient2d(pa, pb, pc));
    const double incidence =
        std::max(incidenceCos(mesh->point(fv[0]).cast<double>(), mesh->point(fv[1]).cast<double>(),
                              mesh->point(fv[2]).cast<double>()),
                 config.min_incidence_cos);
    const double face_weight = incidence * incidence;
    Eigen::Matrix3d block = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    const int col_begin = std::min({pa.x, pb.x, pc.x}), col_end = std::max({pa.x, pb.x, pc.x});
    const int row_begin = std::min({pa.y, pb.y, pc.y}), row_end = std::max({pa.y, pb.y, pc.y});
    for (int row = row_begin; row <= row_end; ++row) {
      for (int col = col_begin; col <= col_end; ++col) {
        const PixelPoint p{col, row};
        const int64_t wa = orient2d(pb, pc, p), wb = orient2d(pc, pa, p), wc = orient2d(pa, pb, p);
        if (wa < 0 || wb < 0 || wc < 0) continue;  // pixels on shared edges count for both faces
        const int pixel = row * width + col;
        if (!mesh->isMeasured(pixel)) continue;
        const double z = mesh->point(pixel).z();
        const Eigen::Vector3d l(wa / area, wb / area, wc / area);
        const double weight = face_weight * z * z * z * z;
        block.noalias() += weight * l * l.transpose();
        rhs.noalias() += weight * l / z;
        ++report.observations;
      }
    }
    // Vertices that are not unknowns (missing: on the frontier plane) enter with fixed w.
    for (int i = 0; i < 3; ++i) {
      const int ui = unknown[fv[i]];
      if (ui < 0) continue;
      double fixed = 0.0;
      for (int j = 0; j < 3; ++j) {
        const int uj = unknown[fv[j]];
        if (uj >= 0) {
          triplets.emplace_back(ui, uj, block(i, j));
        } else {
          fixed += block(i, j) / mesh->point(fv[j]).z();
        }
      }
      b(ui) += rhs(i) - fixed;
    }
  }
  std::vector<double> measured_depth(n);
  for (int i = 0; i < n; ++i) {
    const double z = mesh->point(vertex_of[i]).z();
    measured_depth[i] = z;
    const double weight = config.anchor_weight * z * z * z * z;
    triplets.emplace_back(i, i, weight);
    b(i) += weight / z;
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) return report;  // keep the measured depths
  const Eigen::VectorXd w = solver.solve(b);
  if (solver.info() != Eigen::Success) return report;
  double sum_squared = 0.0;
  for (int i = 0; i < n; ++i) {
    const double depth = 1.0 / w(i);
    if (!(w(i) > 0.0) ||
        std::abs(depth - measured_depth[i]) > config.max_relative_change * measured_depth[i]) {
      continue;
    }
    mesh->setVertexDepth(vertex_of[i], depth);
    sum_squared += (depth - measured_depth[i]) * (depth - measured_depth[i]);
    ++report.vertices_fitted;
  }
  report.rms_change_m =
      report.vertices_fitted > 0 ? std::sqrt(sum_squared / report.vertices_fitted) : 0.0;
  return report;
}

}  // namespace polyhedral_exploration
