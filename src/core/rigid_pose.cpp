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
