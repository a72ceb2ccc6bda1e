#include "polyhedral_exploration/core/pinhole_intrinsics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polyhedral_exploration {

void PinholeIntrinsics::validate(int image_width, int image_height) const {
  std::ostringstream reason;
  // The widest angle between the optical axis and the ray through an image edge, degrees.
  const double half_angle_u =
      std::atan(std::max(std::abs(cx + 0.5), std::abs(image_width - 0.5 - cx)) / fx) * 180.0 / M_PI;
  const double half_angle_v =
      std::atan(std::max(std::abs(cy + 0.5), std::abs(image_height - 0.5 - cy)) / fy) * 180.0 /
      M_PI;
  if (!std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(cx) || !std::isfinite(cy)) {
    reason << "intrinsics are not finite";
  } else if (!(fx > 0.0 && fy > 0.0 && fx <= kMaxFocalLengthPx && fy <= kMaxFocalLengthPx)) {
    reason << "focal lengths must be in (0, " << kMaxFocalLengthPx << "] px";
  } else if (cx < -image_width || cx > 2.0 * image_width || cy < -image_height ||
             cy > 2.0 * image_height) {
    reason << "principal point lies far outside the " << image_width << "x" << image_height
           << " image";
  } else if (fx / fy > 10.0 || fy / fx > 10.0) {
    reason << "focal lengths differ by more than a factor of 10";
  } else if (!(half_angle_u < kMaxHalfFieldOfViewDeg && half_angle_v < kMaxHalfFieldOfViewDeg)) {
    reason << "the " << image_width << "x" << image_height << " image would reach "
           << std::max(half_angle_u, half_angle_v) << " deg from the optical axis (at most "
           << kMaxHalfFieldOfViewDeg << " for a pinhole depth camera)";
  } else {
    return;
  }
  std::ostringstream message;
  message << "nonsense camera intrinsics (fx " << fx << ", fy " << fy << ", cx " << cx << ", cy "
          << cy << "): " << reason.str();
  throw std::invalid_argument(message.str());
}

}  // namespace polyhedral_exploration
