// Track slip kinematics of a skid-steered tracked vehicle.
//
// Hong et al., Eq. 4-5:  i_L = (r w_L - (xdot - b psidot)) / (r w_L),
//                        i_R = (r w_R - (xdot + b psidot)) / (r w_R),
// and their inverse, Eq. 22-23:  w = (xdot -/+ b psidot) / (r (1 - i)).
// Body frame: x forward, y left, yaw counter-clockwise positive; the left track is at y = +b.
#pragma once

#include "vehicle/vehicle_params.hpp"

namespace tp::vehicle {

/// Longitudinal slip of one track (Eq. 4/5) [-]: (r*w - v) / (r*w).
/// `sprocket_rad_s` is the sprocket speed, `ground_m_s` the track's ground speed along x.
/// Regularised so it is finite everywhere: the denominator is max(|r w|, |v|, v_min_m_s), which
/// equals Eq. 4/5 when driving (|r w| >= |v|) and Wong's skid form when braking; it stays in
/// [-1, 1] for same-sign speeds and never divides by zero.
double track_slip(double sprocket_rad_s, double ground_m_s, double sprocket_radius_m,
                  double v_min_m_s = 1e-3);

/// Ground speeds [m/s] of the left and right tracks for body speed v [m/s] and yaw rate [rad/s].
inline double left_ground_speed(double v_m_s, double yaw_rate_rad_s, double half_gauge_m) {
  return v_m_s - half_gauge_m * yaw_rate_rad_s;
}
inline double right_ground_speed(double v_m_s, double yaw_rate_rad_s, double half_gauge_m) {
  return v_m_s + half_gauge_m * yaw_rate_rad_s;
}

struct BodyRates {
  double v_m_s = 0;           ///< forward speed of the mass centre [m/s]
  double yaw_rate_rad_s = 0;  ///< [rad/s], CCW positive
};

/// Forward speed and yaw rate from sprocket speeds [rad/s] and track slips [-] (Eq. 4-5 solved
/// for xdot and psidot).
BodyRates rates_from_tracks(double left_rad_s, double right_rad_s, double slip_left,
                            double slip_right, const VehicleParams& v);

/// Sprocket speed [rad/s] that gives ground speed `ground_m_s` at slip `slip` (Eq. 22-23):
/// ground / (r (1 - slip)). `slip` must be < 1.
double sprocket_speed_for(double ground_m_s, double slip, double sprocket_radius_m);

}  // namespace tp::vehicle
