// Angle helpers shared by every library (header only, no dependencies).
#pragma once

#include <cmath>

namespace tp::math {

/// The angle wrapped into (-pi, pi]. A non-finite angle comes back non-finite (NaN): each
/// library decides what a non-finite angle means for it (guidance and the plant throw, the
/// estimator's state helper maps it to 0).
inline double wrap_angle_rad(double a_rad) {
  double w = std::remainder(a_rad, 2.0 * M_PI);  // [-pi, pi]
  if (w <= -M_PI) w += 2.0 * M_PI;
  return w;
}

}  // namespace tp::math
