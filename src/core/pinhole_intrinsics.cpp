#include "polyhedral_exploration/core/pinhole_intrinsics.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace polyhedral_exploration {

void PinholeIntrinsics::validate(int image_width, int image_height) const {
  std::ostringstream reason;
  if (!std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(cx) || !std::isfinite(cy)) {
    reason << "intrinsics are not finite";
  } else if (fx <= 0.0 || fy <= 0.0) {
    reason << "focal lengths must be positive";
  } else if (cx < -image_width || cx > 2.0 * image_width || cy < -image_height ||
             cy > 2.0 * image_height) {
    reason << "principal point lies far outside the " << image_width << "x" << image_height
           << " image";
  } else if (fx / fy > 10.0 || fy / fx > 10.0) {
    reason << "focal lengths differ by more than a factor of 10";
  } else {
    return;
  }
  std::ostringstream message;
  message << "nonsense camera intrinsics (fx " << fx << ", fy " << fy << ", cx " << cx << ", cy "
          << cy << "): " << reason.str();
  throw std::invalid_argument(message.str());
}

}  // namespace polyhedral_exploration
