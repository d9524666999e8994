// tp::baselines — the path trackers an engineer would pick instead of the paper's slip-model
// controller (Hong et al., "A path tracking control algorithm for underwater mining vehicles",
// Eq. 12-25): Regulated Pure Pursuit, Stanley, and LOS guidance with a plain kinematic track-speed
// law. They are the baselines trackpilot is compared with, in the same plant (sim/bench).
//
// This header holds what they share: one input struct (the guidance reference, the guidance's
// progress along the path, the navigation state), one output struct (sprocket speed commands) and
// the kinematic differential-drive mapping every baseline ends with. It is Hong et al. Eq. 22-23
// with zero slip — exactly the slip model the baselines do without:
//   omega_L = (v - b r_yaw) / r,   omega_R = (v + b r_yaw) / r
// b the half gauge (left track at body y = +b), r the sprocket radius, r_yaw CCW positive.
#pragma once

#include <string>

#include "vehicle/vehicle_params.hpp"

namespace tp::baselines {

/// What every baseline is given each control step. World frame: x along the bed, y across it,
/// yaw counter-clockwise from +x.
struct PathTrackingInputs {
  // From guidance (the mission executor of common/guidance).
  double v_d_m_s = 0.0;           ///< desired forward speed (Eq. 10) [m/s], >= 0
  double psi_d_rad = 0.0;         ///< desired heading of the guidance law [rad]
  double psi_rate_d_rad_s = 0.0;  ///< filtered d(psi_d)/dt [rad/s]
  /// Along-track distance s of the nearest path point [m]. The executor tracks which pass of a
  /// self-crossing path (a closed circle) the vehicle is on, so the baselines take its s rather
  /// than searching the whole path again.
  double along_track_m = 0.0;
  // Navigation state (the fused estimate).
  double x_m = 0.0;             ///< position, world frame [m]
  double y_m = 0.0;             ///< position, world frame [m]
  double psi_rad = 0.0;         ///< heading, world frame [rad]
  double v_m_s = 0.0;           ///< forward speed of the mass centre, body x [m/s]
  double yaw_rate_rad_s = 0.0;  ///< measured yaw rate [rad/s], CCW positive
};

/// Sprocket speed commands and what they were made from.
struct TrackCommand {
  double left_rad_s = 0.0;          ///< left sprocket speed [rad/s], forward positive
  double right_rad_s = 0.0;         ///< right sprocket speed [rad/s]
  double speed_cmd_m_s = 0.0;       ///< body speed the law asked for, before saturation [m/s]
  double yaw_rate_cmd_rad_s = 0.0;  ///< yaw rate the law asked for, before saturation [rad/s]
  double curvature_1_m = 0.0;       ///< commanded path curvature r_yaw / v [1/m] (0 at v = 0)
  bool rate_limited = false;        ///< the yaw rate was cut to the law's limit
  bool speed_limited = false;       ///< both sprockets were scaled down to the sprocket limit
  bool valid = true;                ///< false: bad input, the command is zero
  std::string reason;               ///< why valid is false ("" when valid)
};

/// The kinematic (no-slip) mapping of a body speed `speed_m_s` [m/s] and yaw rate
/// `yaw_rate_rad_s` [rad/s] to sprocket speeds (Eq. 22-23 with i = 0). When either sprocket
/// would exceed `max_sprocket_rad_s` [rad/s] both are scaled by the same factor, which keeps the
/// commanded turn radius. half_gauge_m = b and sprocket_radius_m = r must be > 0.
/// Bad input (non-finite, absurd, non-positive geometry) gives a zero command with valid = false.
TrackCommand kinematic_track_command(double speed_m_s, double yaw_rate_rad_s, double half_gauge_m,
                                     double sprocket_radius_m, double max_sprocket_rad_s);

/// "" when every field of `in` is finite and physically possible (|speed| <= 100 m/s, |rate| <=
/// 100 rad/s, |angle| <= 1e6 rad, |position| and |s| <= 1e6 m, v_d >= 0); otherwise the reason,
/// starting with `who` ("rpp: input v_m_s is not finite").
std::string check_inputs(const PathTrackingInputs& in, const std::string& who);

/// Checks what the kinematic mapping needs of the vehicle (b, r finite and > 0) and the rest of
/// VehicleParams::validate(); throws tp::params::ParamError starting with `who`.
void check_vehicle(const tp::vehicle::VehicleParams& vehicle, const std::string& who);

/// A zero command with valid = false and `reason`.
TrackCommand rejected(std::string reason);

/// Angle wrapped to (-pi, pi] [rad]; the input must be finite.
double wrap_rad(double angle_rad);

}  // namespace tp::baselines
