#include "polyhedral_exploration/core/rigid_pose.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace polyhedral_exploration {

Eigen::Isometry3d poseFromTranslationQuaternion(double tx, double ty, double tz, double qx,
                                                double qy, double qz, double qw) {
  for (double value : {tx, ty, tz, qx, qy, qz, qw}) {
    if (!std::isfinite(value)) throw std::invalid_argument("pose has a non-finite value");
  }
  Eigen::Quaterniond q(qw, qx, qy, qz);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-3) {
    std::ostringstream message;
    message << "pose quaternion is not a unit quaternion (norm " << norm << ")";
    throw std::invalid_argument(message.str());
  }
  q.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(tx, ty, tz);
  return pose;
}

void requirePoseWithin(const std::string& what, const Eigen::Isometry3d& pose,
                       double max_coordinate_m) {
  if (!pose.matrix().allFinite()) throw std::invalid_argument(what + " is not finite");
  const Eigen::Matrix3d R = pose.linear();
  const double off_orthonormal = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (!(off_orthonormal < 1e-6) || !(R.determinant() > 0.0)) {
    std::ostringstream message;
    message << what << " has no rotation: its 3x3 part is " << off_orthonormal
            << " from orthonormal (allowed: 1e-06), determinant " << R.determinant();
    throw std::invalid_argument(message.str());
  }
  if (std::abs(pose.matrix()(3, 0)) + std::abs(pose.matrix()(3, 1)) +
          std::abs(pose.matrix()(3, 2)) + std::abs(pose.matrix()(3, 3) - 1.0) !=
      0.0) {
    throw std::invalid_argument(what + " is not a rigid transform (its last row is not 0 0 0 1)");
  }
  const Eigen::Vector3d t = pose.translation();
  if (t.cwiseAbs().maxCoeff() > max_coordinate_m) {
    std::ostringstream message;
    message << what << " lies at (" << t.x() << ", " << t.y() << ", " << t.z()
            << ") m; allowed: within " << max_coordinate_m << " m of the origin (max_coordinate)";
    throw std::invalid_argument(message.str());
  }
}

Eigen::Isometry3d parsePose(const std::string& text) {
  std::string cleaned = text;
  for (char& c : cleaned) {
    if (c == ',') c = ' ';
  }
  std::istringstream in(cleaned);
  std::vector<double> values;
  for (std::string word; in >> word;) {
    char* end = nullptr;
    const double value = std::strtod(word.c_str(), &end);
    if (end == word.c_str() || *end != '\0') {
      throw std::invalid_argument("pose '" + text + "': '" + word + "' is not a number");
    }
    values.push_back(value);
  }
  if (values.size() != 7) {
    throw std::invalid_argument("pose '" + text + "' must be 7 numbers: tx ty tz qx qy qz qw");
  }
  return poseFromTranslationQuaternion(values[0], values[1], values[2], values[3], values[4],
                                       values[5], values[6]);
}

}  // namespace polyhedral_exploration
