#include "polyhedral_exploration/core/contribution.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace polyhedral_exploration {

double planeContribution(const Eigen::Vector3f& point, const Eigen::Vector3f* neighbours,
                         int count) {
  if (count <= 0) return 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) centroid += neighbours[i].cast<double>();
  centroid /= count;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d d = neighbours[i].cast<double>() - centroid;
    scatter.noalias() += d * d.transpose();
  }
  const Eigen::Vector3d offset = point.cast<double>() - centroid;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(scatter);
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  if (values(1) <= 1e-12 * std::max(values(2), 1e-300)) {
    // Collinear neighbours span no plane: distance to their line.
    const Eigen::Vector3d direction = eigen.eigenvectors().col(2);
    return (offset - offset.dot(direction) * direction).norm();
  }
  return std::abs(eigen.eigenvectors().col(0).dot(offset));
}

double lsqContribution(const Eigen::Vector3f& point, const Eigen::Vector3f* neighbours, int count) {
  if (count < 3) return planeContribution(point, neighbours, count);
  // Eq. 3.3 in coordinates centred on P: the same least-squares plane, better conditioned.
  double sxx = 0, sxy = 0, sx = 0, syy = 0, sy = 0, sxz = 0, syz = 0, sz = 0;
  for (int i = 0; i < count; ++i) {
    const double x = neighbours[i].x() - point.x();
    const double y = neighbours[i].y() - point.y();
    const double z = neighbours[i].z() - point.z();
    sxx += x * x;
    sxy += x * y;
    sx += x;
    syy += y * y;
    sy += y;
    sxz += x * z;
    syz += y * z;
    sz += z;
  }
  const double k = count;
  // A = [sxx sxy sx; sxy syy sy; sx sy k], b = [sxz syz sz]; by Cramer's rule d = det(A_d) / det(A)
  // with A's last column replaced by b. Cofactors of A's last column, shared by both:
  const double c0 = sxy * sy - syy * sx;
  const double c1 = sxy * sx - sxx * sy;
  const double c2 = sxx * syy - sxy * sxy;
  const double det = sx * c0 + sy * c1 + k * c2;
  // A is a Gram matrix: det / (product of its diagonal) in [0, 1] measures how far the neighbours'
  // x-y projections are from collinear.
  if (!(det > 1e-9 * sxx * syy * k)) return planeContribution(point, neighbours, count);
  const double d = (sxz * c0 + syz * c1 + sz * c2) / det;
  return std::abs(d);  // Eq. 3.5-3.6 at P, which is the origin of the centred frame
}

double centroidContribution(const Eigen::Vector3f& point, const Eigen::Vector3f* neighbours,
                            int count) {
  if (count <= 0) return 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < count; ++i) centroid += neighbours[i].cast<double>();
  return (point.cast<double>() - centroid / count).norm();
}

double contribution(ContributionMethod method, const Eigen::Vector3f& point,
                    const Eigen::Vector3f* neighbours, int count) {
  switch (method) {
    case ContributionMethod::kLsq:
      return lsqContribution(point, neighbours, count);
    case ContributionMethod::kCentroid:
      return centroidContribution(point, neighbours, count);
    case ContributionMethod::kPlane:
      return planeContribution(point, neighbours, count);
    case ContributionMethod::kQuadric:  // needs the vertex's history: see mesh_reduction.cpp
      break;
  }
  return lsqContribution(point, neighbours, count);
}

double curveRelevance(const Eigen::Vector3f& previous, const Eigen::Vector3f& point,
                      const Eigen::Vector3f& next) {
  const Eigen::Vector3d s1 = (point - previous).cast<double>();
  const Eigen::Vector3d s2 = (next - point).cast<double>();
  const double l1 = s1.norm(), l2 = s2.norm();
  if (l1 <= 0.0 || l2 <= 0.0) return 0.0;
  const double beta = std::atan2(s1.cross(s2).norm(), s1.dot(s2));
  return beta * l1 * l2 / (l1 + l2);
}

}  // namespace polyhedral_exploration
