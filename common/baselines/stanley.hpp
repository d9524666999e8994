// tp::baselines — the Stanley path tracker, adapted to a skid-steered tracked vehicle.
//
// Thrun et al., "Stanley: The Robot that Won the DARPA Grand Challenge", J. Field Robotics 23(9)
// (2006), Sec. 9.2, with the softening constant of Hoffmann, Tomlin, Montemerlo, Thrun,
// "Autonomous Automobile Trajectory Tracking for Off-Road Driving", ACC 2007, Eq. 5:
//   delta = psi_e - atan(k e / (k_soft + |v|)),
// psi_e = wrap(theta_p - psi) the heading error to the path tangent theta_p at the nearest path
// point, e the cross-track error there (left of the path positive, so e > 0 steers right).
// A tracked vehicle has no steering angle: delta is read as the heading correction the law asks
// for, and a proportional yaw-rate law turns it into a yaw rate, with the path curvature as
// feed-forward (what a car's steering geometry does implicitly):
//   r_yaw = k_delta delta + v_d kappa(s).
// On a straight path and small angles this gives e'' + k_delta e' + k_delta k_eff e = 0,
// k_eff = k |v| / (k_soft + |v|): stable for any positive gains. The error is taken at the mass
// centre (the skid-steer's centre of rotation), not at a front axle.
// Then the kinematic mapping of track_command.hpp (no slip model); the speed command is v_d.
#pragma once

#include <string>

#include "baselines/track_command.hpp"
#include "guidance/path.hpp"
#include "params/params.hpp"
#include "vehicle/vehicle_params.hpp"

namespace tp::baselines {

struct StanleyParams {
  double k_cross_track_1_s = 0.5;         ///< k [1/s]: cross-track gain inside the atan
  double k_soft_m_s = 0.02;               ///< k_soft [m/s]: keeps the gain finite at rest
  double k_delta_1_s = 1.0;               ///< k_delta [1/s]: heading correction -> yaw rate
  bool use_curvature_feedforward = true;  ///< add v_d kappa(s)
  double tangent_blend_m = 0.3;           ///< corner rounding of the path tangent [m]
  double curvature_step_m = 0.05;         ///< half-width of the kappa difference quotient [m]
  double max_yaw_rate_rad_s = 1.0;        ///< |r_yaw| limit [rad/s]
  double max_sprocket_rad_s = 10.0;       ///< |omega| limit of either sprocket [rad/s]

  void declare(tp::params::Registry& r, const std::string& prefix = "stanley.");
  /// Throws tp::params::ParamError naming the contradiction.
  void validate() const;
};

/// The geometric part of one step.
struct StanleyTerms {
  tp::guidance::Point2 nearest;    ///< path point at the guidance's along-track s
  double tangent_rad = 0.0;        ///< theta_p [rad]
  double cross_track_m = 0.0;      ///< e [m], left of the path positive
  double heading_error_rad = 0.0;  ///< psi_e [rad]
  double delta_rad = 0.0;          ///< heading correction [rad]
  double curvature_1_m = 0.0;      ///< kappa(s) of the path [1/m], left turn positive
};

class Stanley {
 public:
  /// Validates the parameters and the vehicle (throws tp::params::ParamError).
  Stanley(const StanleyParams& params, const tp::vehicle::VehicleParams& vehicle,
          tp::guidance::Path path);

  /// One step. dt_s [s] must be finite and > 0. Never NaN: bad input gives a zero command with
  /// valid = false and the reason.
  TrackCommand update(const PathTrackingInputs& in, double dt_s);

  /// The geometric part of update() for a finite `in` (no checks, no state).
  StanleyTerms terms(const PathTrackingInputs& in) const;

  /// Stateless; kept so every baseline has the same interface.
  void reset() {}

  const StanleyParams& params() const { return params_; }

 private:
  StanleyParams params_;
  double half_gauge_m_;
  double sprocket_radius_m_;
  tp::guidance::Path path_;
};

}  // namespace tp::baselines
