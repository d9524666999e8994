#include "vehicle/kinematics.hpp"

#include <algorithm>
#include <cmath>

namespace tp::vehicle {

double track_slip(double sprocket_rad_s, double ground_m_s, double sprocket_radius_m,
                  double v_min_m_s) {
  const double vt = sprocket_rad_s * sprocket_radius_m;
  const double den = std::max({std::abs(vt), std::abs(ground_m_s), v_min_m_s});
  return (vt - ground_m_s) / den;
}

BodyRates rates_from_tracks(double left_rad_s, double right_rad_s, double slip_left,
                            double slip_right, const VehicleParams& v) {
  const double vl = v.sprocket_radius_m * left_rad_s * (1.0 - slip_left);
  const double vr = v.sprocket_radius_m * right_rad_s * (1.0 - slip_right);
  return {0.5 * (vl + vr), (vr - vl) / (2.0 * v.half_gauge_m)};
}

double sprocket_speed_for(double ground_m_s, double slip, double sprocket_radius_m) {
  return ground_m_s / (sprocket_radius_m * (1.0 - slip));
}

}  // namespace tp::vehicle
